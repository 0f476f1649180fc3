#pragma once
// Experiment 5, robot-frame velocity steps: from rest, MBOT_MOTOR_COMMAND steps of forward
// speed 0.25, 0.5 and 1.0 m/s (no turn) and of turn rate pi/8, pi/2 and pi rad/s (no forward
// speed), each held for 3 s (20 Hz commands) and then stopped, each run from the arena's west
// side with the firmware's default (the report's) wheel gains; and the pi/8 step once more with
// the wheel-step experiment's FF+PID gains (kp 4, ki 15, kd 0.1). Measured on the truth (start
// frame): the rate reached (mean over the last 1.5 s of the step) against what the robot can
// do, its 10-90% rise time, and how far odometry is from the truth in x and heading at the end.
// What the robot can do: the command, except that no wheel goes beyond the firmware's 0.8 m/s
// setpoint limit (mbot_app/drive.h) nor the wheel controller's 0.85 duty limit (~0.76 m/s on
// the right motor's fit), so the 1.0 m/s step tops out below 0.8 m/s; the heading of the turn
// steps wraps at +-pi, as the plot shows.
#include <string>
#include <vector>

#include "sim/experiments/experiment_support.hpp"

namespace botlab::sim::experiments {

struct BodyStepSeries {
  std::vector<double> t_s;
  std::vector<double> command;                                 // v [m/s] or w [rad/s], whichever the step sets
  std::vector<double> true_x_m, odometry_x_m;                  // start frame
  std::vector<double> true_heading_rad, odometry_heading_rad;  // wrapped to (-pi, pi]
  std::vector<double> true_rate;                               // true forward speed [m/s] or turn rate [rad/s]
};

struct BodyStepRun {
  std::string name;              // "v0.25", ..., "w3.14"
  bool turn = false;             // a turn-rate step
  double command = 0.0;          // [m/s] or [rad/s]
  std::string gains;             // "report" or "ff-pid"
  double expected = 0.0;         // what the robot can do (above), [m/s] or [rad/s]
  double reached = 0.0;          // mean true rate over the step's last 1.5 s
  double rise_time_s = -1.0;     // 10% to 90% of `reached`
  double final_x_error_m = 0.0;  // |odometry - truth| at the end of the run
  double final_heading_error_rad = 0.0;
  BodyStepSeries series;
};

struct BodyStepResult {
  double hold_s = 3.0;
  double run_s = 4.0;
  std::vector<BodyStepRun> runs;  // the pi rad/s run goes to the observers
};

BodyStepResult run_body_step_experiment(const RunSetup& setup);

}  // namespace botlab::sim::experiments
