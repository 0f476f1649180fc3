#pragma once
// Layers derived from the map, recomputed only when the scene's map changes: the obstacle
// distance grid (botlab/planning, BotLab's rule: occupied and unknown cells are obstacles) and the
// frontiers (botlab/explore, found the way the explorer finds them: small unknown holes filled
// first, then Yamauchi frontiers of at least min_length_m).
#include <cstdint>
#include <vector>

#include "botlab/explore/frontiers.hpp"
#include "botlab/planning/distance_grid.hpp"
#include "botlab/viewer/scene.hpp"

namespace botlab::viewer {

struct MapLayerOptions {
  planning::DistanceGridOptions distances;  // default: BotLab's obstacle rule
  explore::FrontierOptions frontiers;       // default min length 0.2 m, as the explorer
  int max_hole_cells = 9;                   // as ExplorerOptions::max_hole_cells; 0: no filling

  void check() const;  // throws std::invalid_argument naming the bad field
};

class MapLayers {
 public:
  explicit MapLayers(MapLayerOptions options = {});

  // Recomputes the layers when the scene holds a different map than last time (by
  // Scene::map_version); cheap otherwise. Returns true when they were recomputed.
  bool update(const Scene& scene);

  bool has_map() const { return has_map_; }
  const planning::DistanceGrid& distances() const { return distances_; }  // valid when has_map()
  const std::vector<explore::Frontier>& frontiers() const { return frontiers_; }
  std::size_t frontier_cells() const;
  const MapLayerOptions& options() const { return options_; }

 private:
  MapLayerOptions options_;
  bool has_map_ = false;
  uint64_t version_ = 0;
  planning::DistanceGrid distances_;
  std::vector<explore::Frontier> frontiers_;
};

}  // namespace botlab::viewer
