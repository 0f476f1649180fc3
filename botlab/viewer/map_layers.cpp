#include "botlab/viewer/map_layers.hpp"

#include <stdexcept>

namespace botlab::viewer {

void MapLayerOptions::check() const {
  distances.check();
  frontiers.check();
  if (max_hole_cells < 0) throw std::invalid_argument("max_hole_cells must be >= 0");
}

MapLayers::MapLayers(MapLayerOptions options) : options_(std::move(options)), distances_() { options_.check(); }

bool MapLayers::update(const Scene& scene) {
  if (!scene.map) {
    const bool changed = has_map_;
    has_map_ = false;
    frontiers_.clear();
    return changed;
  }
  if (has_map_ && version_ == scene.map_version) return false;
  if (has_map_) {
    distances_.update(*scene.map);
  } else {
    distances_ = planning::DistanceGrid(*scene.map, options_.distances);
  }
  OccupancyGrid filled = *scene.map;
  explore::fill_unknown_holes(filled, options_.max_hole_cells);
  frontiers_ = explore::find_frontiers(filled, options_.frontiers);
  has_map_ = true;
  version_ = scene.map_version;
  return true;
}

std::size_t MapLayers::frontier_cells() const {
  std::size_t n = 0;
  for (const explore::Frontier& f : frontiers_) n += f.cells.size();
  return n;
}

}  // namespace botlab::viewer
