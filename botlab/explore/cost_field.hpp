#pragma once
// Path cost from the robot to every cell: Dijkstra's algorithm (E. W. Dijkstra, "A Note on Two
// Problems in Connexion with Graphs", Numerische Mathematik 1, 1959) on the obstacle distance
// grid with exactly the rules and move costs of planning::AstarPlanner: 8-connected, a cell is
// passable when clear of obstacles by the robot radius (the robot's own cell also when its point
// is clear, Clearance::for_endpoints), no corner cutting, each move costing its length plus the
// planner's obstacle cost for the cell entered. So the cost of a cell here equals the cost of
// the path A* returns to it, and frontiers are ranked by how far the robot must drive, not by
// straight-line distance (a frontier behind a wall is far).
//
// Escape: a robot whose point is not clear (SLAM moved a wall onto it, or it brushed one) could
// plan nowhere. Then the search starts from every passable cell within `escape_radius_m`, each
// with the straight-line distance as its initial cost, and `origin()` is the escape cell to
// drive to first (the cheapest one). Without one the field is `kStartBlocked`.
#include <cstdint>
#include <limits>
#include <queue>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/planning/astar.hpp"
#include "botlab/planning/distance_grid.hpp"

namespace botlab::explore {

enum class CostFieldStatus {
  kOk,        // the robot's point is passable; paths start there
  kEscaping,  // the robot's point is not clear; paths start at origin(), an escape cell
  kStartOutsideMap,
  kStartBlocked,  // no passable cell within the escape radius
};
const char* to_string(CostFieldStatus status);

// Lazy use (issue 16: no pass over the whole reachable space per map): begin() seeds the search
// without settling anything; settle_below(c) settles every cell cheaper than c, in cost order, so
// the costs known so far are final (Dijkstra's invariant) and every cell not yet settled costs at
// least lower_bound_m(). A settled-to-completion field equals compute().
class PathCostField {
 public:
  // Computes the field from `start` [m]. `planner` supplies the robot radius and obstacle cost;
  // the grid must outlive the field's use. escape_radius_m >= 0.
  void compute(const planning::DistanceGrid& grid, const planning::AstarPlanner& planner, Point2 start,
               double escape_radius_m);
  // Seeds the search (status, origin and escape as compute) and settles nothing.
  void begin(const planning::DistanceGrid& grid, const planning::AstarPlanner& planner, Point2 start,
             double escape_radius_m);
  // Settles every cell whose cost is below cost_m (all of them for +infinity).
  void settle_below(double cost_m);
  // Settles cells until `c` is settled or none is left.
  void settle_cell(CellIndex c);
  // Every cell not yet settled costs at least this [m]; +infinity once the search is complete.
  double lower_bound_m() const;
  bool complete() const { return open_.empty(); }
  bool settled(CellIndex c) const;

  CostFieldStatus status() const { return status_; }
  bool usable() const { return status_ == CostFieldStatus::kOk || status_ == CostFieldStatus::kEscaping; }
  // Where paths start: the robot's point, or the escape cell's centre.
  Point2 origin() const { return origin_; }
  Point2 start() const { return start_; }

  // Path cost [m] from the robot; +infinity for cells not reachable (or outside the grid), and for
  // cells not settled yet (lazy use).
  double cost_m(CellIndex c) const;
  bool reachable(CellIndex c) const { return cost_m(c) < std::numeric_limits<double>::infinity(); }
  // The cells A* may enter (same rule as the search): clear, or the exempt robot cell.
  bool passable(CellIndex c) const;
  std::size_t reached_cells() const { return reached_; }

 private:
  const planning::DistanceGrid* grid_ = nullptr;
  int64_t blocked_squared_cells_ = 0;
  std::size_t exempt_index_ = SIZE_MAX;
  CostFieldStatus status_ = CostFieldStatus::kStartOutsideMap;
  Point2 start_;
  Point2 origin_;
  // Per-cell state of the current search, valid where its stamp is search_ (so begin() costs
  // nothing per cell: on aces, clearing 1.3 M costs per map was a few ms of every update).
  std::vector<double> cost_m_;        // tentative where cost_stamp_ == search_; final where also done
  std::vector<uint32_t> cost_stamp_;  // search number at which cost_m_ was written
  std::vector<uint32_t> done_stamp_;  // search number at which the cell was settled
  uint32_t search_ = 0;
  std::size_t reached_ = 0;
  const planning::AstarPlanner* planner_ = nullptr;
  // The planner's obstacle cost by squared obstacle distance [cells^2] below the cost distance
  // (the grid's distance is a function of it), filled on first use (NaN: not yet): the same
  // values without a pow per move.
  std::vector<double> obstacle_cost_by_sq_;
  bool is_done(std::size_t i) const { return done_stamp_[i] == search_; }
  double tentative_m(std::size_t i) const;
  double obstacle_cost_m(std::size_t i);
  // Open list: the smallest cost on top, ties by the lower cell index (deterministic).
  struct Entry {
    double cost_m;
    std::size_t index;
    bool operator>(const Entry& o) const { return cost_m != o.cost_m ? cost_m > o.cost_m : index > o.index; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open_;
  // Settles the cheapest open cell when it costs less than `below`; false when none does.
  bool pop_and_expand(double below);
};

}  // namespace botlab::explore
