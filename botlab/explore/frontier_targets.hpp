#pragma once
// Where to drive to explore a frontier, and which frontier next.
//
// The frontier cells themselves are no place to send the robot: they touch unknown space, which
// the distance grid counts as an obstacle, so they are never clear by the robot radius. A
// frontier's target is instead a cell near it that is reachable (finite PathCostField cost) and
// at least `min_clearance_m` from every obstacle: among such cells within `search_radius_m` of
// a frontier cell they see (the straight line between the cell centres crosses only free cells:
// the lidar's view, by the exact grid traversal), the one nearest the frontier (distance to the
// nearest frontier cell it sees, in whole cells), and among those the cheapest to reach. Nearest
// and in sight, because a cell merely within reach of a frontier may not see past it (round a
// corner, or through a wall); the robot goes up to the edge of the known space, as in Yamauchi's
// method.
//
// The next frontier is the one whose target has the lowest score
//     score_m = path_cost_m - size_weight * length_m,
// nearest-first by path cost (not straight-line distance: a frontier behind a wall is far) as
// in Yamauchi (1997), with longer frontiers (more unknown space behind them) worth a detour of
// size_weight metres per metre of frontier. Ties go to the lower frontier index. Targets near a
// blacklisted point are not considered.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/common/time.hpp"
#include "botlab/explore/cost_field.hpp"
#include "botlab/explore/frontiers.hpp"
#include "botlab/planning/distance_grid.hpp"

namespace botlab::explore {

struct TargetOptions {
  double search_radius_m = 0.5;  // a target lies within this of one of the frontier's cells
  double min_clearance_m = 0.2;  // a target's obstacle distance is at least this [m]
  double size_weight = 0.5;      // [m of path per m of frontier length], >= 0
  // Candidates at least this far from every obstacle [m] ("roomy") come before every other
  // candidate of the frontier (0: off, every candidate alike): nearest the frontier decides only
  // within a tier, so a frontier seen from open floor gets a target off the walls, and only a
  // frontier with no roomy candidate (a maze's 0.5 m corridor) a target at min_clearance_m (issue
  // 16: a target 0.2 m from a ragged wall in SLAM's map, 0.08 m from the true one with SLAM 5 cm
  // off, was a contact). A field-independent order, so the lazy choice stays exact.
  double preferred_clearance_m = 0.3;

  void check() const;  // throws std::invalid_argument naming the bad field
};

// Points where targets failed (planning failed, no progress, reached without exploring the
// frontier). A point within radius_m of an entry is blacklisted.
class TargetBlacklist {
 public:
  struct Entry {
    Point2 point;
    std::string reason;
    TimestampUs utime = 0;
  };
  explicit TargetBlacklist(double radius_m = 0.3);

  void add(Point2 point, std::string reason, TimestampUs utime);
  bool contains(Point2 point) const;
  const std::vector<Entry>& entries() const { return entries_; }
  double radius_m() const { return radius_m_; }

 private:
  double radius_m_;
  std::vector<Entry> entries_;
};

struct FrontierTarget {
  std::size_t frontier = 0;  // index into the frontier list
  CellIndex cell;
  Point2 point;                      // the cell's centre [m]
  double path_cost_m = 0.0;          // PathCostField cost of the cell
  double frontier_distance_m = 0.0;  // to the nearest cell of the frontier
  double score_m = 0.0;
};

// A frontier's candidate targets, whatever the path cost field: the cells within search_radius_m
// of one of its cells that are at least min_clearance_m from every obstacle and see a frontier
// cell, with the least squared distance [cells^2] to a frontier cell they see and whether they
// are roomy (preferred_clearance_m); by cell index.
struct TargetCandidate {
  CellIndex cell;
  int nearest_sq = 0;
  bool roomy = false;  // obstacle distance >= preferred_clearance_m (> 0)
};
std::vector<TargetCandidate> target_candidates(const Frontier& frontier, const planning::DistanceGrid& grid,
                                               const TargetOptions& options);
// A frontier's candidates kept across map updates (issue 16: the tour looks at every frontier
// near the robot on every plan). They depend only on the frontier's cells and on the grid within
// search_radius_m + max(min_clearance_m, preferred_clearance_m) (+ 2 cells) of them, so they are reused while the frontier has
// the same cells and no map cell changed in that neighbourhood (changes are kept per tile of
// 16 x 16 cells, so a change anywhere in a tile counts for all of it). Equal to
// target_candidates at every call (unit test).
class CandidateCache {
 public:
  explicit CandidateCache(TargetOptions options = {});
  // Called after every map update with the grid's cells that changed (an index list, any
  // superset; all of them when the geometry changed).
  void note_changes(const planning::DistanceGrid& grid, const std::vector<std::size_t>& changed, bool all);
  const std::vector<TargetCandidate>& candidates(const Frontier& frontier, const planning::DistanceGrid& grid);
  std::size_t hits() const { return hits_; }
  std::size_t misses() const { return misses_; }

