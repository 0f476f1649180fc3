#pragma once
// Experiment 2, wheel speed steps: both wheels commanded (the firmware's wheel-speed command)
// from rest to 0.2, 0.4 and 0.6 m/s in turn, 2 s each with 1 s stops between, under wheel
// controllers of the firmware core (mbot_core/wheel_controller.h):
//   ff-only        feedforward from the calibration alone;
//   ff-pd          the report's feedforward + PD (kp 1.0, kd 0.4, ki 0);
//   ff-pid         feedforward + PID, kp 4.0, ki 15.0, kd 0.1 (found by a grid search on this
//                  plant: kp 1-6, ki 5-30, kd 0-0.4; the smallest kp that settles in 0.5 s
//                  with the overshoot well under 10%);
//   ff-pd-matched  the report's gains on a plant that matches the calibration exactly.
// The first three run on a plant that differs from the calibration as a real one does: the
// battery is at 11.1 V (a 12 V pack part-discharged) while the fits were taken at 12 V, so the
// motors are 7.5% weaker than the feedforward expects.
//
// The motors' speed noise (2% std, 0.1 s correlation) would swamp a 2% band on any single run,
// so, as one measures step responses of noisy plants, each controller is stepped `repeats`
// times with seeds seed, seed + 1, ... and the measures (experiment_support.hpp measure_step)
// are taken on the ensemble mean of the true wheel speed (angular speed x nominal radius, the
// unit the controller works in), per wheel and step: the mean error from 0.5 s after the step
// to its end, the overshoot, and the settling time into a 2% band (0.05 s mean).
#include <string>
#include <vector>

#include "mbot_core/wheel_controller.h"
#include "sim/experiments/experiment_support.hpp"

namespace botlab::sim::experiments {

struct WheelGains {
  std::string name;
  mbot_wheel_mode_t mode = MBOT_WHEEL_MODE_FF_PD;
  float kp = 0.0f;
  float ki = 0.0f;
  float kd = 0.0f;
  double battery_voltage_v = 11.1;  // the plant's; the calibration's fits are at 12 V
};

// ff-only, ff-pd, ff-pid, ff-pd-matched (above).
std::vector<WheelGains> wheel_step_gains();

struct WheelStepOptions {
  std::vector<WheelGains> gains = wheel_step_gains();
  std::vector<double> steps_mps = {0.2, 0.4, 0.6};
  double step_s = 2.0;
  double rest_s = 1.0;
  int repeats = 10;  // runs per controller, averaged (above)
};

struct WheelStepSeries {
  std::vector<double> t_s;
  std::vector<double> command_mps;                    // the commanded wheel speed (both wheels)
  std::vector<double> left_mean_mps, right_mean_mps;  // ensemble means of the true speed
  // The first run's own: true speed, the firmware's encoder speed, duty.
  std::vector<double> left_true_mps, right_true_mps;
  std::vector<double> left_measured_mps, right_measured_mps;
  std::vector<double> left_duty, right_duty;
};

struct WheelStepRun {
  WheelGains gains;
  std::vector<StepMeasures> left;  // one per step
  std::vector<StepMeasures> right;
  double worst_steady_state_error = 0.0;  // largest |steady_state_error|
  double worst_overshoot = 0.0;
  double worst_settling_time_s = 0.0;  // -1 if some step never settles
  // The report's claim, "steady-state error < 2% within 0.5 s, overshoot < 10%": every step
  // settles into the 2% band within 0.5 s, and overshoots by less than 10%.
  bool meets_claim = false;
  WheelStepSeries series;
};

struct WheelStepResult {
  WheelStepOptions options;
  // In options.gains order; the first run of the "ff-pd" controller goes to the observers.
  std::vector<WheelStepRun> runs;
};

WheelStepResult run_wheel_step_experiment(const RunSetup& setup, const WheelStepOptions& options = {});

}  // namespace botlab::sim::experiments
