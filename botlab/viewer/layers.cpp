#include "botlab/viewer/layers.hpp"

#include <sstream>
#include <stdexcept>

namespace botlab::viewer {

const std::array<LayerInfo, kNumLayers>& layer_table() {
  static const std::array<LayerInfo, kNumLayers> kTable = {{
      {Layer::kMap, "map", 'm', true, "occupancy map (SLAM_MAP)"},
      {Layer::kDistances, "distances", 'd', false, "obstacle distances (from the map)"},
      {Layer::kFrontiers, "frontiers", 'f', true, "frontiers (from the map)"},
      {Layer::kGrid, "grid", 'g', false, "1 m grid lines"},
      {Layer::kLidar, "lidar", 'l', true, "lidar rays (LIDAR)"},
      {Layer::kParticles, "particles", 'p', true, "particles (SLAM_PARTICLES)"},
      {Layer::kTraces, "traces", 't', true, "pose traces"},
      {Layer::kPath, "path", 'c', true, "planned path (CONTROLLER_PATH)"},
      {Layer::kSlamPose, "slam", '1', true, "SLAM pose (SLAM_POSE)"},
      {Layer::kOdometryPose, "odometry", '2', true, "odometry pose (ODOMETRY)"},
      {Layer::kTruePose, "truth", '3', true, "true pose (TRUE_POSE)"},
      {Layer::kExploration, "exploration", 'e', true, "exploration state (EXPLORATION_STATUS)"},
      {Layer::kHud, "hud", 'i', true, "text, legend, scale bar, time slider"},
  }};
  return kTable;
}

const LayerInfo& layer_info(Layer layer) { return layer_table()[static_cast<std::size_t>(layer)]; }

LayerVisibility::LayerVisibility() {
  for (const LayerInfo& info : layer_table()) set(info.layer, info.default_on);
}

bool LayerVisibility::toggle_key(int key) {
  for (const LayerInfo& info : layer_table()) {
    if (key == info.key) {
      toggle(info.layer);
      return true;
    }
  }
  return false;
}

void LayerVisibility::set_named(const std::string& comma_separated, bool on) {
  std::stringstream ss(comma_separated);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (name.empty()) continue;
    bool found = false;
    for (const LayerInfo& info : layer_table()) {
      if (name == info.name || name == "all") {
        set(info.layer, on);
        found = true;
      }
    }
    if (!found) throw std::invalid_argument("unknown layer '" + name + "' (layers: all, " + layer_names() + ")");
  }
}

std::string layer_names() {
  std::string out;
  for (const LayerInfo& info : layer_table()) {
    if (!out.empty()) out += ", ";
    out += info.name;
  }
  return out;
}

}  // namespace botlab::viewer