 private:
  static constexpr int kTile = 16;
  struct Entry {
    std::vector<CellIndex> cells;
    std::vector<TargetCandidate> candidates;
    uint64_t computed = 0;   // the update it was computed at
    uint64_t last_used = 0;  // entries unused for a while are dropped
  };
  bool unchanged_since(const Frontier& frontier, uint64_t update) const;

  TargetOptions options_;
  int width_ = 0;
  int height_ = 0;
  int tiles_x_ = 0;
  int margin_cells_ = 0;
  uint64_t update_ = 0;
  std::vector<uint64_t> tile_changed_;              // the last update that changed a cell of the tile
  std::unordered_map<std::size_t, Entry> entries_;  // by the grid index of the frontier's first cell
  std::size_t hits_ = 0;
  std::size_t misses_ = 0;
};

// The target among the candidates: reachable, not blacklisted, roomy first, then nearest the
// frontier in whole cells, then cheapest.
std::optional<FrontierTarget> select_target(const std::vector<TargetCandidate>& candidates, const Frontier& frontier,
                                            std::size_t index, const planning::DistanceGrid& grid,
                                            const PathCostField& field, const TargetBlacklist& blacklist,
                                            const TargetOptions& options);

// The target of a frontier on a partly settled field (PathCostField::settle_below): select_target's
// answer on the complete field when the settled part already decides it (`decided` true: every
// candidate settled, the field complete, or the best settled candidate nearer the frontier than
// every unsettled one, or as near and cheaper than any unsettled cell can be). Otherwise nullopt,
// `decided` false, and `least_cost_m` the least cost the target can have (the least settled
// candidate cost, or the field's lower bound).
std::optional<FrontierTarget> settled_target(const std::vector<TargetCandidate>& candidates, const Frontier& frontier,
                                             std::size_t index, const planning::DistanceGrid& grid,
                                             const PathCostField& field, const TargetBlacklist& blacklist,
                                             const TargetOptions& options, bool& decided, double& least_cost_m);

// The target of one frontier, or nullopt when none of its nearby cells is reachable, safe and
// not blacklisted.
std::optional<FrontierTarget> frontier_target(const Frontier& frontier, std::size_t index,
                                              const planning::DistanceGrid& grid, const PathCostField& field,
                                              const TargetBlacklist& blacklist, const TargetOptions& options);

struct TargetChoice {
  std::optional<FrontierTarget> best;
  std::vector<std::optional<FrontierTarget>> per_frontier;  // one per input frontier
  std::size_t reachable = 0;                                // frontiers with a target
  std::size_t unreachable = 0;                              // frontiers without one
  std::size_t skipped = 0;                                  // pruned: not evaluated, provably not better than best
};

// prune = false: every frontier's target is found (per_frontier complete). prune = true: the same
// best (same frontier, cell and score), found by evaluating frontiers in order of a lower bound
// on their score and stopping at the first whose bound exceeds the best score so far: a target's
// path cost is at least its straight-line distance from the field's start (every move costs at
// least its length), and it lies within search_radius_m of a frontier cell, so
//     score >= max(0, min_cells |start - cell| - search_radius_m) - size_weight * length_m.
// Skipped frontiers have no per_frontier entry and count in `skipped`, not in reachable or
// unreachable.
TargetChoice choose_frontier_target(const std::vector<Frontier>& frontiers, const planning::DistanceGrid& grid,
                                    const PathCostField& field, const TargetBlacklist& blacklist,
                                    const TargetOptions& options, bool prune = false);

// The pruned choice on a lazily settled field (PathCostField::begin): the same best as
// choose_frontier_target on the complete field, settling only as much of the field as the choice
// needs. A frontier is decided when all its candidates are settled (or the search is complete:
// the rest are unreachable); it is skipped when even its cheapest possible candidate (a settled
// cost, or the field's lower bound for the unsettled) cannot beat the best so far; otherwise
// more of the field is settled (the bound 25 % higher, at least 0.5 m) and it is looked at again.
TargetChoice choose_frontier_target_lazy(const std::vector<Frontier>& frontiers, const planning::DistanceGrid& grid,
                                         PathCostField& field, const TargetBlacklist& blacklist,
                                         const TargetOptions& options);

// Distance [m] from `p` to the nearest cell centre of any of the frontiers; +infinity when there
// are none.
double distance_to_frontiers(const std::vector<Frontier>& frontiers, const OccupancyGrid& map, Point2 p);

}  // namespace botlab::explore
