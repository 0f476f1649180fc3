#pragma once
// The exploration state machine (BotLab's exploration states), as pure logic: fed the SLAM map
// and pose with their times, it decides where the robot should go and reports its state. No
// clock, no messages: the node (botlab/explore/node) and the in-process runner feed it.
//
//   INITIALIZING ----(first map and pose)----> EXPLORING_MAP
//   EXPLORING_MAP --(no reachable frontier on `completion_confirmations` map updates in a row)-->
//                                              RETURNING_HOME
//   RETURNING_HOME --(at rest for home_settle_s within home_tolerance_m of home)--> COMPLETED_EXPLORATION
//   any state ------(see FailureReason below)--> FAILED_EXPLORATION (terminal, with the reason)
//
// Exploring (B. Yamauchi, "A Frontier-Based Approach for Autonomous Exploration", CIRA 1997): on
// every map, small unknown holes are filled (fill_unknown_holes), the obstacle distance grid and
// the frontiers are recomputed, and the path cost from the robot to every cell (PathCostField).
// With no current target, the best frontier target (frontier_targets.hpp) is chosen and planned
// to with A*; a failed plan (a typed planning::PlanStatus) blacklists the target and the next
// best is tried. A current target is dropped when its frontier has disappeared (explored), when
// it is no longer reachable and safe, or when the robot has reached it (arrival_settle_s later
// the next target is chosen; one where the robot already stands is blacklisted: that spot does
// not see the frontier), and blacklisted when the remaining path length has not shrunk by
// progress_step_m for progress_timeout_s. Its path is replanned when the new map blocks a
// segment still ahead of the robot's projection on it (Clearance::segment_is_clear on the new
// grid). Frontiers with no
// reachable target are not blacklisted (a later map may open a way to them) but do not keep
// exploration going: when none is reachable, the robot returns home.
//
// Paths start at the robot's position (or, when SLAM puts the robot too close to an obstacle,
// go first to the nearest clear cell: PathCostField's escape) and end at the target; each
// waypoint's heading is the direction of the segment arriving at it.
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
#include "botlab/explore/frontier_targets.hpp"
#include "botlab/explore/frontier_tour.hpp"
#include "botlab/explore/frontiers.hpp"
#include "botlab/explore/map_updates.hpp"
#include "botlab/planning/astar.hpp"
#include "botlab/planning/distance_grid.hpp"

