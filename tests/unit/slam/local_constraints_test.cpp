// Intra-submap constraints (local_constraints.hpp) in a synthetic corridor with niches and
// pillars: a node's match in the submap of its recent path recovers its true pose relative to
// the submap's anchor when the graph's guess is off; and a chain of nodes with these edges keeps
// its shape when a loop closure pulls its end, where the sequential edges alone bend.
#include "botlab/slam/local_constraints.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "botlab/slam/sensor_model.hpp"
#include "tests/support/segment_world.hpp"

namespace botlab::slam {
namespace {

using test::Segment;

// A corridor 2 m wide along x from -2 to 30 m, with pillars and niches at irregular places so
// that the scene pins the position along the corridor too.
std::vector<Segment> corridor() {
  std::vector<Segment> walls;
  walls.push_back({{-2.0, -1.0}, {30.0, -1.0}});
  walls.push_back({{-2.0, 1.0}, {30.0, 1.0}});
  walls.push_back({{-2.0, -1.0}, {-2.0, 1.0}});
  walls.push_back({{30.0, -1.0}, {30.0, 1.0}});
  const double pillars[][2] = {{0.7, -0.8},  {2.9, 0.75}, {4.4, -0.7},  {6.8, 0.8},   {8.1, -0.75}, {10.6, 0.7},
                               {12.3, -0.8}, {14.9, 0.8}, {16.2, -0.7}, {18.8, 0.75}, {21.1, -0.8}, {23.5, 0.7}};
  for (const auto& p : pillars) test::add_box(walls, {p[0] - 0.15, p[1] - 0.15}, {p[0] + 0.15, p[1] + 0.15});
  return walls;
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

// Poses along the corridor's centre line every `step_m`, weaving a little.
std::vector<Pose2> corridor_path(double step_m, double length_m) {
  std::vector<Pose2> path;
  for (double x = 0.0; x <= length_m + 1e-9; x += step_m) path.push_back({x, 0.1 * std::sin(x), 0.05 * std::cos(x)});
  return path;
}

Eigen::Matrix3d diagonal_information(double xy_std_m, double theta_std_rad) {
  return Eigen::Vector3d(1.0 / (xy_std_m * xy_std_m), 1.0 / (xy_std_m * xy_std_m),
                         1.0 / (theta_std_rad * theta_std_rad))
      .asDiagonal();
}

TEST(LocalConstraints, OptionsAreChecked) {
  LocalConstraintOptions o;
  o.submap_path_m = 0.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.covariance_inflation = 0.5;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.min_submap_nodes = 0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  EXPECT_NO_THROW(LocalConstraintOptions{}.check());
}

TEST(LocalConstraints, AMatchInTheRecentPathRecoversTheTruePoseRelativeToTheAnchor) {
  const std::vector<Segment> walls = corridor();
  const std::vector<Pose2> truth = corridor_path(0.3, 3.0);
  SensorModelOptions sensor;
  SensorModel model(sensor);
  LocalConstraintOptions options;
  options.enabled = true;
  options.submap_path_m = 8.0;  // one submap holds them all
  LocalConstraintBuilder builder(options, OccupancyMapperOptions{}, sensor);
  PoseGraph graph;
  // The first nodes at their true poses build the submap; the last one's guess is off.
  const Pose2 error{0.06, -0.04, 0.02};
  std::vector<PoseGraphEdge> last_edges;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const bool last = k + 1 == truth.size();
    const std::size_t node = graph.add_node(last ? truth[k].compose(error) : truth[k]);
    const ProjectedScan scan = scan_at(walls, truth[k]);
    const double path_m = 0.3 * static_cast<double>(k);
    const std::vector<PoseGraphEdge> edges = builder.add_node(graph, node, path_m, scan, model.select_endpoints(scan));
    if (k > 0) {
      EXPECT_EQ(edges.size(), 1u) << "node " << k;
    }
    if (last) last_edges = edges;
  }
  ASSERT_EQ(last_edges.size(), 1u);
  const PoseGraphEdge& e = last_edges.front();
  EXPECT_EQ(e.from, 0u);  // the anchor: the submap's first node
  EXPECT_EQ(e.to, truth.size() - 1);
  const Pose2 expected = truth.front().between(truth.back());
  EXPECT_NEAR(e.measurement.x, expected.x, 0.01);
  EXPECT_NEAR(e.measurement.y, expected.y, 0.01);
  EXPECT_NEAR(wrap_angle(e.measurement.theta - expected.theta), 0.0, 0.005);
  // The information is that of a real measurement: positive definite and finite.
  EXPECT_TRUE(e.information.allFinite());
  EXPECT_GT(e.information.determinant(), 0.0);
  EXPECT_EQ(builder.counters().constraints, truth.size() - 1);
}

TEST(LocalConstraints, SubmapsOverlapAndRetire) {
  const std::vector<Segment> walls = corridor();
  const std::vector<Pose2> truth = corridor_path(0.5, 20.0);
  SensorModelOptions sensor;
  SensorModel model(sensor);
  LocalConstraintOptions options;
  options.enabled = true;
  options.submap_path_m = 4.0;
  LocalConstraintBuilder builder(options, OccupancyMapperOptions{}, sensor);
  PoseGraph graph;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const std::size_t node = graph.add_node(truth[k]);
    const ProjectedScan scan = scan_at(walls, truth[k]);
    builder.add_node(graph, node, 0.5 * static_cast<double>(k), scan, model.select_endpoints(scan));
    EXPECT_LE(builder.active_submaps(), 2u);
  }
  // A new submap every 2 m of the 20 m: 11; after the first 2 m every node is matched twice.
  EXPECT_EQ(builder.counters().submaps, 11u);
  EXPECT_GE(builder.counters().constraints, 2 * (truth.size() - 5));
}

// The front end's tracking submap (SlamCore's track_in_local_submap_nodes): the oldest active
// one, once it holds enough nodes, in its anchor's frame, where the newest scan fits at its true
// relative pose and not 0.2 m along the corridor.
TEST(LocalConstraints, TheTrackingSubmapIsTheOldestActiveOneInItsAnchorsFrame) {
  const std::vector<Segment> walls = corridor();
  const std::vector<Pose2> truth = corridor_path(0.5, 12.0);
  SensorModelOptions sensor;
  SensorModel model(sensor);
  LocalConstraintOptions options;
  options.submap_path_m = 4.0;
  LocalConstraintBuilder builder(options, OccupancyMapperOptions{}, sensor);
  EXPECT_FALSE(builder.tracking_submap(1).has_value());  // nothing drawn yet
  PoseGraph graph;
  std::size_t expected_anchor = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const double path_m = 0.5 * static_cast<double>(k);
    if (k > 0) {
      const auto tracking = builder.tracking_submap(3);
      // Submaps start every 2 m (4 nodes) and retire after 4 m: the oldest holds 4-8 nodes, the
      // first one fewer than 3 until node 3.
      ASSERT_EQ(tracking.has_value(), k >= 3) << "node " << k;
      if (tracking) {
        // After node k - 1 (path p): the submaps started at path 0, 2, 4, ... within 4 m of p.
        const double p = path_m - 0.5;
        if (p >= 4.0) expected_anchor = 4 * (static_cast<std::size_t>(std::floor((p - 4.0) / 2.0)) + 1);
        EXPECT_EQ(tracking->anchor, expected_anchor) << "node " << k;
        const ProjectedScan scan = scan_at(walls, truth[k]);
        const std::vector<Point2> endpoints = model.select_endpoints(scan);
        const Pose2 relative = truth[tracking->anchor].between(truth[k]);
        const double at_truth = tracking->field->sum_log_likelihood(endpoints, relative);
        const double shifted = tracking->field->sum_log_likelihood(endpoints, relative.compose({0.2, 0.0, 0.0}));
        EXPECT_GT(at_truth, shifted) << "node " << k;
      }
    }
    const std::size_t node = graph.add_node(truth[k]);
    const ProjectedScan scan = scan_at(walls, truth[k]);
    builder.add_node(graph, node, path_m, scan, model.select_endpoints(scan));
  }
  LocalConstraintOptions off = options;
  off.enabled = false;
  LocalConstraintBuilder disabled(off, OccupancyMapperOptions{}, sensor);
  EXPECT_FALSE(disabled.tracking_submap(1).has_value());
}

