#include "botlab/common/robot_model.hpp"
#include "botlab/explore/explorer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>

#include "botlab/common/grid_traversal.hpp"
#include "botlab/planning/clearance.hpp"

namespace botlab::explore {
namespace {

double dist(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }
Point2 point_of(const Pose2& p) { return {p.x, p.y}; }
double seconds_between(TimestampUs from, TimestampUs to) { return us_to_seconds(to - from); }
constexpr double kInfinity = std::numeric_limits<double>::infinity();
double squared(double v) { return v * v; }

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// CPU time of the calling thread [ms] (POSIX CLOCK_THREAD_CPUTIME_ID).
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

// The point of a polyline nearest p: on segment `segment` (joining points segment and
// segment + 1), at `point`. Ties go to the earlier segment.
struct PathProjection {
  std::size_t segment = 0;
  Point2 point;
};

Point2 closest_point_on_segment(Point2 a, Point2 b, Point2 p) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double len_sq = dx * dx + dy * dy;
  const double t = len_sq <= 0.0 ? 0.0 : std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len_sq, 0.0, 1.0);
  return {a.x + t * dx, a.y + t * dy};
}

// path.size() >= 2.
PathProjection project_on_path(const std::vector<Point2>& path, Point2 p) {
  PathProjection best{0, closest_point_on_segment(path[0], path[1], p)};
  double best_d = dist(p, best.point);
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Point2 q = closest_point_on_segment(path[i], path[i + 1], p);
    const double d = dist(p, q);
    if (d < best_d) {
      best_d = d;
      best = {i, q};
    }
  }
  return best;
}

}  // namespace

CycleStageSeries stage_series(const std::vector<ExplorerCycle>& cycles) {
  CycleStageSeries s;
  for (const ExplorerCycle& c : cycles) {
    s.holes.push_back(c.holes_ms);
    s.distance_grid.push_back(c.distance_grid_ms);
    s.frontiers.push_back(c.frontiers_ms);
    s.cost_field.push_back(c.cost_field_ms);
    s.targets.push_back(c.targets_ms);
    s.astar.push_back(c.astar_ms);
    s.total.push_back(c.total_ms);
    s.total_cpu.push_back(c.total_cpu_ms);
    s.decide_cpu.push_back(c.decide_cpu_ms);
  }
  return s;
}

const char* to_string(ExplorationState state) {
  switch (state) {
    case ExplorationState::kInitializing: return "INITIALIZING";
    case ExplorationState::kExploringMap: return "EXPLORING_MAP";
    case ExplorationState::kReturningHome: return "RETURNING_HOME";
    case ExplorationState::kCompleted: return "COMPLETED_EXPLORATION";
    case ExplorationState::kFailed: return "FAILED_EXPLORATION";
  }
  return "UNKNOWN";
}

planning::AstarOptions default_explorer_planner() {
  planning::AstarOptions o;
  o.robot_radius_m = kMbotClassic.planning_radius_m();  // 0.17 m
  o.obstacle_cost_weight_m = 0.5;
  o.obstacle_cost_distance_m = 0.3;
  o.obstacle_cost_exponent = 2.0;
  o.simplify_keep_clearance_m = 0.3;
  return o;
}

void TourOptions::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("TourOptions: ") + what);
  };
  require(std::isfinite(replan_period_s) && replan_period_s > 0.0, "replan_period_s must be > 0");
  require(std::isfinite(switch_margin_m) && switch_margin_m >= 0.0, "switch_margin_m must be >= 0");
  require(std::isfinite(switch_fraction) && switch_fraction >= 0.0, "switch_fraction must be >= 0");
  require(max_nodes >= 1, "max_nodes must be >= 1");
  require(std::isfinite(horizon_m) && horizon_m >= 0.0, "horizon_m must be >= 0 (0: the whole field)");
}