namespace botlab::explore {

enum class ExplorationState { kInitializing, kExploringMap, kReturningHome, kCompleted, kFailed };
// BotLab's names: "INITIALIZING", "EXPLORING_MAP", "RETURNING_HOME", "COMPLETED_EXPLORATION",
// "FAILED_EXPLORATION".
const char* to_string(ExplorationState state);

// The planner the explorer uses by default: a 0.17 m clearance radius and an obstacle cost that
// keeps paths off the walls. Why 0.17: clearance is measured between cell centres, and a point of
// a clear segment lies anywhere in a clear cell, so it can be up to two half-diagonals (0.071 m
// at 5 cm cells) nearer an obstacle's square than the centre distance; 0.17 m keeps the MBot's
// 0.10 m footprint off every wall square. (At 5 cm cells, 0.17 m admits cells whose centres are
// at least sqrt(13) cells = 0.18 m from any obstacle: one lane of a 0.35 m gap, three of 0.45 m.)
// The waypoints keep the cell path's clearance up to 0.3 m (AstarOptions::simplify_keep_clearance_m):
// 0.17 m is the least a path may have (a door), not what every shortcut is pulled to; in a
// corridor the robot stays as far off the walls as the obstacle cost put the cell path, the
// margin for SLAM's pose error (issue 16: contacts at door jambs with 5 cm of pose error).
planning::AstarOptions default_explorer_planner();

// The frontier order as a tour (issue 16, frontier_tour.hpp). When a target is chosen, every
// frontier's target is found on the complete path cost field and the frontiers are ordered as a
// short open tour from the robot through every target to home; the robot drives to the tour's
// first target. The legs' costs: from the robot, the path cost (PathCostField); between targets
// a and b (and to home), max(|a - b|, |cost(a) - cost(b)|), the best lower bound on the path
// between them the one field gives (triangle inequality), without a field per target. While the
// robot drives, the tour is planned again every replan_period_s (frontiers change as it maps);
// the target changes only when the tour through it is longer than the best tour by more than
// max(switch_margin_m, switch_fraction x its length).
//
// Bounded (issue 16: a cycle's cost must not grow with the building): the field is settled only
// up to horizon_m of path cost. A frontier whose candidate cells (frontier_targets.hpp) are all
// settled gets its exact target; one beyond (some candidate unsettled) enters the tour as a
// provisional stop at its frontier cell nearest its centroid, with the least cost its target can
// have (max of its straight-line bound and the least cost of its candidates, settled or not).
// When the best tour's first stop is provisional, the horizon grows (1.5x, at least past that
// stop's bound) and the tour is planned again, so the robot is only ever sent to an exact
// target; a complete field makes every stop exact (horizon_m = 0: complete at once, the tour
// before the bound).
struct TourOptions {
  bool enabled = true;           // false: the frontier with the best score (frontier_targets.hpp)
  bool end_at_home = true;       // the tour ends at home (exploration does)
  double replan_period_s = 5.0;  // [s] of simulated (input) time
  double switch_margin_m = 2.0;
  double switch_fraction = 0.15;
  int max_nodes = 80;       // frontiers in a tour: those with the cheapest targets
  double horizon_m = 10.0;  // [m of path cost] the field settled before planning (0: all of it)
  // When the best tour's first stop is provisional, its frontier's unsettled candidates are
  // first tested for reachability by a flood of their components of the planning graph
  // (PathCostField::reachability, at most this many cells per component; 0: off); when all are
  // unreachable the frontier is decided (no target, or the best settled candidate) and the tour
  // is planned again without settling further (issue 16: the frontiers behind gaps narrower than
  // the robot made every late tour on aces settle the whole building). Only the frontier the tour
  // wants next is flooded. The same targets as on the complete field; the same rule decides
  // whether home and a current target are reachable before settling the field to them.
  std::size_t unreachable_flood_cells = 50000;

  void check() const;  // throws std::invalid_argument naming the bad field
};

struct ExplorerOptions {
  planning::AstarOptions planner = default_explorer_planner();
  FrontierOptions frontiers;
  TargetOptions targets;
  TourOptions tour;
  int max_hole_cells = 9;        // unknown regions of at most this many cells are filled
  double escape_radius_m = 0.3;  // PathCostField escape search
  double blacklist_radius_m = 0.3;
  double arrival_tolerance_m = 0.1;       // a target is reached within this [m]
  double arrival_settle_s = 1.0;          // a frontier still there this long after arrival: blacklisted
  double progress_step_m = 0.1;           // the remaining path must shrink by this ...
  double progress_timeout_s = 20.0;       // ... within this, or the target is blacklisted
  int completion_confirmations = 2;       // map updates without a reachable frontier before going home
  int max_targets_per_update = 8;         // plans tried per map update before waiting for the next
  double home_tolerance_m = 0.05;         // BotLab: home reached within 0.05 m
  double home_settle_s = 0.5;             // at rest (see stopped_motion_m) within the tolerance this long: completed
  double home_retry_after_s = 3.0;        // stopped outside the tolerance this long: path re-sent
  double stopped_motion_m = 0.005;        // "at rest": the pose stays within this of where it came to rest
  double home_progress_timeout_s = 60.0;  // returning home without progress this long: failed
  int max_home_plan_failures = 5;         // consecutive failed home plans: failed
  // A home plan that fails at planner.robot_radius_m is tried again at this clearance radius
  // (0: not): the robot drove here, so a way back exists, but SLAM's map may since have moved a
  // door jamb a cell inwards. Above the 0.10 m footprint; the follower slows near walls. Used
  // only when below planner.robot_radius_m. The same radius serves exploration when frontiers
  // are left, none is reachable at planner.robot_radius_m and neither is home (the map has sealed
  // the robot in): the next target is then chosen on a path cost field and planned at this radius
  // (a "narrow" target, followed and checked at it), before the robot gives up and goes home
  // (freiburg-079 seed 3 went home with 92 % explored, its way back through a door SLAM had
  // narrowed). Frontiers behind narrow gaps while home is reachable are left, as before.
  double home_fallback_radius_m = 0.13;
  int max_blocked_updates = 5;  // maps in a row with the robot boxed in: failed
  double max_time_s = 0.0;      // exploring + returning longer than this: failed (0: no limit)
  std::optional<Pose2> home;    // default: the first pose received
  // Update the hole-filled map, the distance grid and the frontiers only where the map changed
  // (map_updates.hpp, DistanceGrid::update(map, changed)): the same results at a cost that
  // follows the changes, not the map's size. false: recompute everything on every map (the
  // method before issue 16, kept for comparison).
  bool incremental_updates = true;
  // A frontier cell that a reached target saw (within targets.search_radius_m, in sight) and
  // that is still a frontier cell arrival_settle_s later cannot be resolved from there: its
  // unknown neighbours lie where no ray from the target reaches (a narrow wedge, a grazing wall).
  // Such cells are given up while they keep the log-odds they had (issue 16: on the aces world
  // the tips of the rooms seen through doors kept the explorer going for hours). false: only
  // the target point is blacklisted, as before.
  bool give_up_seen_frontier_cells = true;
  // A goal the path cost field has settled at a cost of at least this [m] takes the field's
  // least-cost path (PathCostField::path_to, AstarPlanner::path_through) instead of an A* search
  // (issue 16: A* across the building took 60-130 ms of CPU on aces, to targets the field had
  // just settled); nearer goals are planned by A* as before (cheap, and the same paths as before
  // on small worlds: among equally cheap paths the two may pick different ones). 0: every
  // settled goal; +infinity: never.
  double field_path_min_m = 10.0;

