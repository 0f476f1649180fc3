#include "botlab/viewer/layers.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace botlab::viewer {

namespace {

std::vector<std::string> split(const std::string& comma_separated) {
  std::vector<std::string> out;
  std::stringstream ss(comma_separated);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (!name.empty()) out.push_back(name);
  }
  return out;
}

}  // namespace

const std::array<LayerInfo, kNumLayers>& layer_table() {
  static const std::array<LayerInfo, kNumLayers> kTable = {{
      {Layer::kMap, "map", 'm', true, "occupancy map (SLAM_MAP)"},
      {Layer::kDistances, "distances", 'd', false, "obstacle distances (from the map)"},
      {Layer::kFrontiers, "frontiers", 'f', true, "frontiers (from the map)"},
      {Layer::kGrid, "grid", 'g', false, "1 m grid lines"},
      {Layer::kLidar, "lidar", 'l', true, "lidar rays (LIDAR)"},
      {Layer::kParticles, "particles", 'p', true, "particles (SLAM_PARTICLES)"},
      {Layer::kHypotheses, "hypotheses", 'y', true, "global localization's hypotheses while unsure (SLAM_HYPOTHESES)"},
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
  for (const std::string& name : split(comma_separated)) {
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

void LayerVisibility::apply(const std::string& show, const std::string& hide) {
  const std::vector<std::string> shown_names = split(show), hidden_names = split(hide);
  auto has = [](const std::vector<std::string>& v, const std::string& n) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  if (has(shown_names, "all") && has(hidden_names, "all"))
    throw std::invalid_argument("'all' given to both --show and --hide");
  for (const std::string& n : shown_names) {
    if (n != "all" && has(hidden_names, n))
      throw std::invalid_argument("layer '" + n + "' given to both --show and --hide");
  }
  if (has(hidden_names, "all")) set_named("all", false);
  if (has(shown_names, "all")) set_named("all", true);
  for (const std::string& n : shown_names) {
    if (n != "all") set_named(n, true);
  }
  for (const std::string& n : hidden_names) {
    if (n != "all") set_named(n, false);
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