void ExplorerOptions::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("ExplorerOptions: ") + what);
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  frontiers.check();
  targets.check();
  tour.check();
  require(targets.min_clearance_m > planner.robot_radius_m,
          "targets.min_clearance_m must exceed planner.robot_radius_m (targets must be clear)");
  require(max_hole_cells >= 0, "max_hole_cells must be >= 0");
  require(non_negative(escape_radius_m), "escape_radius_m must be >= 0");
  require(non_negative(blacklist_radius_m), "blacklist_radius_m must be >= 0");
  require(positive(arrival_tolerance_m), "arrival_tolerance_m must be > 0");
  require(non_negative(arrival_settle_s), "arrival_settle_s must be >= 0");
  require(positive(progress_step_m), "progress_step_m must be > 0");
  require(positive(progress_timeout_s), "progress_timeout_s must be > 0");
  require(completion_confirmations >= 1, "completion_confirmations must be >= 1");
  require(max_targets_per_update >= 1, "max_targets_per_update must be >= 1");
  require(positive(home_tolerance_m), "home_tolerance_m must be > 0");
  require(non_negative(home_settle_s), "home_settle_s must be >= 0");
  require(positive(home_retry_after_s), "home_retry_after_s must be > 0");
  require(positive(stopped_motion_m), "stopped_motion_m must be > 0");
  require(positive(home_progress_timeout_s), "home_progress_timeout_s must be > 0");
  require(max_home_plan_failures >= 1, "max_home_plan_failures must be >= 1");
  require(non_negative(home_fallback_radius_m), "home_fallback_radius_m must be >= 0 (0: off)");
  require(max_blocked_updates >= 1, "max_blocked_updates must be >= 1");
  require(field_path_min_m >= 0.0, "field_path_min_m must be >= 0 (+infinity: never)");
  require(non_negative(max_time_s), "max_time_s must be >= 0 (0: no limit)");
  require(!home || (std::isfinite(home->x) && std::isfinite(home->y) && std::isfinite(home->theta)),
          "home must be finite");
}

Explorer::Explorer(ExplorerOptions options)
    : options_((options.check(), std::move(options))),
      planner_(options_.planner),
      home_fallback_planner_([this] {
        planning::AstarOptions o = options_.planner;
        if (options_.home_fallback_radius_m > 0.0) o.robot_radius_m = options_.home_fallback_radius_m;
        return o;
      }()),
      blacklist_(options_.blacklist_radius_m),
      home_(options_.home),
      holes_(options_.max_hole_cells),
      tracker_(options_.frontiers),
      candidates_(options_.targets) {
  status_.visits.push_back({ExplorationState::kInitializing, 0});
}

void Explorer::enter(ExplorationState state, TimestampUs utime, ExplorerOutput& out) {
  if (status_.state == state) return;
  status_.state = state;
  status_.visits.push_back({state, utime});
  out.state_changed = true;
  if (state == ExplorationState::kExploringMap && !started_us_) started_us_ = utime;
}

void Explorer::fail(const std::string& reason, TimestampUs utime, ExplorerOutput& out) {
  status_.failure_reason = reason;
  target_.reset();
  status_.target.reset();
  enter(ExplorationState::kFailed, utime, out);
  stop(out, utime);
}

void Explorer::send(std::vector<Point2> path, ExplorerOutput& out, TimestampUs utime) {
  path_ = std::move(path);
  std::vector<Pose2> poses;
  poses.reserve(path_.size());
  for (std::size_t i = 0; i < path_.size(); ++i) {
    double theta = pose_ ? pose_->pose.theta : 0.0;
    if (i > 0) theta = std::atan2(path_[i].y - path_[i - 1].y, path_[i].x - path_[i - 1].x);
    poses.push_back({path_[i].x, path_[i].y, theta});
  }
  out.path = std::move(poses);
  ++status_.counters.paths_sent;
  best_remaining_m_ = remaining_path_m();
  last_progress_us_ = utime;
}

void Explorer::stop(ExplorerOutput& out, TimestampUs utime) {
  if (path_.empty() && status_.counters.paths_sent > 0) return;  // already stopped
  send({}, out, utime);
}

void Explorer::drop_target() {
  target_.reset();
  narrow_target_ = false;
  status_.target.reset();
  arrived_us_.reset();
}

void Explorer::check_time(TimestampUs utime, ExplorerOutput& out) {
  if (options_.max_time_s > 0.0 && started_us_ && !finished() &&
      seconds_between(*started_us_, utime) > options_.max_time_s) {
    fail("time limit: exploring and returning home took more than " + std::to_string(options_.max_time_s) + " s", utime,
         out);
  }
}

double Explorer::remaining_path_m() const {
  if (path_.size() < 2 || !pose_) return 0.0;
  const Point2 p = point_of(pose_->pose);
  const auto [i, q] = project_on_path(path_, p);
  double remaining = dist(p, q) + dist(q, path_[i + 1]);
  for (std::size_t k = i + 1; k + 1 < path_.size(); ++k) remaining += dist(path_[k], path_[k + 1]);
  return remaining;
}