  void check() const;  // throws std::invalid_argument naming the bad field
};

struct StateVisit {
  ExplorationState state = ExplorationState::kInitializing;
  TimestampUs utime = 0;  // when the state was entered (time of the input that caused it)
};

struct ExplorerCounters {
  uint64_t map_updates = 0;
  uint64_t pose_updates = 0;
  uint64_t paths_sent = 0;  // including stop (empty) paths
  uint64_t targets_chosen = 0;
  uint64_t targets_explored = 0;         // the frontier disappeared while driving to it
  uint64_t targets_reached = 0;          // reached with the frontier still there
  uint64_t targets_dropped = 0;          // no longer reachable or safe
  uint64_t replans_blocked = 0;          // path blocked by a new map, replanned
  uint64_t tours_planned = 0;            // frontier tours planned (TourOptions)
  uint64_t targets_switched = 0;         // the current target given up for a much shorter tour
  uint64_t frontier_cells_given_up = 0;  // seen from a reached target and still frontier cells
  uint64_t planning_failures = 0;        // A* failures (targets and home)
  uint64_t paths_from_field = 0;         // paths taken from the settled path cost field instead of A*
  uint64_t home_plans = 0;
  uint64_t home_fallback_plans = 0;  // home plans found only at home_fallback_radius_m
  uint64_t narrow_targets = 0;       // frontier targets reachable only at home_fallback_radius_m
};

struct ExplorerStatus {
  ExplorationState state = ExplorationState::kInitializing;
  std::string failure_reason;  // set in kFailed
  std::size_t frontiers = 0;   // of the last map
  std::size_t reachable_frontiers = 0;
  std::size_t unreachable_frontiers = 0;
  std::optional<Point2> target;  // the current frontier target
  // The last frontier tour: the targets in the order planned (the current target first), then
  // home when the tour ends there. Empty without a tour.
  std::vector<Point2> tour;
  double tour_length_m = 0.0;      // its length from the robot, on the tour's leg costs
  std::vector<StateVisit> visits;  // every state entered, in order
  ExplorerCounters counters;
};

// One map update's work: wall-clock milliseconds per stage (measured for reports only: no decision
// depends on them, so a run's decisions stay a function of its inputs) and what it found.
struct ExplorerCycle {
  TimestampUs utime = 0;  // the map's time
  double holes_ms = 0.0;  // taking the map in: change detection, hole filling
  double distance_grid_ms = 0.0;
  double frontiers_ms = 0.0;
  double cost_field_ms = 0.0;  // seeding the path cost field (0 when the state does not need it)
  double targets_ms = 0.0;     // target choice (settling the field as far as it needs), A*, path checks
  double astar_ms = 0.0;       // of targets_ms: the A* plans (to targets and home)
  double total_ms = 0.0;
  double total_cpu_ms = 0.0;         // the same update in CPU time of the calling thread (wall time under load is more)
  double decide_cpu_ms = 0.0;        // of total_cpu_ms: the state's step (cost field, target choice and tour, A*)
  std::size_t changed_cells = 0;     // cells of the planning map that changed (all when full)
  std::size_t cost_field_cells = 0;  // cells of the path cost field settled
  std::size_t flooded_cells = 0;     // cells flooded to prove candidates unreachable (PathCostField::reachability)
  ExplorationState state = ExplorationState::kInitializing;  // after the update
  std::size_t frontiers = 0;
  std::size_t frontier_cells = 0;
};

// The cycles' stage times as one series per stage [ms], in cycle order (for percentiles).
struct CycleStageSeries {
  std::vector<double> holes, distance_grid, frontiers, cost_field, targets, astar, total, total_cpu, decide_cpu;
};
CycleStageSeries stage_series(const std::vector<ExplorerCycle>& cycles);

// What to do after an input.
struct ExplorerOutput {
  // A path to send to the motion controller now; an empty vector means stop.
  std::optional<std::vector<Pose2>> path;
  bool state_changed = false;
};

class Explorer {
 public:
  explicit Explorer(ExplorerOptions options = {});