// The chain's largest error of the relative pose between nodes `span` apart, against the truth
// (position [m], plus the heading's error times 1 m).
double worst_relative_error(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth, std::size_t span) {
  double worst = 0.0;
  for (std::size_t k = 0; k + span < truth.size(); ++k) {
    const Pose2 e = truth[k].between(truth[k + span]).between(estimate[k].between(estimate[k + span]));
    worst = std::max(worst, std::hypot(e.x, e.y) + std::abs(wrap_angle(e.theta)));
  }
  return worst;
}

// A chain of nodes whose sequential edges are as loose as the front end's inflated match
// covariance makes them (4 cm, 0.9 deg), one of them far looser (a scan without a match), and one
// closure from the first node that pulls the last 0.4 m sideways. `local` adds the intra-submap
// edges.
std::vector<Pose2> pulled_chain(const std::vector<Pose2>& truth, bool local) {
  const std::vector<Segment> walls = corridor();
  SensorModelOptions sensor;
  SensorModel model(sensor);
  LocalConstraintOptions options;
  options.enabled = local;
  LocalConstraintBuilder builder(options, OccupancyMapperOptions{}, sensor);
  PoseGraph graph;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const std::size_t node = graph.add_node(truth[k]);
    if (k > 0) {
      PoseGraphEdge seq;
      seq.from = k - 1;
      seq.to = k;
      seq.measurement = truth[k - 1].between(truth[k]);
      // One weak joint in the middle: a scan the front end could not match.
      seq.information = k == truth.size() / 2 ? diagonal_information(0.5, 0.3) : diagonal_information(0.04, 0.015);
      graph.add_edge(seq);
    }
    const ProjectedScan scan = scan_at(walls, truth[k]);
    for (const PoseGraphEdge& e :
         builder.add_node(graph, node, 0.4 * static_cast<double>(k), scan, model.select_endpoints(scan))) {
      graph.add_edge(e);
    }
  }
  PoseGraphEdge closure;
  closure.from = 0;
  closure.to = truth.size() - 1;
  closure.measurement = truth.front().between(truth.back()).compose(Pose2{0.0, 0.4, 0.0});
  closure.information = diagonal_information(0.02, 0.01);
  closure.loop_closure = true;
  graph.add_edge(closure);
  graph.optimize();
  return graph.poses();
}

TEST(LocalConstraints, TheChainKeepsItsShapeUnderAPulledClosure) {
  const std::vector<Pose2> truth = corridor_path(0.4, 20.0);
  const std::vector<Pose2> without = pulled_chain(truth, false);
  const std::vector<Pose2> with = pulled_chain(truth, true);
  // Over 2 m of path (5 nodes): the sequential edges alone give the pull to the weak joint (a
  // kink of about 0.15 m); the local edges spread it over the chain (measured 0.02-0.04 m for
  // submaps of 4-8 m and inflations of 150-1000).
  const double bent = worst_relative_error(without, truth, 5);
  const double kept = worst_relative_error(with, truth, 5);
  EXPECT_GT(bent, 0.1);
  EXPECT_LT(kept, 0.5 * bent) << "without " << bent;
}

}  // namespace
}  // namespace botlab::slam