bool Explorer::path_ahead_is_clear() const {
  if (path_.size() < 2 || !pose_) return true;
  // From the robot's projection on the path, not the robot itself: this asks whether the map has
  // changed the path, not whether the robot has strayed a little from it.
  const auto [i, q] = project_on_path(path_, point_of(pose_->pose));
  std::vector<Point2> ahead{q};
  ahead.insert(ahead.end(), path_.begin() + static_cast<std::ptrdiff_t>(i) + 1, path_.end());
  const double radius_m = narrow_target_ ? options_.home_fallback_radius_m : options_.planner.robot_radius_m;
  const planning::Clearance rule = planning::Clearance::for_endpoints(grid_, radius_m, q, path_.back());
  return rule.path_is_clear(ahead);
}

bool Explorer::plan_to(Point2 goal, std::vector<Point2>& path, planning::PlanStatus& status,
                       planning::AstarPlanner* planner) {
  const Point2 robot = point_of(pose_->pose);
  const Point2 from = field_.status() == CostFieldStatus::kEscaping ? field_.origin() : robot;
  const Clock::time_point t = Clock::now();
  planning::AstarPlanner& p = planner ? *planner : planner_;
  planning::PlanResult result;
  // A goal the field has settled: its least-cost path is in the field already (the same rules
  // and costs as A*), no search needed. A planner with a search limit plans by A* (its limit
  // says how much search a plan may take).
  const CellIndex goal_cell = grid_.world_to_cell(goal);
  const bool unlimited = p.options().max_expansions == std::numeric_limits<std::size_t>::max();
  if (unlimited && field_.status() == CostFieldStatus::kOk && field_.planner() == &p && field_.start().x == robot.x &&
      field_.start().y == robot.y && field_.settled(goal_cell) &&
      field_.cost_m(goal_cell) >= options_.field_path_min_m) {
    std::vector<CellIndex> cells = field_.path_to(goal_cell);
    if (!cells.empty()) {
      result = p.path_through(grid_, robot, goal, std::move(cells), field_.cost_m(goal_cell));
      ++status_.counters.paths_from_field;
    }
  }
  if (!result.found()) result = p.plan(grid_, from, goal);
  step_astar_ms_ += ms_since(t);
  status = result.status;
  if (!result.found()) {
    ++status_.counters.planning_failures;
    return false;
  }
  path.clear();
  if (field_.status() == CostFieldStatus::kEscaping) path.push_back(robot);
  path.insert(path.end(), result.waypoints.begin(), result.waypoints.end());
  return true;
}

ExplorerOutput Explorer::on_pose(TimestampUs utime, const Pose2& pose) {
  ExplorerOutput out;
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) return out;
  if (pose_ && utime < pose_->utime) return out;  // out of order: ignored
  ++status_.counters.pose_updates;
  if (!pose_) motion_anchor_ = {utime, pose};
  pose_ = StampedPose2{utime, pose};
  if (!home_) home_ = pose;
  if (finished()) return out;
  if (status_.state == ExplorationState::kInitializing) {
    if (have_map_) {
      enter(ExplorationState::kExploringMap, utime, out);
      explore_step(utime, out);
    }
    return out;
  }
  check_time(utime, out);
  if (finished()) return out;

  // Progress along the current path.
  if (!path_.empty()) {
    const double remaining = remaining_path_m();
    if (remaining < best_remaining_m_ - options_.progress_step_m) {
      best_remaining_m_ = remaining;
      last_progress_us_ = utime;
    }
  }
  const Point2 here = point_of(pose);
  if (status_.state == ExplorationState::kExploringMap && target_) {
    if (!arrived_us_ && dist(here, target_->point) <= options_.arrival_tolerance_m) arrived_us_ = utime;
    if (!arrived_us_ && seconds_between(last_progress_us_, utime) > options_.progress_timeout_s) {
      blacklist_.add(target_->point, "no progress for " + std::to_string(options_.progress_timeout_s) + " s", utime);
      drop_target();
      explore_step(utime, out);
    }
    return out;
  }
  if (status_.state == ExplorationState::kReturningHome) {
    // Stillness: the pose has stayed within stopped_motion_m of the anchor since its time.
    if (dist(here, point_of(motion_anchor_.pose)) > options_.stopped_motion_m) motion_anchor_ = {utime, pose};
    const double still_s = seconds_between(motion_anchor_.utime, utime);
    const double to_home = dist(here, point_of(*home_));
    if (to_home <= options_.home_tolerance_m) {
      // Home once the robot has come to rest within the tolerance (the controller may still be
      // closing in on its own, tighter, tolerance).
      if (still_s >= options_.home_settle_s) {
        enter(ExplorationState::kCompleted, utime, out);
        stop(out, utime);
      }
      return out;
    }
    // Stopped short of home (the controller's own tolerance, or a pose correction): send the
    // path again.
    if (still_s >= options_.home_retry_after_s) {
      motion_anchor_ = {utime, pose};
      home_step(utime, out);
      return out;
    }
    if (seconds_between(last_progress_us_, utime) > options_.home_progress_timeout_s) {
      fail("no progress returning home for " + std::to_string(options_.home_progress_timeout_s) + " s", utime, out);
    }
  }
  return out;
}

