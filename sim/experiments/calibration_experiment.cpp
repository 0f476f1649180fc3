#include "sim/experiments/calibration_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace botlab::sim::experiments {
namespace {

FitComparison compare(double true_slope, double true_intercept, const mbot_affine_fit_t& fit) {
  FitComparison c;
  c.true_slope = true_slope;
  c.true_intercept_mps = true_intercept;
  c.fitted_slope = fit.slope;
  c.fitted_intercept_mps = fit.intercept_mps;
  c.slope_error = (c.fitted_slope - true_slope) / std::abs(true_slope);
  c.intercept_error = (c.fitted_intercept_mps - true_intercept) / std::abs(true_intercept);
  return c;
}

CalibrationSweepResult sweep(const RunSetup& setup, const std::string& name, const mbot_calib_sweep_params_t& params,
                             bool observed) {
  SimOptions o = base_options(setup, {0.0, 0.0, 0.0});
  o.lidar.enabled = false;
  o.firmware.calibration_sweep = params;
  CommandList commands({MotorCommand::calibration_run(0)});
  Simulation sim(open_arena(), o, commands);
  if (observed) {
    for (SimObserver* obs : setup.observers) sim.add_observer(*obs);
  }
  const long magnitudes = std::lround(params.max_duty / params.duty_step);
  const double expected_s = 2.0 * static_cast<double>(magnitudes) * (params.settle_s + params.measure_s);
  run_until(sim, seconds_to_us(expected_s + 5.0),
            [&] { return sim.now_us() > 0 && sim.firmware().calibration_sweep().state != MBOT_CALIB_SWEEP_RUNNING; });
  const mbot_calib_sweep_t& s = sim.firmware().calibration_sweep();
  if (s.state != MBOT_CALIB_SWEEP_DONE) {
    throw std::runtime_error("calibration sweep '" + name + "' did not finish with a valid fit");
  }
  CalibrationSweepResult r;
  r.name = name;
  r.params = params;
  r.state = s.state;
  r.duration_s = us_to_seconds(sim.now_us());
  const WheelMotorFit& l = o.motors.left;
  const WheelMotorFit& rt = o.motors.right;
  r.left_forward = compare(l.forward_slope_mps_per_duty, l.forward_intercept_mps, s.result.left.forward);
  r.left_backward = compare(l.backward_slope_mps_per_duty, l.backward_intercept_mps, s.result.left.backward);
  r.right_forward = compare(rt.forward_slope_mps_per_duty, rt.forward_intercept_mps, s.result.right.forward);
  r.right_backward = compare(rt.backward_slope_mps_per_duty, rt.backward_intercept_mps, s.result.right.backward);
  for (const FitComparison* c : {&r.left_forward, &r.left_backward, &r.right_forward, &r.right_backward}) {
    r.worst_error = std::max({r.worst_error, std::abs(c->slope_error), std::abs(c->intercept_error)});
  }
  for (std::size_t i = 0; i < s.n_done; ++i) {
    r.duty.push_back(s.duty[i]);
    r.left_mps.push_back(s.left_mps[i]);
    r.right_mps.push_back(s.right_mps[i]);
  }
  return r;
}

}  // namespace

mbot_calib_sweep_params_t experiment_sweep_params() {
  mbot_calib_sweep_params_t p = mbot_calib_sweep_default_params();
  p.duty_step = 0.025f;  // 64 samples, MBOT_CALIB_SWEEP_MAX_SAMPLES
  p.max_duty = 0.8f;
  p.settle_s = 0.6f;  // 6 motor time constants
  p.measure_s = 4.0f;
  return p;
}

CalibrationResult run_calibration_experiment(const RunSetup& setup) {
  CalibrationResult r;
  r.firmware = sweep(setup, "firmware", mbot_calib_sweep_default_params(), false);
  r.experiment = sweep(setup, "experiment", experiment_sweep_params(), true);
  return r;
}

}  // namespace botlab::sim::experiments
