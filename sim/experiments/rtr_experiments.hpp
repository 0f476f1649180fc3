#pragma once
// Experiments driven by the host's RTR controller (rtr_source.hpp) on the firmware's ODOMETRY,
// the way motion_controller drives the robot without SLAM:
//
// Experiment 3, odometry validation: two laps of a 0.30 m x 0.25 m rectangle, waypoints reached
//   within 1 cm (the controller's 5 cm default is a fifth of a side), and the odometry compared
//   with the ground truth, both in the frame the robot started in.
// Experiment 6, the 1 m square four times with the controller's defaults: the dead-reckoned
//   path against the true one, and the commanded and measured forward and angular velocity.
//   The same run once more on TRUE_POSE (perfect localisation) shows that the controller itself
//   closes the loop; on odometry the true path drifts by what the odometry does not see. The
//   odometry run is exactly `botlab-sim --world data/worlds/open_arena_12mx12m_5cm.map
//   --rtr-square 1 --laps 4 --duration 150 --seed S [--noise P]`.
#include <cstddef>
#include <vector>

#include "sim/experiments/experiment_support.hpp"
#include "sim/lib/rtr_source.hpp"

namespace botlab::sim::experiments {

struct RtrSeries {
  std::vector<double> t_s;
  std::vector<Pose2> truth;  // in the start frame
  std::vector<Pose2> odometry;
  std::vector<double> command_v_mps, command_w_radps;    // the last command the firmware took
  std::vector<double> measured_v_mps, measured_w_radps;  // from the firmware's wheel speeds
  std::vector<int> target;                               // the controller's waypoint index
};

struct OdometryErrors {
  double rms_position_m = 0.0;  // odometry vs truth over the run
  double max_position_m = 0.0;
  double final_position_m = 0.0;
  double final_heading_rad = 0.0;  // |odometry - truth| heading at the end
};

struct RtrRun {
  RtrPoseSource pose_source = RtrPoseSource::kOdometry;
  bool done = false;
  double done_s = -1.0;  // when the controller finished the path
  Pose2 final_truth;     // start frame
  Pose2 final_odometry;
  OdometryErrors errors;
  std::vector<double> lap_end_s;                 // when each lap's last waypoint was reached
  std::vector<double> lap_end_truth_distance_m;  // true distance from the start at each lap end
  uint64_t collisions = 0;
  uint64_t watchdog_stops = 0;
  RtrSeries series;
};

struct RectangleResult {
  double width_m = 0.30;
  double height_m = 0.25;
  int laps = 2;
  RtrRun run;  // goes to the observers
};

struct SquareResult {
  double side_m = 1.0;
  int laps = 4;
  double duration_s = 150.0;
  RtrRun on_odometry;  // goes to the observers
  RtrRun on_true_pose;
};

RectangleResult run_odometry_rectangle_experiment(const RunSetup& setup);
SquareResult run_rtr_square_experiment(const RunSetup& setup);

}  // namespace botlab::sim::experiments