ExplorerOutput Explorer::on_map(TimestampUs utime, const OccupancyGrid& map) {
  ExplorerOutput out;
  if (map.width() <= 0 || map.height() <= 0) return out;
  ++status_.counters.map_updates;
  ExplorerCycle cycle;
  cycle.utime = utime;
  const Clock::time_point start = Clock::now();
  const double start_cpu_ms = thread_cpu_ms();
  Clock::time_point t = start;
  if (options_.incremental_updates) {
    const std::vector<std::size_t>& changed = holes_.update(map);
    map_ = holes_.map();
    cycle.changed_cells = changed.size();
    cycle.holes_ms = ms_since(t);
    t = Clock::now();
    grid_.update(map_, changed);
    candidates_.note_changes(grid_, changed, holes_.full());
    cycle.distance_grid_ms = ms_since(t);
    t = Clock::now();
    frontiers_ = tracker_.update(map_, changed);
    cycle.frontier_cells = tracker_.frontier_cells();
  } else {
    map_ = map;
    fill_unknown_holes(map_, options_.max_hole_cells);
    cycle.changed_cells = map_.num_cells();
    cycle.holes_ms = ms_since(t);
    t = Clock::now();
    grid_.update(map_);
    candidates_.note_changes(grid_, {}, true);
    cycle.distance_grid_ms = ms_since(t);
    t = Clock::now();
    frontiers_ = find_frontiers(map_, options_.frontiers);
    for (const Frontier& f : frontiers_) cycle.frontier_cells += f.cells.size();
  }
  if (options_.give_up_seen_frontier_cells) drop_given_up_cells();
  cycle.frontiers_ms = ms_since(t);
  cycle.frontiers = frontiers_.size();
  have_map_ = true;
  status_.frontiers = frontiers_.size();
  step_cost_field_ms_ = 0.0;
  step_targets_ms_ = 0.0;
  step_astar_ms_ = 0.0;
  const double decide_start_cpu_ms = thread_cpu_ms();
  map_step(utime, out);
  cycle.decide_cpu_ms = thread_cpu_ms() - decide_start_cpu_ms;
  cycle.cost_field_ms = step_cost_field_ms_;
  cycle.targets_ms = step_targets_ms_;
  cycle.astar_ms = step_astar_ms_;
  cycle.cost_field_cells = field_.reached_cells();
  cycle.flooded_cells = field_.flooded_cells();
  cycle.state = status_.state;
  cycle.total_ms = ms_since(start);
  cycle.total_cpu_ms = thread_cpu_ms() - start_cpu_ms;
  cycles_.push_back(cycle);
  return out;
}

void Explorer::map_step(TimestampUs utime, ExplorerOutput& out) {
  if (finished() || !pose_) return;
  if (status_.state == ExplorationState::kInitializing) enter(ExplorationState::kExploringMap, utime, out);
  check_time(utime, out);
  if (finished()) return;
  if (status_.state == ExplorationState::kExploringMap) {
    explore_step(utime, out);
  } else if (status_.state == ExplorationState::kReturningHome) {
    if (path_.empty() || !path_ahead_is_clear()) {
      if (!path_.empty()) ++status_.counters.replans_blocked;
      home_step(utime, out);
    }
  }
}

void Explorer::explore_step(TimestampUs utime, ExplorerOutput& out) {
  Clock::time_point t = Clock::now();
  // Lazily: the target choice settles only the part of the field it needs.
  field_.begin(grid_, planner_, point_of(pose_->pose), options_.escape_radius_m);
  step_cost_field_ms_ += ms_since(t);
  t = Clock::now();
  struct AddTime {
    Clock::time_point from;
    double& to;
    ~AddTime() { to += ms_since(from); }
  } targets_time{t, step_targets_ms_};
  if (!field_allows_exploring(utime, out)) return;
  // By score: every map (the lazy field settles little). By tour: only when a target is needed.
  std::optional<TargetChoice> choice;
  if (!options_.tour.enabled) choice = next_choice(utime, std::nullopt);
  if (target_ && keep_or_drop_target(utime, out, choice)) return;
  choose_target(utime, out, choice ? std::move(*choice) : next_choice(utime, std::nullopt));
}

