#pragma once
// Where to drive to tell look-alike places apart (issue 17, "active disambiguation").
//
// A robot that is unsure where it is holds a few places it may be at (the hypotheses: poses on a
// known map whose expected scans all explain what it has seen). It cannot drive to a point of
// the map, since it does not know where it is on the map; it can drive a motion relative to
// itself. A relative motion d takes the robot, if it is at place h, to h.compose(d). So a useful
// motion is one after which the places' expected scans differ: once there, the scan rules out
// all but the right place. This is active localization as in Burgard, Fox and Thrun, "Active
// mobile robot localization" (IJCAI 1997) and Probabilistic Robotics 17.4 (choose the action
// whose expected observation best separates the beliefs), with the expected scans ray-cast in
// the map instead of an entropy over the full belief.
//
// choose_viewpoint():
//  1. candidates: the free-space cells on a lattice of candidate_step_m reachable from the
//     heaviest place within max_travel_m of path (8-connected, cells clear of robot_radius_m,
//     the planner's rule) and at least min_travel_m away from it, each as a relative motion d;
//  2. each candidate's *difference*: for every pair of places (i, j), the fraction of the
//     `rays` expected ranges (equally spaced over the full turn, ray-cast to max_range_m in the
//     map: the first occupied cell, log-odds > 0) from h_i.compose(d) and h_j.compose(d) that
//     differ by more than range_difference_m; the pairs' mean weighted by w_i w_j. A candidate
//     that is not clear of obstacles at some place (the motion would drive into a wall there)
//     is skipped;
//  3. the candidate with the largest difference minus travel_cost_per_m times its path length
//     whose difference reaches min_difference and whose A* path (planned at the heaviest place)
//     is clear at every place, moved there by the same relative motion. None: no viewpoint
//     (nullopt): the places cannot be told apart from anywhere near (a symmetric world, where
//     every place's expected scans are the same from every relative motion).
// Deterministic; reads the map and the distance grid only.
#include <optional>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/planning/distance_grid.hpp"

namespace botlab::planning {

struct PlaceHypothesis {
  Pose2 pose;           // the robot's pose on the map if it is at this place
  double weight = 1.0;  // > 0, need not be normalised
};

struct ViewpointOptions {
  double max_travel_m = 2.0;        // path length from the robot [m]
  double min_travel_m = 0.3;        // straight-line distance from the robot [m]
  double candidate_step_m = 0.15;   // candidate lattice [m] (rounded to whole cells, at least one)
  double robot_radius_m = 0.17;     // clearance of viewpoints and paths at every place (botlab explore's)
  int rays = 90;                    // expected ranges per scan, over the full turn
  double max_range_m = 5.0;         // of the expected ranges [m]
  double range_difference_m = 0.3;  // a ray differs when the two places' ranges differ by more [m]
  double min_difference = 0.1;      // a useful viewpoint: at least this fraction of the rays differ
  double travel_cost_per_m = 0.05;  // difference given up per metre of path
  int max_places = 4;               // the heaviest places compared

  void check() const;  // throws std::invalid_argument naming the field
};

struct Viewpoint {
  Pose2 motion;                    // relative to the robot (its frame): where to go
  std::vector<Point2> path_robot;  // the path in the robot's frame, from (0, 0) to motion
  double difference = 0.0;         // the weighted fraction of rays that differ there
  double difference_here = 0.0;    // the same where the robot is now
  double path_length_m = 0.0;
  std::size_t candidates = 0;  // candidates scored
};

// Expected ranges from `pose`: ray k at heading pose.theta + 2 pi k / rays, to the first
// occupied cell (log-odds > 0) or max_range_m (also when the ray leaves the map).
std::vector<double> expected_ranges(const OccupancyGrid& map, const Pose2& pose, int rays, double max_range_m);

// The fraction of rays whose ranges differ by more than threshold_m (same sizes, not empty).
double range_difference(const std::vector<double>& a, const std::vector<double>& b, double threshold_m);

// The weighted mean over pairs of places of range_difference at place.compose(motion).
double places_difference(const OccupancyGrid& map, const std::vector<PlaceHypothesis>& places, const Pose2& motion,
                         const ViewpointOptions& options);

// See the header. `grid` is the distance grid of `map` (unknown cells as obstacles, as the
// planner uses it). Fewer than two places: nullopt. Throws std::invalid_argument for bad options.
std::optional<Viewpoint> choose_viewpoint(const OccupancyGrid& map, const DistanceGrid& grid,
                                          std::vector<PlaceHypothesis> places, const ViewpointOptions& options = {});

}  // namespace botlab::planning
