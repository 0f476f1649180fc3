#pragma once
// Experiment 1, motor calibration: the firmware's calibration mode (mbot_app/calib_sweep.h: an
// open-loop PWM sweep measured with the encoders, fitted by mbot_calib_fit_wheel, the code the
// RP2040 runs) on the simulated robot, and its fits against the simulator's true motor fits
// (MotorOptions, in the firmware's units: angular speed x the nominal radius).
//
// Two sweeps: the firmware's own parameters (0.05 duty steps, 0.6 s settle, 0.5 s measure) and
// the experiment's (0.025 steps, 0.6 s settle, 4.0 s measure). Each sample follows one of the
// opposite sign, so the settle must cover the motors' 0.1 s lag several times over (a 0.2 s
// settle left fits ~11% low); the longer windows average the 2% motor noise down (the
// intercepts, ~7% of full speed, are what the noise limits: 4 s windows keep them within 2%
// on 7 of seeds 1-8, the firmware's 0.5 s windows within 5%).
#include <string>
#include <vector>

#include "mbot_app/calib_sweep.h"
#include "sim/experiments/experiment_support.hpp"

namespace botlab::sim::experiments {

struct FitComparison {
  double true_slope = 0.0;  // [m/s per duty]
  double fitted_slope = 0.0;
  double true_intercept_mps = 0.0;
  double fitted_intercept_mps = 0.0;
  double slope_error = 0.0;      // (fitted - true) / |true|
  double intercept_error = 0.0;  // (fitted - true) / |true|
};

struct CalibrationSweepResult {
  std::string name;  // "firmware" or "experiment"
  mbot_calib_sweep_params_t params{};
  mbot_calib_sweep_state_t state = MBOT_CALIB_SWEEP_IDLE;
  double duration_s = 0.0;  // simulated time the sweep took
  FitComparison left_forward, left_backward, right_forward, right_backward;
  double worst_error = 0.0;  // largest |slope_error| or |intercept_error|
  std::vector<double> duty;  // the sweep's samples, as the firmware measured them
  std::vector<double> left_mps;
  std::vector<double> right_mps;
};

struct CalibrationResult {
  CalibrationSweepResult firmware;    // mbot_calib_sweep_default_params()
  CalibrationSweepResult experiment;  // the longer sweep; its run goes to the observers
};

mbot_calib_sweep_params_t experiment_sweep_params();

// Throws std::runtime_error when a sweep does not finish.
CalibrationResult run_calibration_experiment(const RunSetup& setup);

}  // namespace botlab::sim::experiments