bool Explorer::field_allows_exploring(TimestampUs utime, ExplorerOutput& out) {
  if (field_.status() == CostFieldStatus::kStartOutsideMap) {
    fail("the robot is outside the map (start_outside_map)", utime, out);
    return false;
  }
  if (field_.status() == CostFieldStatus::kStartBlocked) {
    if (++blocked_updates_ >= options_.max_blocked_updates) {
      fail("the robot is boxed in: no clear cell within " + std::to_string(options_.escape_radius_m) + " m on " +
               std::to_string(blocked_updates_) + " maps in a row",
           utime, out);
    } else {
      stop(out, utime);
    }
    return false;
  }
  blocked_updates_ = 0;
  return true;
}

bool Explorer::keep_or_drop_target(TimestampUs utime, ExplorerOutput& out, std::optional<TargetChoice>& choice) {
  const double frontier_distance = distance_to_frontiers(frontiers_, map_, target_->point);
  const bool frontier_gone = frontier_distance > options_.targets.search_radius_m + 2.0 * map_.meters_per_cell();
  // Reachable: along the path when it is still clear (no field needed: settling it as far as a
  // distant target would cost a search of much of the building on every map), else by the field.
  const bool path_clear = path_ahead_is_clear();
  const bool reachable = path_clear || cell_reachable(target_->cell);
  const bool still_safe =
      reachable && static_cast<double>(grid_.distance_m(target_->cell)) >= options_.targets.min_clearance_m;
  const bool tour_due = options_.tour.enabled &&
                        (!last_tour_us_ || seconds_between(*last_tour_us_, utime) >= options_.tour.replan_period_s);
  if (frontier_gone) {
    ++status_.counters.targets_explored;
    drop_target();
  } else if (!still_safe) {
    ++status_.counters.targets_dropped;
    drop_target();
  } else if (arrived_us_ && seconds_between(*arrived_us_, utime) >= options_.arrival_settle_s) {
    // Reached, and the frontier is still there (perhaps smaller, or moved on): choose afresh.
    // Should the best target again be where the robot stands, it is blacklisted below.
    ++status_.counters.targets_reached;
    if (options_.give_up_seen_frontier_cells) {
      give_up_frontier_cells_seen_from(target_->cell);
      drop_given_up_cells();
      choice.reset();  // the frontier list changed
    }
    drop_target();
  } else if (!path_clear) {
    ++status_.counters.replans_blocked;
    std::vector<Point2> path;
    planning::PlanStatus plan_status;
    if (plan_to(target_->point, path, plan_status, target_planner())) {
      send(std::move(path), out, utime);
      return true;
    }
    blacklist_.add(target_->point, std::string("replanning failed: ") + planning::to_string(plan_status), utime);
    drop_target();
    choice = next_choice(utime, std::nullopt);
  } else if (tour_due && !arrived_us_) {
    TargetChoice replanned = next_choice(utime, target_);
    if (!replanned.best ||
        (replanned.best->point.x == target_->point.x && replanned.best->point.y == target_->point.y)) {
      return true;  // keep driving
    }
    ++status_.counters.targets_switched;
    drop_target();
    choice = std::move(replanned);
  } else {
    return true;  // keep driving
  }
  return false;
}

bool Explorer::cell_reachable(CellIndex c) {
  const std::size_t limit = options_.tour.unreachable_flood_cells;
  const Reachability r = limit > 0 ? field_.reachability(c, limit) : Reachability::kUnknown;
  if (r != Reachability::kUnknown) return r == Reachability::kReachable;
  field_.settle_cell(c);
  return field_.reachable(c);
}

TargetChoice Explorer::narrow_choice(TimestampUs utime) {
  TargetChoice choice;
  const double r = options_.home_fallback_radius_m;
  if (frontiers_.empty() || !(r > 0.0 && r < options_.planner.robot_radius_m) || !home_) return choice;
  // Only when the map has sealed the robot in (home, where it came from, is not reachable at the
  // planning radius either): frontiers behind narrow gaps elsewhere are left, as before.
  if (cell_reachable(grid_.world_to_cell(point_of(*home_)))) return choice;
  field_.begin(grid_, home_fallback_planner_, point_of(pose_->pose), options_.escape_radius_m);
  if (!field_.usable()) return choice;
  choice = next_choice(utime, std::nullopt);
  narrow_target_ = choice.best.has_value();
  return choice;
}