  ExplorerOutput on_pose(TimestampUs utime, const Pose2& pose);
  ExplorerOutput on_map(TimestampUs utime, const OccupancyGrid& map);

  const ExplorerStatus& status() const { return status_; }
  ExplorationState state() const { return status_.state; }
  bool finished() const {
    return status_.state == ExplorationState::kCompleted || status_.state == ExplorationState::kFailed;
  }
  std::optional<Pose2> home() const { return home_; }
  const TargetBlacklist& blacklist() const { return blacklist_; }
  const std::vector<Frontier>& frontiers() const { return frontiers_; }
  const std::vector<Point2>& current_path() const { return path_; }
  // The map the explorer plans on (the last map, holes filled) and its distance grid.
  const OccupancyGrid& planning_map() const { return map_; }
  const planning::DistanceGrid& distance_grid() const { return grid_; }
  const ExplorerOptions& options() const { return options_; }
  const std::vector<ExplorerCycle>& cycles() const { return cycles_; }
  // Every frontier target chosen, in order (the tour as driven).
  const std::vector<Point2>& target_history() const { return target_history_; }

 private:
  void enter(ExplorationState state, TimestampUs utime, ExplorerOutput& out);
  void fail(const std::string& reason, TimestampUs utime, ExplorerOutput& out);
  void send(std::vector<Point2> path, ExplorerOutput& out, TimestampUs utime);
  void stop(ExplorerOutput& out, TimestampUs utime);
  void map_step(TimestampUs utime, ExplorerOutput& out);
  void explore_step(TimestampUs utime, ExplorerOutput& out);
  // explore_step's parts: false when the robot cannot plan from where it is (failed or stopped);
  // true when the current target stays (still driving, or replanned), else it is dropped and
  // `choice` may hold the next; the next target chosen and planned to, or home.
  bool field_allows_exploring(TimestampUs utime, ExplorerOutput& out);
  bool keep_or_drop_target(TimestampUs utime, ExplorerOutput& out, std::optional<TargetChoice>& choice);
  void choose_target(TimestampUs utime, ExplorerOutput& out, TargetChoice choice);
  void home_step(TimestampUs utime, ExplorerOutput& out);
  bool plan_to(Point2 goal, std::vector<Point2>& path, planning::PlanStatus& status,
               planning::AstarPlanner* planner = nullptr);
  // The planner for the current target: the fallback one for a narrow target, else nullptr (the default).
  planning::AstarPlanner* target_planner() { return narrow_target_ ? &home_fallback_planner_ : nullptr; }
  // No frontier reachable: the choice on a field at home_fallback_radius_m (narrow_target_ set when
  // it has a target).
  TargetChoice narrow_choice(TimestampUs utime);
  bool path_ahead_is_clear() const;
  // Whether the cell is reachable on the complete field: by a flood of its component
  // (TourOptions::unreachable_flood_cells), else by settling the field up to it.
  bool cell_reachable(CellIndex c);
  double remaining_path_m() const;
  void drop_target();
  void check_time(TimestampUs utime, ExplorerOutput& out);
  // give_up_seen_frontier_cells: marks the frontier cells `from` sees, and removes given-up cells
  // from frontiers_.
  void give_up_frontier_cells_seen_from(CellIndex from);
  void drop_given_up_cells();
  // The next target: by tour (TourOptions) or by score; `keep` (tour only) is the current target,
  // kept unless the best tour is much shorter.
  TargetChoice next_choice(TimestampUs utime, const std::optional<FrontierTarget>& keep);
  TargetChoice tour_choice(TimestampUs utime, const std::optional<FrontierTarget>& keep);
  // A stop of a tour: a frontier's exact target, or a provisional one beyond the settled field.
  struct TourStop {
    FrontierTarget target;
    bool exact = true;
  };
  // The stops on the field as settled so far (exact and provisional, the cheapest max_nodes,
  // `keep` first), counting reachable and unreachable frontiers in `choice`.
  std::vector<TourStop> tour_stops(const std::optional<FrontierTarget>& keep, TargetChoice& choice);
  // The frontier's candidates (CandidateCache) less those proven unreachable
  // (TourOptions::unreachable_flood_cells); valid until the next call.
  const std::vector<TargetCandidate>& reachable_candidates(const Frontier& f);
  // Floods the components of f's unsettled candidates (PathCostField::reachability) until one is
  // not unreachable; true when every one was newly proven unreachable (the frontier is decided).
  bool flood_candidates(const Frontier& f);
  // Orders the stops as a tour from the field's origin (then home); the order of stop indices.
  std::vector<std::size_t> order_stops(const std::vector<TourStop>& stops, bool keep_first);

