// The pose-graph back end (loop_closure.hpp) on a synthetic loop: a robot drives once around a
// corridor ring with features on its walls, its front end drifting; when it comes back to the
// start the back end must find the closure and the optimised trajectory must be far closer to
// the truth than the front end's. Also: no closure without a loop, the submap cache reuses
// its maps, and the pose graph alone pulls a drifted chain onto a closure edge.
#include "botlab/slam/loop_closure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "botlab/slam/sensor_model.hpp"
#include "tests/support/segment_world.hpp"

namespace botlab::slam {
namespace {

using test::Segment;

// A corridor ring, 2 m wide: outer walls 20 m x 12 m, an inner block 16 m x 8 m, with niches and
// pillars at irregular places so that no stretch of corridor looks like another.
std::vector<Segment> ring_world() {
  std::vector<Segment> walls;
  test::add_box(walls, {-10.0, -6.0}, {10.0, 6.0});
  test::add_box(walls, {-8.0, -4.0}, {8.0, 4.0});
  const double pillars[][2] = {{-6.3, -5.6}, {-2.1, -5.5}, {3.7, -5.6}, {7.2, 5.5},   {1.4, 5.6},  {-4.6, 5.4},
                               {9.5, -2.3},  {9.6, 1.9},   {-9.5, 0.7}, {-9.6, -3.1}, {5.1, -4.5}, {-0.8, 4.4}};
  for (const auto& p : pillars) test::add_box(walls, {p[0] - 0.2, p[1] - 0.2}, {p[0] + 0.2, p[1] + 0.2});
  return walls;
}

// The truth: the corridor's centre line (a 18 m x 10 m rectangle) counter-clockwise from
// (0, -5), a pose every `step_m`, heading along the path, and then `extra_m` past the start.
std::vector<Pose2> ring_path(double step_m, double extra_m) {
  const Point2 corners[] = {{9.0, -5.0}, {9.0, 5.0}, {-9.0, 5.0}, {-9.0, -5.0}, {0.0, -5.0}};
  std::vector<Pose2> path;
  Point2 at{0.0, -5.0};
  double travelled = 0.0;
  const double total = 56.0 + extra_m;
  for (int lap = 0; travelled < total; ++lap) {
    for (const Point2& c : corners) {
      const double heading = std::atan2(c.y - at.y, c.x - at.x);
      while (std::hypot(c.x - at.x, c.y - at.y) > 1e-9 && travelled < total) {
        const double left = std::hypot(c.x - at.x, c.y - at.y);
        const double d = std::min(step_m, left);
        at = {at.x + d * std::cos(heading), at.y + d * std::sin(heading)};
        travelled += d;
        path.push_back({at.x, at.y, heading});
      }
    }
  }
  return path;
}

ProjectedScan scan_at(const std::vector<Segment>& walls, const Pose2& truth) {
  ProjectedScan scan;  // robot frame, lidar at the robot's centre
  for (int i = 0; i < 360; ++i) {
    const double a = 2.0 * kPi * i / 360.0;
    const double r = test::cast_ray(walls, {truth.x, truth.y}, truth.theta + a);
    if (!(r > 0.12) || r > 10.0) continue;
    scan.rays.push_back({{0.0, 0.0}, {r * std::cos(a), r * std::sin(a)}, true});
  }
  return scan;
}

// The front end's poses: each step's true motion with a scale error and a heading bias per step,
// so the drift grows with the path (the defaults: about 0.5 m and 4 degrees after one lap).
std::vector<Pose2> drifted(const std::vector<Pose2>& truth, double scale = 1.01, double heading_bias_rad = 0.0006) {
  std::vector<Pose2> out{truth.front()};
  for (std::size_t k = 1; k < truth.size(); ++k) {
    Pose2 motion = truth[k - 1].between(truth[k]);
    motion.x *= scale;
    motion.theta += heading_bias_rad;
    out.push_back(out.back().compose(motion));
  }
  return out;
}

double rms_position_error(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth) {
  double sum = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    sum += std::pow(estimate[k].x - truth[k].x, 2) + std::pow(estimate[k].y - truth[k].y, 2);
  }
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

struct LoopRun {
  std::vector<Pose2> truth, front_end, optimised;
  std::vector<Pose2> before_finish;  // the optimised poses before the final optimisation
  LoopClosureCounters counters;
  FinalOptimizationResult final_result;
  std::size_t closures_signalled = 0;
  std::vector<PoseGraphEdge> online_closures;   // the graph's closure edges before the final optimisation
  std::vector<PoseGraphEdge> sequential_edges;  // per node k > 0 (a node per scan here): the edge k-1 -> k
};

// The front end's poses are corrected as the back end says after each closure, as SlamCore does;
// with `finish`, the final optimisation runs at the end, as SlamCore::finish does. `odometry`:
// each scan's odometry pose (empty: none given).
LoopRun run_front_end(std::vector<Pose2> truth, std::vector<Pose2> front_end, const std::vector<Pose2>& odometry,
                      LoopClosureOptions options = {}, bool finish = false) {
  LoopRun run;
  const std::vector<Segment> walls = ring_world();
  run.truth = std::move(truth);
  run.front_end = std::move(front_end);
  SensorModelOptions sensor;
  SensorModel model(sensor);
  LoopClosingBackend backend(options, OccupancyMapperOptions{}, sensor);
  Pose2 correction;
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    const ProjectedScan scan = scan_at(walls, run.truth[k]);
    const std::optional<Pose2> odometry_pose = odometry.empty() ? std::nullopt : std::optional<Pose2>(odometry[k]);
    const LoopClosingBackend::Result r = backend.add_scan(correction.compose(run.front_end[k]), scan,
                                                          model.select_endpoints(scan), std::nullopt, odometry_pose);
    if (r.closed_loop) ++run.closures_signalled;
    if (r.correction) correction = r.correction->compose(correction);
  }
  run.before_finish = backend.scan_poses();
  for (const PoseGraphEdge& e : backend.graph().edges()) {
    if (e.loop_closure) run.online_closures.push_back(e);
  }
  run.sequential_edges.assign(run.truth.size(), PoseGraphEdge{});
  for (const PoseGraphEdge& e : backend.graph().edges()) {
    if (!e.loop_closure && e.to == e.from + 1 && e.to < run.truth.size()) run.sequential_edges[e.to] = e;
  }
  if (finish) run.final_result = backend.finish();
  run.optimised = backend.scan_poses();
  run.counters = backend.counters();
  return run;
}

LoopRun run_ring(double extra_m, LoopClosureOptions options = {}, bool finish = false) {
  std::vector<Pose2> truth = ring_path(0.5, extra_m);
  std::vector<Pose2> front_end = drifted(truth);
  return run_front_end(std::move(truth), std::move(front_end), {}, options, finish);
}

TEST(LoopClosure, ARingClosesAndTheOptimisedTrajectoryFollowsTheTruth) {
  const LoopRun run = run_ring(8.0);
  ASSERT_EQ(run.optimised.size(), run.truth.size());
  EXPECT_GE(run.counters.closures, 1u);
  EXPECT_EQ(run.closures_signalled, run.counters.closures);
  const double before = rms_position_error(run.front_end, run.truth);
  const double after = rms_position_error(run.optimised, run.truth);
  EXPECT_GT(before, 0.25);  // the drift is real
  EXPECT_LT(after, 0.10) << "front end " << before;
  EXPECT_LT(after, 0.3 * before);
  // Back at the start, the optimised pose is where the truth is.
  const Pose2& end = run.optimised.back();
  EXPECT_LT(std::hypot(end.x - run.truth.back().x, end.y - run.truth.back().y), 0.1);
}

TEST(LoopClosure, NoClosureBeforeTheRobotComesBack) {
  const LoopRun run = run_ring(-8.0);  // stops 8 m short of the start
  EXPECT_EQ(run.counters.closures, 0u);
  EXPECT_GT(run.counters.searches, 10u);
  // Without a closure the back end keeps the front end's poses.
  EXPECT_LT(rms_position_error(run.optimised, run.front_end), 1e-9);
}

TEST(LoopClosure, SubmapsAreDrawnOnceAndReusedWhileTheGraphKeepsTheirShape) {
  const LoopRun run = run_ring(20.0);
  EXPECT_GE(run.counters.closures, 2u);
  EXPECT_GT(run.counters.submaps_reused, 0u);
  EXPECT_EQ(run.counters.submaps_drawn + run.counters.submaps_reused, run.counters.candidates_tried);
  // A zero cache (only the submap just drawn is kept) closes the loop the same way.
  LoopClosureOptions no_cache;
  no_cache.max_submap_cache_mb = 0.0;
  const LoopRun uncached = run_ring(20.0, no_cache);
  EXPECT_EQ(uncached.counters.closures, run.counters.closures);
  EXPECT_LT(rms_position_error(uncached.optimised, run.optimised), 1e-6);
}

// An online closure's edge carries the closure match's covariance times the inflation: the first
// closure (everything before it the same) has exactly a tenth of the information at 10x as at 1x,
// and the softer closures still close the ring.
TEST(LoopClosure, AClosureEdgeCarriesTheMatchCovarianceTimesTheInflation) {
  LoopClosureOptions options;
  options.closure_covariance_inflation = 1.0;  // the match's own covariance
  const LoopRun stiff = run_ring(8.0, options);
  options.closure_covariance_inflation = 10.0;
  const LoopRun soft = run_ring(8.0, options);
  ASSERT_FALSE(stiff.online_closures.empty());
  ASSERT_FALSE(soft.online_closures.empty());
  const PoseGraphEdge& a = stiff.online_closures.front();
  const PoseGraphEdge& b = soft.online_closures.front();
  EXPECT_EQ(a.from, b.from);
  EXPECT_EQ(a.to, b.to);
  EXPECT_LT(((a.information / 10.0) - b.information).norm(), 1e-9 * a.information.norm());
  EXPECT_LT(rms_position_error(soft.optimised, soft.truth), 0.10);
  LoopClosureOptions bad;
  bad.closure_covariance_inflation = 0.5;
  EXPECT_THROW(bad.check(), std::invalid_argument);
  bad.closure_covariance_inflation = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(bad.check(), std::invalid_argument);
}

// A front end that drifts with its odometry for a lap and then, back at the start, snaps onto the
// map it drew there (as a front end matching in the global map does): that step is not motion.
// Its sequential edge takes the odometry's translation, so the closures at the start spread the
// lap's error over the lap; with the test off the edge keeps the snap and the lap stays drifted.
// A front end that only drifts from its odometry by a few per cent never trips the test.
TEST(LoopClosure, AFrontEndThatSnapsOntoTheOldMapGetsTheOdometrysStepInTheGraph) {
  const std::vector<Pose2> truth = ring_path(0.5, 8.0);
  const std::vector<Pose2> odometry = drifted(truth);
  const std::size_t snap = 112;  // 56 m of path: the lap's end, back at the start
  ASSERT_GT(truth.size(), snap + 8);
  std::vector<Pose2> front_end = odometry;
  for (std::size_t k = snap; k < truth.size(); ++k) front_end[k] = truth[k];
  ASSERT_GT(std::hypot(odometry[snap].x - truth[snap].x, odometry[snap].y - truth[snap].y), 0.3);

  LoopClosureOptions options;
  options.node_distance_m = 0.0;  // a node per scan
  const LoopRun handled = run_front_end(truth, front_end, odometry, options);
  EXPECT_EQ(handled.counters.front_end_jumps, 1u);
  const Pose2 odometry_step = odometry[snap - 1].between(odometry[snap]);
  const PoseGraphEdge& edge = handled.sequential_edges[snap];
  EXPECT_EQ(edge.from + 1, snap);
  EXPECT_NEAR(edge.measurement.x, odometry_step.x, 1e-9);
  EXPECT_NEAR(edge.measurement.y, odometry_step.y, 1e-9);

  LoopClosureOptions off = options;
  off.front_end_jump_mahalanobis2 = 0.0;
  const LoopRun kept = run_front_end(truth, front_end, odometry, off);
  EXPECT_EQ(kept.counters.front_end_jumps, 0u);
  const Pose2& kept_step = kept.sequential_edges[snap].measurement;  // the snap, in the graph's frame
  EXPECT_GT(std::hypot(kept_step.x - odometry_step.x, kept_step.y - odometry_step.y), 0.3);

  const double with_test = rms_position_error(handled.optimised, truth);
  const double without = rms_position_error(kept.optimised, truth);
  EXPECT_LT(with_test, 0.7 * without) << "with the jump test " << with_test << " m, without " << without << " m";

  // The ring's front end (1 % scale, 0.03 deg a step off its odometry, the truth): no jump.
  const LoopRun smooth = run_front_end(truth, drifted(truth), truth, options);
  EXPECT_EQ(smooth.counters.front_end_jumps, 0u);
  EXPECT_GE(smooth.counters.closures, 1u);

  LoopClosureOptions bad;
  bad.front_end_jump_mahalanobis2 = -1.0;
  EXPECT_THROW(bad.check(), std::invalid_argument);
}

// The nodes of a closure's local map: those near its centre, and with submap_excludes_recent_path
// none of the newest node's own recent path (a scan matched against a map with its own scans in
// it finds the front end's pose again).
TEST(LoopClosure, ASubmapHoldsOnlyNodesAtLeastTheLoopPathBehindTheNewest) {
  std::vector<double> path_m;
  for (int k = 0; k <= 100; ++k) path_m.push_back(0.3 * k);  // nodes 0.3 m apart, newest at 30 m
  const double stride = 3.0, half_length = 6.0, max_path = path_m.back() - 10.0;
  for (std::size_t centre = 0; centre < 10; ++centre) {
    SCOPED_TRACE("centre " + std::to_string(centre));
    const double centre_m = (static_cast<double>(centre) + 0.5) * stride;
    const SubmapNodes limited = closure_submap_nodes(path_m, centre, max_path, stride, half_length);
    const SubmapNodes whole = closure_submap_nodes(path_m, centre, 1e9, stride, half_length);
    ASSERT_FALSE(whole.empty);
    EXPECT_LE(path_m[limited.last], max_path);
    EXPECT_EQ(limited.empty, centre_m - half_length > max_path);
    if (limited.empty) continue;
    EXPECT_EQ(limited.first, whole.first);
    EXPECT_GE(path_m[limited.first], centre_m - half_length - 1e-9);
    EXPECT_LE(path_m[whole.last], centre_m + half_length + 1e-9);
    // Every node up to the limit is in, and the anchor is the node nearest the centre.
    if (whole.last > limited.last) {
      EXPECT_GT(path_m[limited.last + 1], max_path);
    } else {
      EXPECT_EQ(limited.last, whole.last);
    }
    for (std::size_t k = limited.first; k <= limited.last; ++k) {
      EXPECT_LE(std::abs(path_m[limited.anchor] - centre_m), std::abs(path_m[k] - centre_m) + 1e-12);
    }
  }
  EXPECT_TRUE(closure_submap_nodes({}, 0, 10.0, stride, half_length).empty);
}

// The final optimisation matches every node in the submaps of the other passes near it: on a
// ring driven 1.4 times, every node of the second pass and of the first pass's start gets edges.
TEST(LoopClosure, TheFinalOptimisationTiesEveryRevisitedNodeAndKeepsTheClosedRing) {
  const LoopRun run = run_ring(20.0, {}, true);
  EXPECT_GT(run.final_result.matches, 40u);
  EXPECT_GT(run.final_result.closures, 20u);
  EXPECT_EQ(run.counters.final_closures, run.final_result.closures);
  const double before = rms_position_error(run.before_finish, run.truth);
  const double after = rms_position_error(run.optimised, run.truth);
  EXPECT_LT(after, 0.10);
  EXPECT_LT(after, before + 0.005) << "before the final optimisation " << before;
  // Off, finish() leaves the graph as the online closures left it.
  LoopClosureOptions off;
  off.final_optimization.passes = 0;
  const LoopRun kept = run_ring(8.0, off, true);  // 8 m past the start: revisited, and cheaper
  EXPECT_EQ(kept.final_result.matches, 0u);
  EXPECT_LT(rms_position_error(kept.optimised, kept.before_finish), 1e-12);
}

// The final passes run their matches on the matcher's threads: the same graph for any count.
TEST(LoopClosure, TheFinalOptimisationIsTheSameOnOneAndTwoThreads) {
  LoopClosureOptions one, two;
  one.matcher.num_threads = 1;
  two.matcher.num_threads = 2;
  const LoopRun a = run_ring(8.0, one, true), b = run_ring(8.0, two, true);
  EXPECT_GT(a.final_result.closures, 0u);
  ASSERT_EQ(a.optimised.size(), b.optimised.size());
  EXPECT_EQ(a.final_result.closures, b.final_result.closures);
  for (std::size_t k = 0; k < a.optimised.size(); ++k) {
    EXPECT_EQ(a.optimised[k].x, b.optimised[k].x) << k;
    EXPECT_EQ(a.optimised[k].y, b.optimised[k].y) << k;
    EXPECT_EQ(a.optimised[k].theta, b.optimised[k].theta) << k;
  }
}

// With no closure searched online, the final optimisation alone (with a window as wide as the
// online search's) closes the ring.
TEST(LoopClosure, TheFinalOptimisationAloneClosesARingTheOnlineSearchNeverTried) {
  LoopClosureOptions options;
  options.search_every_m = 1e3;
  options.final_optimization.window_xy_m = 1.5;
  options.final_optimization.window_theta_rad = 0.3;
  options.final_optimization.passes = 3;
  const LoopRun run = run_ring(8.0, options, true);
  EXPECT_EQ(run.counters.closures, 0u);
  const double before = rms_position_error(run.before_finish, run.truth);
  const double after = rms_position_error(run.optimised, run.truth);
  EXPECT_GT(before, 0.25);
  EXPECT_LT(after, 0.10) << "before " << before;
}

TEST(LoopClosure, OptionsNameTheBadField) {
  LoopClosureOptions o;
  o.submap_stride_m = 10.0;  // more than submap_path_m
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.max_submap_cache_mb = -1.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.final_optimization.passes = -1;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.final_optimization.window_xy_m = 0.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
}

// The graph alone: a chain of odometry edges that drifts, one closure edge saying the last node
// is back at the first; optimisation spreads the error and puts the last node on the first.
TEST(PoseGraph, AClosureEdgePullsADriftedChainBack) {
  PoseGraph graph;
  const std::vector<Pose2> truth = ring_path(1.0, 0.0);
  const std::vector<Pose2> chain = drifted(truth, 1.0, 0.003);  // 9.6 degrees over the lap
  for (const Pose2& p : chain) graph.add_node(p);
  for (std::size_t k = 1; k < chain.size(); ++k) {
    PoseGraphEdge e;
    e.from = k - 1;
    e.to = k;
    e.measurement = chain[k - 1].between(chain[k]);
    e.information = Eigen::Vector3d(1.0 / 0.0004, 1.0 / 0.0004, 1.0 / 0.0001).asDiagonal();
    graph.add_edge(e);
  }
  PoseGraphEdge closure;
  closure.from = 0;
  closure.to = chain.size() - 1;
  closure.measurement = truth.front().between(truth.back());
  closure.information = Eigen::Vector3d(1e4, 1e4, 1e4).asDiagonal();
  closure.loop_closure = true;
  graph.add_edge(closure);
  const double before = rms_position_error(graph.poses(), truth);
  const PoseGraphSummary summary = graph.optimize();
  EXPECT_TRUE(summary.converged);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  EXPECT_LT(rms_position_error(graph.poses(), truth), 0.5 * before);
  EXPECT_LT(distance(graph.pose(0).compose(closure.measurement), graph.poses().back()), 0.05);
  EXPECT_EQ(graph.loop_closures(), 1u);
}

}  // namespace
}  // namespace botlab::slam