void Explorer::choose_target(TimestampUs utime, ExplorerOutput& out, TargetChoice choice) {
  const Point2 robot = point_of(pose_->pose);
  narrow_target_ = false;
  if (!choice.best) choice = narrow_choice(utime);
  for (int attempt = 0; attempt < options_.max_targets_per_update && choice.best; ++attempt) {
    const FrontierTarget candidate = *choice.best;
    if (dist(candidate.point, robot) <= options_.arrival_tolerance_m) {
      // The robot is there already and the frontier is still there: this spot does not see it.
      blacklist_.add(candidate.point, "reached, frontier still there", utime);
      if (options_.give_up_seen_frontier_cells) {
        give_up_frontier_cells_seen_from(candidate.cell);
        drop_given_up_cells();
      }
      choice = next_choice(utime, std::nullopt);
      continue;
    }
    std::vector<Point2> path;
    planning::PlanStatus plan_status;
    if (plan_to(candidate.point, path, plan_status, target_planner())) {
      if (narrow_target_) ++status_.counters.narrow_targets;
      target_ = candidate;
      status_.target = candidate.point;
      target_history_.push_back(candidate.point);
      ++status_.counters.targets_chosen;
      no_frontier_updates_ = 0;
      send(std::move(path), out, utime);
      return;
    }
    blacklist_.add(candidate.point, std::string("planning failed: ") + planning::to_string(plan_status), utime);
    choice = next_choice(utime, std::nullopt);
  }
  if (choice.best) {  // every attempt failed this time; try again on the next map
    stop(out, utime);
    return;
  }
  if (++no_frontier_updates_ >= options_.completion_confirmations) {
    enter(ExplorationState::kReturningHome, utime, out);
    last_progress_us_ = utime;
    home_step(utime, out);
  } else {
    stop(out, utime);
  }
}

void Explorer::give_up_frontier_cells_seen_from(CellIndex from) {
  const double m = map_.meters_per_cell();
  const Point2 p = map_.cell_center(from);
  const double radius = options_.targets.search_radius_m + 1e-9;
  const GridFrame frame{map_.origin(), m};
  for (const Frontier& f : frontiers_) {
    for (const CellIndex& c : f.cells) {
      const Point2 q = map_.cell_center(c);
      if (std::hypot(q.x - p.x, q.y - p.y) > radius) continue;
      const bool sees = traverse_segment(frame, p, q, CornerRule::kExact, [&](CellIndex k) {
                          return grid_.contains(k) && !grid_.is_obstacle(k);
                        }) == TraversalEnd::kComplete;
      if (!sees) continue;
      if (given_up_.emplace(grid_.index(c), map_.log_odds(c)).second) ++status_.counters.frontier_cells_given_up;
    }
  }
}

void Explorer::drop_given_up_cells() {
  if (given_up_.empty()) return;
  std::vector<Frontier> kept;
  kept.reserve(frontiers_.size());
  for (Frontier& f : frontiers_) {
    std::vector<CellIndex> cells;
    for (const CellIndex& c : f.cells) {
      const auto it = given_up_.find(grid_.index(c));
      if (it == given_up_.end() || it->second != map_.log_odds(c)) cells.push_back(c);
    }
    if (cells.size() == f.cells.size()) {
      kept.push_back(std::move(f));
    } else if (auto g = make_frontier(map_, std::move(cells), options_.frontiers)) {
      kept.push_back(std::move(*g));
    }
  }
  frontiers_ = std::move(kept);
  status_.frontiers = frontiers_.size();
}

TargetChoice Explorer::next_choice(TimestampUs utime, const std::optional<FrontierTarget>& keep) {
  TargetChoice choice = options_.tour.enabled
                            ? tour_choice(utime, keep)
                            : choose_frontier_target_lazy(frontiers_, grid_, field_, blacklist_, options_.targets);
  status_.reachable_frontiers = choice.reachable;
  status_.unreachable_frontiers = choice.unreachable;
  if (!options_.tour.enabled) status_.tour.clear();
  return choice;
}

