// The exploration state machine fed hand-made maps and poses: transitions, home tolerance,
// replanning, blacklisting, and the failures it reports.
#include <gtest/gtest.h>

#include <cmath>

#include "ascii_grid.hpp"
#include "botlab/explore/explorer.hpp"
#include "botlab/planning/clearance.hpp"

namespace botlab::explore {
namespace {

using test::box_grid;
using test::fill_rect;

constexpr TimestampUs kSecond = 1000000;

// A closed 3 m x 2 m room, fully known: walls on the border, free inside.
OccupancyGrid closed_room() { return box_grid(60, 40, -100, true); }

// The same room whose right third is still unknown (a frontier at x = 40).
OccupancyGrid half_known_room() {
  OccupancyGrid g = closed_room();
  fill_rect(g, 41, 1, 58, 38, 0);
  return g;
}

std::vector<ExplorationState> states(const Explorer& e) {
  std::vector<ExplorationState> s;
  for (const StateVisit& v : e.status().visits) s.push_back(v.state);
  return s;
}

Pose2 at(double x, double y) { return {x, y, 0.0}; }

// Feeds `n` poses at 10 Hz from t, all at `pose`; returns the time after the last.
TimestampUs hold(Explorer& e, TimestampUs t, const Pose2& pose, int n, ExplorerOutput* last = nullptr) {
  for (int i = 0; i < n; ++i, t += kSecond / 10) {
    ExplorerOutput out = e.on_pose(t, pose);
    if (last && (out.path || out.state_changed)) *last = out;
  }
  return t;
}

TEST(Explorer, StartsExploringOnceItHasAMapAndAPose) {
  Explorer e;
  EXPECT_EQ(e.state(), ExplorationState::kInitializing);
  ExplorerOutput out = e.on_map(0, half_known_room());
  EXPECT_EQ(e.state(), ExplorationState::kInitializing);  // no pose yet
  EXPECT_FALSE(out.path);
  out = e.on_pose(kSecond / 10, at(0.5, 1.0));
  EXPECT_EQ(e.state(), ExplorationState::kExploringMap);
  EXPECT_TRUE(out.state_changed);
  ASSERT_TRUE(out.path);
  ASSERT_GE(out.path->size(), 2u);
  EXPECT_NEAR(out.path->front().x, 0.5, 1e-9);
  // The target keeps the target clearance (0.2 m) from the unknown part (whose first cell centre
  // is at x = 2.075 m) and lies within the search radius of the frontier.
  const Pose2 goal = out.path->back();
  EXPECT_LE(goal.x, 2.075 - 0.2 + 1e-9);
  EXPECT_GT(goal.x, 2.075 - 0.5 - 0.05);
  ASSERT_TRUE(e.status().target);
  EXPECT_EQ(e.status().frontiers, 1u);
  EXPECT_EQ(e.home()->x, 0.5);
  // The path's headings follow its segments.
  const auto& p = *out.path;
  for (std::size_t i = 1; i < p.size(); ++i) {
    EXPECT_NEAR(p[i].theta, std::atan2(p[i].y - p[i - 1].y, p[i].x - p[i - 1].x), 1e-9);
  }
}

TEST(Explorer, ReturnsHomeWhenNoFrontierIsLeftAndCompletesAtRestWithinTolerance) {
  ExplorerOptions o;
  Explorer e(o);
  e.on_pose(0, at(0.5, 1.0));  // home
  TimestampUs t = hold(e, kSecond / 10, at(2.0, 1.0), 1);
  e.on_map(t, closed_room());
  EXPECT_EQ(e.state(), ExplorationState::kExploringMap);  // one map without frontiers: not yet
  t += kSecond / 2;
  const ExplorerOutput out = e.on_map(t, closed_room());
  EXPECT_EQ(e.state(), ExplorationState::kReturningHome);
  ASSERT_TRUE(out.path);
  EXPECT_NEAR(out.path->back().x, 0.5, 1e-9);
  EXPECT_NEAR(out.path->back().y, 1.0, 1e-9);

  // Coming to rest 0.051 m from home: not completed; after home_retry_after_s at rest the path
  // is sent again.
  ExplorerOutput last;
  t = hold(e, t, at(0.551, 1.0), 20, &last);
  EXPECT_EQ(e.state(), ExplorationState::kReturningHome);
  const uint64_t plans = e.status().counters.home_plans;
  t = hold(e, t, at(0.551, 1.0), 15, &last);
  EXPECT_EQ(e.status().counters.home_plans, plans + 1);
  ASSERT_TRUE(last.path);
  EXPECT_EQ(e.state(), ExplorationState::kReturningHome);

  // Within 0.05 m but still moving (1 cm per pose): not yet; at rest for home_settle_s: done.
  for (int i = 0; i < 4; ++i, t += kSecond / 10) e.on_pose(t, at(0.54 - 0.01 * i, 1.0));
  EXPECT_EQ(e.state(), ExplorationState::kReturningHome);
  t = hold(e, t, at(0.51, 1.0), 6, &last);
  EXPECT_EQ(e.state(), ExplorationState::kCompleted);
  EXPECT_TRUE(last.state_changed);
  ASSERT_TRUE(last.path);
  EXPECT_TRUE(last.path->empty());  // stop
  EXPECT_EQ(states(e), (std::vector<ExplorationState>{ExplorationState::kInitializing, ExplorationState::kExploringMap,
                                                      ExplorationState::kReturningHome, ExplorationState::kCompleted}));
  EXPECT_TRUE(e.finished());
  // Terminal: nothing more happens.
  EXPECT_FALSE(e.on_map(t, half_known_room()).path);
  EXPECT_EQ(e.state(), ExplorationState::kCompleted);
}

TEST(Explorer, HomeToleranceIsInclusiveAtExactly0p05m) {
  for (const double off : {0.0499, 0.0501}) {
    Explorer e;
    e.on_pose(0, at(0.5, 1.0));
    e.on_map(kSecond / 10, closed_room());
    e.on_map(kSecond / 5, closed_room());
    ASSERT_EQ(e.state(), ExplorationState::kReturningHome);
    hold(e, kSecond, at(0.5 + off, 1.0), 8);
    EXPECT_EQ(e.state() == ExplorationState::kCompleted, off < 0.05) << off;
  }
}

TEST(Explorer, HomeOutsideTheMapFailsWithThePlannersReason) {
  ExplorerOptions o;
  o.home = Pose2{10.0, 10.0, 0.0};
  Explorer e(o);
  e.on_pose(0, at(0.5, 1.0));
  e.on_map(kSecond, closed_room());
  e.on_map(2 * kSecond, closed_room());
  EXPECT_EQ(e.state(), ExplorationState::kFailed);
  EXPECT_NE(e.status().failure_reason.find("goal_outside_map"), std::string::npos) << e.status().failure_reason;
}

TEST(Explorer, HomeInsideAnObstacleFailsAfterRetries) {
  ExplorerOptions o;
  o.home = Pose2{0.025, 1.0, 0.0};  // the centre of a wall cell
  Explorer e(o);
  e.on_pose(0, at(1.0, 1.0));
  TimestampUs t = kSecond;
  for (int i = 0; i < 10 && !e.finished(); ++i, t += kSecond) e.on_map(t, closed_room());
  EXPECT_EQ(e.state(), ExplorationState::kFailed);
  EXPECT_NE(e.status().failure_reason.find("goal_not_traversable"), std::string::npos) << e.status().failure_reason;
  EXPECT_EQ(e.status().counters.home_plans, static_cast<uint64_t>(o.max_home_plan_failures));
}

TEST(Explorer, PlanningFailuresBlacklistTargetsWithTheirReason) {
  ExplorerOptions o;
  o.planner.max_expansions = 1;  // every plan ends as search_limit_reached
  Explorer e(o);
  e.on_pose(0, at(0.5, 1.0));  // home
  e.on_pose(1, at(1.0, 1.0));
  TimestampUs t = kSecond;
  for (int i = 0; i < 40 && !e.finished(); ++i, t += kSecond) e.on_map(t, half_known_room());
  ASSERT_FALSE(e.blacklist().entries().empty());
  EXPECT_EQ(e.blacklist().entries()[0].reason, "planning failed: search_limit_reached");
  // Every target blacklisted: home, which cannot be planned either.
  EXPECT_EQ(e.state(), ExplorationState::kFailed);
  EXPECT_NE(e.status().failure_reason.find("search_limit_reached"), std::string::npos);
}

TEST(Explorer, ReplansWhenTheMapBlocksThePathAhead) {
  Explorer e;
  e.on_pose(0, at(0.3, 1.0));
  ExplorerOutput out = e.on_map(kSecond, half_known_room());
  ASSERT_TRUE(out.path);
  // A wall appears across the room between the robot and its target, with a gap at the top.
  OccupancyGrid blocked = half_known_room();
  fill_rect(blocked, 20, 1, 21, 28, 100);
  out = e.on_map(2 * kSecond, blocked);
  EXPECT_EQ(e.status().counters.replans_blocked, 1u);
  ASSERT_TRUE(out.path);
  // The new path is clear on the new map, with the planner's rule.
  OccupancyGrid filled = blocked;
  planning::DistanceGrid grid(filled);
  planning::Clearance rule = planning::Clearance::for_endpoints(grid, e.options().planner.robot_radius_m, {0.3, 1.0},
                                                                {out.path->back().x, out.path->back().y});
  std::vector<Point2> points;
  for (const Pose2& p : *out.path) points.push_back({p.x, p.y});
  EXPECT_TRUE(rule.path_is_clear(points));
  bool goes_round = false;
  for (const Point2& p : points) goes_round = goes_round || p.y > 28 * 0.05;
  EXPECT_TRUE(goes_round);
}

TEST(Explorer, AnUnreachableFrontierIsBlacklistedAndExplorationCompletes) {
  // The room is closed except for a gap of two cells in its right wall, far too narrow for the
  // robot; through it the lidar saw a little free space and unknown beyond: a frontier the robot
  // cannot reach. Targets in the room that see it through the gap are tried, reached, and
  // blacklisted when the frontier is still there; then the robot returns home and completes,
  // the frontier left over.
  OccupancyGrid g = box_grid(80, 40, -100, true);
  fill_rect(g, 60, 0, 60, 39, 100);    // the room's right wall at x = 60
  fill_rect(g, 61, 1, 78, 38, 0);      // unknown outside
  fill_rect(g, 60, 19, 60, 20, -100);  // the gap
  fill_rect(g, 61, 15, 64, 24, -100);  // seen through it
  Explorer e;
  e.on_pose(0, at(0.5, 1.0));
  TimestampUs t = kSecond;
  for (int i = 0; i < 30 && e.state() != ExplorationState::kReturningHome && !e.finished(); ++i) {
    e.on_map(t, g);
    if (const auto target = e.status().target) t = hold(e, t, at(target->x, target->y), 15);
    t += kSecond / 10;
  }
  ASSERT_EQ(e.state(), ExplorationState::kReturningHome);
  EXPECT_GE(e.status().frontiers, 1u);
  EXPECT_EQ(e.status().reachable_frontiers, 0u);
  EXPECT_GE(e.status().unreachable_frontiers, 1u);
  ASSERT_FALSE(e.blacklist().entries().empty());
  for (const auto& b : e.blacklist().entries()) EXPECT_EQ(b.reason, "reached, frontier still there");
  hold(e, t, at(0.51, 1.0), 10);
  EXPECT_EQ(e.state(), ExplorationState::kCompleted);
}

// Drives an explorer on a fixed map as the tests above do: the robot is put at each target in
// turn, until it returns home, finishes or (stop_beyond_x_m) a target lies beyond that x.
// Returns whether such a target came.
bool drive_on(Explorer& e, const OccupancyGrid& g, double stop_beyond_x_m = 1e9) {
  e.on_pose(0, at(0.5, 1.0));
  TimestampUs t = kSecond;
  for (int i = 0; i < 30 && e.state() != ExplorationState::kReturningHome && !e.finished(); ++i) {
    e.on_map(t, g);
    if (const auto target = e.status().target) {
      if (target->x > stop_beyond_x_m) return true;
      t = hold(e, t, at(target->x, target->y), 15);
    }
    t += kSecond / 10;
  }
  return false;
}

TEST(Explorer, AFrontierReachableOnlyAtTheFallbackRadiusIsExploredNotLeft) {
  // As above, but the gap is five cells (0.25 m): closed at the 0.17 m planning radius (its middle
  // cell is 0.15 m from the jambs), open at the 0.13 m fallback radius (SLAM narrowing a door by
  // a cell looks like this) and home lies beyond it: the map has sealed the robot in. With no
  // frontier reachable at 0.17 m, and not home either, the robot is sent through the gap at
  // 0.13 m (a narrow target) instead of going home.
  OccupancyGrid g = box_grid(80, 40, -100, true);
  fill_rect(g, 60, 0, 60, 39, 100);
  fill_rect(g, 61, 1, 78, 38, 0);
  fill_rect(g, 60, 18, 60, 22, -100);  // the gap, five cells
  fill_rect(g, 61, 10, 70, 30, -100);  // seen through it
  ExplorerOptions sealed;
  sealed.home = Pose2{3.3, 1.0, 0.0};
  Explorer e(sealed);
  EXPECT_TRUE(drive_on(e, g, 3.05));
  EXPECT_EQ(e.state(), ExplorationState::kExploringMap);
  EXPECT_GE(e.status().counters.narrow_targets, 1u);
  // Without the fallback the same room is left with its frontier, as in the test above; and so
  // it is with home in the room (not sealed in).
  ExplorerOptions no_fallback = sealed;
  no_fallback.home_fallback_radius_m = 0.0;
  Explorer strict(no_fallback);
  drive_on(strict, g);
  EXPECT_EQ(strict.state(), ExplorationState::kReturningHome);
  EXPECT_EQ(strict.status().counters.narrow_targets, 0u);
  Explorer home_inside;
  drive_on(home_inside, g);
  EXPECT_EQ(home_inside.state(), ExplorationState::kReturningHome);
  EXPECT_EQ(home_inside.status().counters.narrow_targets, 0u);
}

TEST(Explorer, DropsATargetWhoseFrontierDisappearedAndMovesOn) {
  Explorer e;
  e.on_pose(0, at(0.5, 1.0));
  ExplorerOutput out = e.on_map(kSecond, half_known_room());
  ASSERT_TRUE(out.path);
  // The unknown part is seen: no frontier left.
  e.on_map(2 * kSecond, closed_room());
  EXPECT_EQ(e.status().counters.targets_explored, 1u);
  EXPECT_FALSE(e.status().target);
}

TEST(Explorer, BlacklistsATargetWithoutProgress) {
  ExplorerOptions o;
  o.progress_timeout_s = 5.0;
  Explorer e(o);
  e.on_pose(0, at(0.5, 1.0));
  ASSERT_TRUE(e.on_map(kSecond / 10, half_known_room()).path);
  const Point2 target = *e.status().target;
  hold(e, kSecond / 5, at(0.5, 1.0), 60);  // 6 s without moving
  ASSERT_EQ(e.blacklist().entries().size(), 1u);
  EXPECT_NE(e.blacklist().entries()[0].reason.find("no progress"), std::string::npos);
  EXPECT_NEAR(e.blacklist().entries()[0].point.x, target.x, 1e-12);
}

TEST(Explorer, BlacklistsATargetReachedWhoseFrontierRemains) {
  ExplorerOptions o;
  o.give_up_seen_frontier_cells = false;
  Explorer e(o);
  e.on_pose(0, at(0.5, 1.0));
  ASSERT_TRUE(e.on_map(kSecond / 10, half_known_room()).path);
  const Point2 target = *e.status().target;
  TimestampUs t = hold(e, kSecond / 5, at(target.x, target.y), 5);
  e.on_map(t, half_known_room());  // less than arrival_settle_s after arriving
  EXPECT_TRUE(e.blacklist().entries().empty());
  t = hold(e, t, at(target.x, target.y), 10);
  e.on_map(t, half_known_room());
  ASSERT_EQ(e.blacklist().entries().size(), 1u);
  EXPECT_EQ(e.blacklist().entries()[0].reason, "reached, frontier still there");
}

// The frontier tour (TourOptions, default): a corridor unknown at both ends, the robot nearer the
// left end. The tour starts at the target chosen, holds every reachable frontier's target once
// and ends at home.
TEST(Explorer, OrdersTheFrontiersAsATourEndingAtHome) {
  OccupancyGrid corridor = box_grid(120, 20, -100, true);  // 6 m x 1 m
  fill_rect(corridor, 1, 1, 10, 18, 0);                    // unknown at the left end
  fill_rect(corridor, 109, 1, 118, 18, 0);                 // ... and at the right end
  Explorer e;
  e.on_pose(0, at(2.5, 0.5));  // 1.95 m from the left frontier, 2.95 m from the right one
  ASSERT_TRUE(e.on_map(kSecond / 10, corridor).path);
  const ExplorerStatus& s = e.status();
  ASSERT_EQ(s.frontiers, 2u);
  ASSERT_EQ(s.tour.size(), 3u);  // two targets, home
  ASSERT_TRUE(s.target);
  EXPECT_EQ(s.tour.front().x, s.target->x);
  EXPECT_NEAR(s.tour.back().x, 2.5, 1e-9);
  EXPECT_GT(s.tour_length_m, 0.0);
  EXPECT_EQ(s.counters.tours_planned, 1u);
  // One target at each end (home last, so the order is a tie here: either end first).
  EXPECT_TRUE((s.tour[0].x < 1.0 && s.tour[1].x > 5.0) || (s.tour[0].x > 5.0 && s.tour[1].x < 1.0));
}

// give_up_seen_frontier_cells (default): the frontier cells the reached target sees and cannot
// resolve are given up; the cells come back once the map changes them.
TEST(Explorer, GivesUpFrontierCellsAReachedTargetSeesAndCannotResolve) {
  Explorer e;
  e.on_pose(0, at(0.5, 1.0));
  ASSERT_TRUE(e.on_map(kSecond / 10, half_known_room()).path);
  const std::size_t frontier_cells_before = e.frontiers().empty() ? 0 : e.frontiers()[0].cells.size();
  ASSERT_GT(frontier_cells_before, 0u);
  const Point2 target = *e.status().target;
  TimestampUs t = hold(e, kSecond / 5, at(target.x, target.y), 5);
  e.on_map(t, half_known_room());
  EXPECT_EQ(e.status().counters.frontier_cells_given_up, 0u);  // before arrival_settle_s
  t = hold(e, t, at(target.x, target.y), 10);
  e.on_map(t, half_known_room());
  const uint64_t given_up = e.status().counters.frontier_cells_given_up;
  EXPECT_GT(given_up, 0u);
  std::size_t frontier_cells_after = 0;
  for (const Frontier& f : e.frontiers()) frontier_cells_after += f.cells.size();
  EXPECT_EQ(frontier_cells_after + given_up, frontier_cells_before);
  // The map changes those cells (a different free log-odds): they are frontier cells again.
  OccupancyGrid changed = half_known_room();
  for (int y = 1; y <= 38; ++y) changed.set_log_odds({40, y}, -2);
  t = hold(e, t, at(target.x, target.y), 1);
  e.on_map(t, changed);
  std::size_t frontier_cells_again = 0;
  for (const Frontier& f : e.frontiers()) frontier_cells_again += f.cells.size();
  EXPECT_EQ(frontier_cells_again, frontier_cells_before);
}

TEST(Explorer, FailsWhenTheRobotIsBoxedIn) {
  OccupancyGrid solid = box_grid(40, 40, 100, false);
  Explorer e;
  e.on_pose(0, at(1.0, 1.0));
  TimestampUs t = kSecond;
  for (int i = 0; i < 10 && !e.finished(); ++i, t += kSecond) e.on_map(t, solid);
  EXPECT_EQ(e.state(), ExplorationState::kFailed);
  EXPECT_NE(e.status().failure_reason.find("boxed in"), std::string::npos);
}

TEST(Explorer, FailsWhenTheRobotLeavesTheMap) {
  Explorer e;
  e.on_pose(0, at(10.0, 10.0));
  e.on_map(kSecond, closed_room());
  EXPECT_EQ(e.state(), ExplorationState::kFailed);
  EXPECT_NE(e.status().failure_reason.find("outside the map"), std::string::npos);
}

TEST(Explorer, FailsAtTheTimeLimit) {
  ExplorerOptions o;
  o.max_time_s = 10.0;
  Explorer e(o);
  e.on_pose(0, at(0.5, 1.0));
  e.on_map(kSecond / 10, half_known_room());
  hold(e, kSecond, at(0.6, 1.0), 90);
  EXPECT_EQ(e.state(), ExplorationState::kExploringMap);
  hold(e, 11 * kSecond, at(0.6, 1.0), 1);
  EXPECT_EQ(e.state(), ExplorationState::kFailed);
  EXPECT_NE(e.status().failure_reason.find("time limit"), std::string::npos);
}

TEST(Explorer, IgnoresNonFiniteAndOutOfOrderPoses) {
  Explorer e;
  e.on_pose(10, at(0.5, 1.0));
  e.on_pose(5, at(0.9, 1.0));
  e.on_pose(20, {NAN, 1.0, 0.0});
  EXPECT_EQ(e.status().counters.pose_updates, 1u);
}

// A 15 m x 2 m corridor room, fully known, and beside its left end a pocket seen through a gap
// of two cells in the wall (far too narrow for the robot): the pocket's frontier lies 1 m from
// the robot in a straight line, and every target candidate of it lies in the pocket.
OccupancyGrid corridor_with_pocket() {
  OccupancyGrid g = box_grid(320, 40, -100, true);
  fill_rect(g, 20, 0, 20, 39, 100);    // the room's left wall
  fill_rect(g, 0, 0, 19, 39, 100);     // rock ...
  fill_rect(g, 2, 10, 19, 30, -100);   // ... but the pocket, seen
  fill_rect(g, 0, 10, 1, 30, 0);       // and unknown beyond it: the frontier at x = 2
  fill_rect(g, 20, 19, 20, 20, -100);  // the gap
  return g;
}

TEST(Explorer, DecidesAFrontierBehindANarrowGapByAFloodNotByTheWholeField) {
  // Without floods the tour settles the whole room to find the pocket frontier's candidates
  // unreachable; with them only the 10 m horizon is settled. The same decisions either way.
  std::vector<std::size_t> settled;
  for (const std::size_t flood_cells : {std::size_t{0}, std::size_t{50000}}) {
    ExplorerOptions o;
    o.tour.unreachable_flood_cells = flood_cells;
    Explorer e(o);
    e.on_pose(0, at(1.5, 1.0));
    e.on_map(kSecond, corridor_with_pocket());
    EXPECT_EQ(e.state(), ExplorationState::kExploringMap);
    EXPECT_FALSE(e.status().target);
    EXPECT_EQ(e.status().frontiers, 1u);
    EXPECT_EQ(e.status().unreachable_frontiers, 1u);
    settled.push_back(e.cycles().back().cost_field_cells);
    if (flood_cells > 0) {
      EXPECT_GT(e.cycles().back().flooded_cells, 0u);
    }
    e.on_map(2 * kSecond, corridor_with_pocket());
    EXPECT_EQ(e.state(), ExplorationState::kReturningHome);
  }
  const std::size_t room_cells = 298u * 38u;
  EXPECT_GT(settled[0], room_cells * 8 / 10);  // the whole room, less the cells too near its walls
  EXPECT_LT(settled[1], settled[0] * 3 / 4);
}

TEST(Explorer, TakesTheFieldsPathToASettledTargetAndItIsClear) {
  // field_path_min_m 0: every target the field has settled is planned from the field, no A*.
  ExplorerOptions o;
  o.field_path_min_m = 0.0;
  Explorer e(o);
  e.on_pose(0, at(0.3, 1.0));
  const ExplorerOutput out = e.on_map(kSecond, half_known_room());
  ASSERT_TRUE(out.path);
  EXPECT_EQ(e.status().counters.paths_from_field, 1u);
  OccupancyGrid g = half_known_room();
  planning::DistanceGrid grid(g);
  std::vector<Point2> points;
  for (const Pose2& p : *out.path) points.push_back({p.x, p.y});
  EXPECT_EQ(points.front().x, 0.3);
  EXPECT_EQ(points.back().x, e.status().target->x);
  EXPECT_TRUE(
      planning::Clearance::for_endpoints(grid, e.options().planner.robot_radius_m, points.front(), points.back())
          .path_is_clear(points));
  Explorer by_astar;  // the default: a near target by A*
  by_astar.on_pose(0, at(0.3, 1.0));
  by_astar.on_map(kSecond, half_known_room());
  EXPECT_EQ(by_astar.status().counters.paths_from_field, 0u);
  EXPECT_EQ(by_astar.status().target->x, e.status().target->x);
}

TEST(Explorer, RefusesBadOptions) {
  ExplorerOptions o;
  o.home_tolerance_m = 0.0;
  EXPECT_THROW(Explorer{o}, std::invalid_argument);
  o = ExplorerOptions{};
  o.targets.min_clearance_m = o.planner.robot_radius_m;  // targets would not be clear
  EXPECT_THROW(Explorer{o}, std::invalid_argument);
  o = ExplorerOptions{};
  o.planner.robot_radius_m = -1.0;
  EXPECT_THROW(Explorer{o}, std::invalid_argument);
  o = ExplorerOptions{};
  o.field_path_min_m = -1.0;
  EXPECT_THROW(Explorer{o}, std::invalid_argument);
}

TEST(ExplorationStateNames, AreBotLabs) {
  EXPECT_STREQ(to_string(ExplorationState::kInitializing), "INITIALIZING");
  EXPECT_STREQ(to_string(ExplorationState::kExploringMap), "EXPLORING_MAP");
  EXPECT_STREQ(to_string(ExplorationState::kReturningHome), "RETURNING_HOME");
  EXPECT_STREQ(to_string(ExplorationState::kCompleted), "COMPLETED_EXPLORATION");
  EXPECT_STREQ(to_string(ExplorationState::kFailed), "FAILED_EXPLORATION");
}

}  // namespace
}  // namespace botlab::explore