  ExplorerOptions options_;
  planning::AstarPlanner planner_;
  planning::AstarPlanner home_fallback_planner_;
  ExplorerStatus status_;
  TargetBlacklist blacklist_;

  std::optional<Pose2> home_;
  std::optional<StampedPose2> pose_;
  bool have_map_ = false;
  OccupancyGrid map_;
  planning::DistanceGrid grid_;
  std::vector<Frontier> frontiers_;
  PathCostField field_;
  HoleFilledMap holes_;
  FrontierTracker tracker_;
  CandidateCache candidates_;  // the frontiers' target candidates, kept while their neighbourhood is unchanged
  std::vector<TargetCandidate> reachable_scratch_;  // reachable_candidates' answer
  std::vector<ExplorerCycle> cycles_;
  std::vector<Point2> target_history_;
  std::unordered_map<std::size_t, CellOdds> given_up_;  // cell index -> its log-odds when given up
  double step_cost_field_ms_ = 0.0;                     // explore_step / home_step time of the current map update
  double step_targets_ms_ = 0.0;
  double step_astar_ms_ = 0.0;

  std::vector<Point2> path_;  // the path sent last (empty: none or stop)
  std::optional<FrontierTarget> target_;
  bool narrow_target_ = false;             // target_ was planned at home_fallback_radius_m
  std::optional<TimestampUs> arrived_us_;  // when the robot first came within arrival tolerance
  double best_remaining_m_ = 0.0;
  TimestampUs last_progress_us_ = 0;
  int no_frontier_updates_ = 0;
  int blocked_updates_ = 0;
  int home_plan_failures_ = 0;
  StampedPose2 motion_anchor_;               // pose at the start of the current stillness window
  std::optional<TimestampUs> started_us_;    // first entry into EXPLORING_MAP
  std::optional<TimestampUs> last_tour_us_;  // when the tour was last planned
};

}  // namespace botlab::explore