TargetChoice Explorer::tour_choice(TimestampUs utime, const std::optional<FrontierTarget>& keep) {
  ++status_.counters.tours_planned;
  last_tour_us_ = utime;
  double horizon_m = options_.tour.horizon_m > 0.0 ? options_.tour.horizon_m : kInfinity;
  TargetChoice choice;
  for (;;) {
    field_.settle_below(horizon_m);
    const std::vector<TourStop> stops = tour_stops(keep, choice);
    status_.tour.clear();
    status_.tour_length_m = 0.0;
    if (stops.empty()) {  // every frontier decided, none with a target
      choice.best.reset();
      return choice;
    }
    const std::vector<std::size_t> order = order_stops(stops, keep.has_value());
    const TourStop& first = stops[order[1] - 1];  // order[1] is a stop: home, when there, is last
    if (first.exact) {
      choice.best = first.target;
      return choice;
    }
    // The best tour starts beyond the settled field. When that frontier's unsettled candidates
    // are all unreachable (a flood of their components), it is decided without settling: plan
    // again. Otherwise settle further and plan again.
    if (flood_candidates(frontiers_[first.target.frontier])) continue;
    horizon_m = std::max(1.5 * horizon_m, 1.25 * first.target.path_cost_m + 0.5);
  }
}

const std::vector<TargetCandidate>& Explorer::reachable_candidates(const Frontier& f) {
  const std::vector<TargetCandidate>& all = candidates_.candidates(f, grid_);
  if (options_.tour.unreachable_flood_cells == 0 || field_.complete()) return all;
  reachable_scratch_.clear();
  for (const TargetCandidate& k : all) {
    if (!field_.known_unreachable(k.cell)) reachable_scratch_.push_back(k);
  }
  return reachable_scratch_;
}

bool Explorer::flood_candidates(const Frontier& f) {
  const std::size_t limit = options_.tour.unreachable_flood_cells;
  if (limit == 0 || field_.complete()) return false;
  bool any = false;
  for (const TargetCandidate& k : candidates_.candidates(f, grid_)) {
    if (field_.settled(k.cell) || field_.known_unreachable(k.cell)) continue;
    if (field_.reachability(k.cell, limit) != Reachability::kUnreachable) return false;
    any = true;
  }
  return any;
}

std::vector<Explorer::TourStop> Explorer::tour_stops(const std::optional<FrontierTarget>& keep, TargetChoice& choice) {
  choice = TargetChoice{};
  choice.per_frontier.assign(frontiers_.size(), std::nullopt);
  const Point2 start = field_.start();
  const double radius_m = options_.targets.search_radius_m;
  std::vector<TourStop> stops;
  for (std::size_t i = 0; i < frontiers_.size() && field_.usable(); ++i) {
    const Frontier& f = frontiers_[i];
    double nearest_sq = kInfinity;       // from the field's start [m^2]
    CellIndex middle = f.cells.front();  // the frontier cell nearest its centroid
    double middle_sq = kInfinity;
    for (const CellIndex& c : f.cells) {
      const Point2 p = grid_.cell_center(c);
      nearest_sq = std::min(nearest_sq, squared(p.x - start.x) + squared(p.y - start.y));
      const double to_centroid_sq = squared(p.x - f.centroid.x) + squared(p.y - f.centroid.y);
      if (to_centroid_sq < middle_sq) {
        middle_sq = to_centroid_sq;
        middle = c;
      }
    }
    const double nearest_m = std::sqrt(nearest_sq);
    // A target's path cost is at least its straight-line distance (less a hair for rounding).
    const double straight_bound_m = std::max(0.0, nearest_m - radius_m) * (1.0 - 1e-9);
    bool decided = false;
    double least_m = field_.lower_bound_m();
    std::optional<FrontierTarget> t;
    const std::vector<TargetCandidate>& candidates = reachable_candidates(f);
    if (candidates.empty()) {
      decided = true;  // no candidate, or none reachable
    } else if (field_.complete() || straight_bound_m < field_.lower_bound_m()) {
      t = settled_target(candidates, f, i, grid_, field_, blacklist_, options_.targets, decided, least_m);
    }
    if (decided) {
      ++(t ? choice.reachable : choice.unreachable);
      choice.per_frontier[i] = t;
      if (!t || (keep && dist(t->point, keep->point) <= radius_m)) continue;  // none, or that is keep
      stops.push_back({*t, true});
    } else {
      ++choice.skipped;
      const double bound_m = std::max(straight_bound_m, least_m);
      stops.push_back({FrontierTarget{i, middle, grid_.cell_center(middle), bound_m, 0.0, 0.0}, false});
    }
  }
  if (!field_.usable()) choice.unreachable = frontiers_.size();
  std::stable_sort(stops.begin(), stops.end(),
                   [](const TourStop& a, const TourStop& b) { return a.target.path_cost_m < b.target.path_cost_m; });
  const std::size_t limit = static_cast<std::size_t>(options_.tour.max_nodes) - (keep ? 1 : 0);
  if (stops.size() > limit) stops.resize(limit);
  if (keep && !stops.empty()) {
    FrontierTarget k = *keep;
    // Settled: its cost; else the least it can be.
    k.path_cost_m =
        field_.settled(k.cell) ? field_.cost_m(k.cell) : std::max(field_.lower_bound_m(), dist(k.point, start));
    stops.insert(stops.begin(), {k, true});
  }
  return stops;
}

