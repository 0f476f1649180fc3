#pragma once
// The viewer's layers: which are drawn, their names (for --show/--hide) and their keys (for
// the window's shortcuts and its help overlay), in one table.
#include <array>
#include <string>
#include <vector>

namespace botlab::viewer {

enum class Layer {
  kMap,
  kDistances,
  kFrontiers,
  kGrid,
  kLidar,
  kParticles,
  kHypotheses,
  kTraces,
  kPath,
  kSlamPose,
  kOdometryPose,
  kTruePose,
  kExploration,
  kHud,
};
inline constexpr std::size_t kNumLayers = 14;

struct LayerInfo {
  Layer layer;
  const char* name;  // for --show / --hide
  char key;          // window shortcut that toggles it
  bool default_on;
  const char* description;  // for --help and the help overlay
};

// Every layer, in drawing order (bottom first).
const std::array<LayerInfo, kNumLayers>& layer_table();
const LayerInfo& layer_info(Layer layer);

class LayerVisibility {
 public:
  LayerVisibility();  // every layer at its default

  bool shown(Layer layer) const { return on_[static_cast<std::size_t>(layer)]; }
  void set(Layer layer, bool on) { on_[static_cast<std::size_t>(layer)] = on; }
  void toggle(Layer layer) { set(layer, !shown(layer)); }
  // Toggles the layer whose key this is; false when no layer has that key.
  bool toggle_key(int key);

  // Applies a comma-separated list of layer names ("lidar,distances"; "all" names every layer).
  // Throws std::invalid_argument naming an unknown name and listing the known ones.
  void set_named(const std::string& comma_separated, bool on);
  // The command line's --show and --hide together: "all" in either applies first, then the named
  // layers, so "--hide all --show map" shows only the map and "--show all --hide lidar" all but
  // the lidar. Throws std::invalid_argument for unknown names, "all" in both lists, or a layer
  // named in both.
  void apply(const std::string& show, const std::string& hide);

 private:
  std::array<bool, kNumLayers> on_{};
};

// "map, distances, ..." for help texts.
std::string layer_names();

}  // namespace botlab::viewer
