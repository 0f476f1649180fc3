#pragma once
// Experiment 4, gyrodometry against plain odometry when a wheel slips over bumps.
//
// The robot drives straight at 0.25 m/s for 10 s. Three times a wheel goes over an edge (a door
// sill, a cable) and spins free for 50 ms (slip 1: its encoder counts 12.5 mm the ground does
// not see, a phantom turn of 80 mrad): the left wheel at 2.0037 s, 4.5071 s and 7.0113 s
// (off the 10 ms loop grid, as real bumps are, so the partial updates at a bump's ends count).
// Plain odometry is the firmware core's dead reckoning from the same encoder ticks
// (mbot_odometry_update, nominal geometry); gyrodometry is the firmware's ODOMETRY.
//
// What a bump does per update decides the threshold: at 100 Hz a wheel spinning free at
// 0.25 m/s adds 2.5 mm per update, 16 mrad of heading difference, while normal driving differs
// by at most ~2.3 mrad per update (1-2 encoder ticks of quantisation, 1.1 mrad each; measured up
// to 0.8 m/s and pi rad/s). The report's 0.109 rad was for a slower update and at 100 Hz
// would need 1.7 m/s of slip: it never fires. So the experiment runs the report's threshold and
// the firmware's default, 5 mrad per update (chosen from this experiment).
//
// Heading errors are against the truth. The measure is each bump's share: the change of the
// heading error from 0.1 s before the bump to 0.3 s after it, summed in magnitude over the
// bumps, so the tyre and track errors of the realistic robot (which drift both estimates
// alike) do not count.
#include <string>
#include <vector>

#include "mbot_core/params.h"
#include "sim/experiments/experiment_support.hpp"
#include "sim/lib/slip_model.hpp"

namespace botlab::sim::experiments {

struct GyrodometryOptions {
  double speed_mps = 0.25;
  double duration_s = 10.0;
  std::vector<SlipEvent> bumps = {{2.0037, 0.05, 1.0, 0.0}, {4.5071, 0.05, 1.0, 0.0}, {7.0113, 0.05, 1.0, 0.0}};
  std::vector<float> thresholds_rad = {MBOT_GYRODOMETRY_REPORT_THRESHOLD_RAD,
                                       MBOT_GYRODOMETRY_THRESHOLD_RAD};  // report, firmware default
};

struct GyrodometrySeries {
  std::vector<double> t_s;
  std::vector<double> true_heading_rad;   // in the odometry frame (relative to the start)
  std::vector<double> plain_heading_rad;  // wheel odometry alone
  std::vector<double> gyro_heading_rad;   // the firmware's gyrodometry (ODOMETRY)
  std::vector<double> gyro_used;          // 1 where gyrodometry took the gyro's heading
};

struct GyrodometryRun {
  float threshold_rad = 0.0f;
  double plain_bump_error_rad = 0.0;  // sum over bumps of |change of the heading error|
  double gyro_bump_error_rad = 0.0;
  double ratio = 0.0;                  // plain / gyrodometry (inf if the latter is 0)
  double plain_final_error_rad = 0.0;  // |heading error| at the end
  double gyro_final_error_rad = 0.0;
  uint64_t gyro_updates = 0;  // updates on which the gyro's heading was taken
  GyrodometrySeries series;
};

struct GyrodometryResult {
  GyrodometryOptions options;
  std::vector<GyrodometryRun> runs;  // per threshold; the last one's run goes to the observers
};

GyrodometryResult run_gyrodometry_experiment(const RunSetup& setup, const GyrodometryOptions& options = {});

}  // namespace botlab::sim::experiments