std::vector<std::size_t> Explorer::order_stops(const std::vector<TourStop>& stops, bool keep_first) {
  const Point2 robot = field_.origin();
  const bool to_home = options_.tour.end_at_home && home_.has_value();
  const std::size_t n = stops.size() + 1 + (to_home ? 1 : 0);
  std::vector<Point2> points{robot};
  std::vector<double> costs{0.0};
  for (const TourStop& s : stops) {
    points.push_back(s.target.point);
    costs.push_back(s.target.path_cost_m);
  }
  if (to_home) {
    const Point2 h = point_of(*home_);
    const CellIndex hc = grid_.world_to_cell(h);
    const double c = field_.settled(hc) ? field_.cost_m(hc) : std::max(field_.lower_bound_m(), dist(robot, h));
    points.push_back(h);
    costs.push_back(std::isfinite(c) ? c : dist(robot, h));
  }
  TourCosts legs(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      // From the robot: the path cost; otherwise the field's lower bound on the path.
      legs.set(i, j, i == 0 ? costs[j] : std::max(dist(points[i], points[j]), std::abs(costs[i] - costs[j])));
    }
  }
  TourConstraints free_order;
  free_order.fixed_end = to_home;
  std::vector<std::size_t> tour = plan_tour(legs, free_order);
  if (keep_first) {
    TourConstraints through_keep = free_order;
    through_keep.fixed_first = 1;
    const std::vector<std::size_t> kept = plan_tour(legs, through_keep);
    const double kept_m = tour_length(legs, kept);
    const double excess_m = kept_m - tour_length(legs, tour);
    if (excess_m <= std::max(options_.tour.switch_margin_m, options_.tour.switch_fraction * kept_m)) tour = kept;
  }
  for (std::size_t k = 1; k < tour.size(); ++k) status_.tour.push_back(points[tour[k]]);
  status_.tour_length_m = tour_length(legs, tour);
  return tour;
}

void Explorer::home_step(TimestampUs utime, ExplorerOutput& out) {
  const Point2 goal = point_of(*home_);
  Clock::time_point t = Clock::now();
  field_.begin(grid_, planner_, point_of(pose_->pose), options_.escape_radius_m);  // status and escape only
  step_cost_field_ms_ += ms_since(t);
  struct AddTime {
    Clock::time_point from;
    double& to;
    ~AddTime() { to += ms_since(from); }
  } targets_time{Clock::now(), step_targets_ms_};
  std::vector<Point2> path;
  planning::PlanStatus plan_status = planning::PlanStatus::kStartNotTraversable;
  ++status_.counters.home_plans;
  bool ok = field_.usable() && plan_to(goal, path, plan_status);
  if (!ok && field_.usable() && options_.home_fallback_radius_m > 0.0 &&
      options_.home_fallback_radius_m < options_.planner.robot_radius_m &&
      plan_status != planning::PlanStatus::kGoalOutsideMap && plan_status != planning::PlanStatus::kStartOutsideMap) {
    ok = plan_to(goal, path, plan_status, &home_fallback_planner_);
    if (ok) ++status_.counters.home_fallback_plans;
  }
  if (ok) {
    home_plan_failures_ = 0;
    send(std::move(path), out, utime);
    return;
  }
  if (!field_.usable()) {
    plan_status = field_.status() == CostFieldStatus::kStartOutsideMap ? planning::PlanStatus::kStartOutsideMap
                                                                       : planning::PlanStatus::kStartNotTraversable;
  }
  const std::string reason = std::string("cannot plan home: ") + planning::to_string(plan_status);
  if (plan_status == planning::PlanStatus::kGoalOutsideMap || plan_status == planning::PlanStatus::kStartOutsideMap ||
      ++home_plan_failures_ >= options_.max_home_plan_failures) {
    fail(reason + (plan_status == planning::PlanStatus::kGoalOutsideMap ? " (home is outside the map)" : ""), utime,
         out);
    return;
  }
  stop(out, utime);
}

}  // namespace botlab::explore
