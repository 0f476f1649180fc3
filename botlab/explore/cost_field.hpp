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

// What a flood of a cell's component says about reaching it (PathCostField::reachability).
enum class Reachability {
  kReachable,    // the cell's component holds a cell the search has reached: finite cost on the complete field
  kUnreachable,  // its component holds no seed: +infinity on the complete field
  kUnknown,      // the flood grew past its cell limit first
};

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
  // Whether `c` is reachable on the complete field, without settling it (issue 16: on aces, late
  // in the run, some 200 frontiers lie behind gaps narrower than the robot; proving their
  // candidates unreachable by settling took the whole building's field, 230,000 cells, on every
  // tour). A breadth-first flood of c's connected component of the search's graph (the same
  // cells and moves: passable cells, 8-connected, no corner cutting; the moves are symmetric, so
  // the flood from c finds exactly the cells from which c can be reached) stops at the first
  // cell the search has reached (kReachable: a seed lies in the component), when the component is
  // exhausted without one (kUnreachable: no seed lies in it, so no cost ever becomes finite), or
  // after max_cells cells (kUnknown). Verdicts are kept per flooded cell until the next begin(),
  // so each component is flooded at most once per search. Equal to settling the field
  // completely where it answers (unit test).
  Reachability reachability(CellIndex c, std::size_t max_cells);
  // A verdict already found in this search (no flood): whether c was proven unreachable.
  bool known_unreachable(CellIndex c) const;
  std::size_t flooded_cells() const { return flooded_; }
  // A least-cost cell path from the start cell to the settled cell `goal` (status kOk only;
  // empty otherwise): from goal back to the start, each step to the first neighbour (in the
  // search's move order) whose settled cost plus the move's cost is exactly goal's cost, the
  // value Dijkstra's search assigned it from its predecessor. Its cost is cost_m(goal), the cost
  // of the path A* finds (the same moves and costs); the cells may differ among equally cheap
  // paths. For AstarPlanner::path_through.
  std::vector<CellIndex> path_to(CellIndex goal);
  bool settled(CellIndex c) const;

  CostFieldStatus status() const { return status_; }
  bool usable() const { return status_ == CostFieldStatus::kOk || status_ == CostFieldStatus::kEscaping; }
  // Where paths start: the robot's point, or the escape cell's centre.
  Point2 origin() const { return origin_; }
  Point2 start() const { return start_; }
  // The planner whose rules and costs the field follows (nullptr before the first begin()).
  const planning::AstarPlanner* planner() const { return planner_; }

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
  // Floods (reachability): flood_stamp_[i] == search_ marks a cell flooded in this search, with
  // the verdict of its flood in flood_verdicts_[flood_id_[i]].
  std::vector<uint32_t> flood_stamp_;
  std::vector<uint32_t> flood_id_;
  std::vector<Reachability> flood_verdicts_;
  std::vector<std::size_t> flood_queue_;
  std::size_t flooded_ = 0;
  bool reached_by_search(std::size_t i) const { return cost_stamp_[i] == search_; }
  // begin()'s bookkeeping: buffers sized for the grid, a new search number, the cost table.
  void new_search(const planning::DistanceGrid& grid, const planning::AstarPlanner& planner);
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
