#include "sim/experiments/wheel_step_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace botlab::sim::experiments {
namespace {

constexpr double kCommandRateHz = 20.0;

struct Schedule {
  std::vector<MotorCommand> commands;
  std::vector<double> step_start_s;
  double end_s = 0.0;
  double command_at(double t_s, const std::vector<double>& steps, double step_s) const {
    for (std::size_t i = 0; i < step_start_s.size(); ++i) {
      if (t_s >= step_start_s[i] && t_s < step_start_s[i] + step_s) return steps[i];
    }
    return 0.0;
  }
};

Schedule schedule(const WheelStepOptions& o) {
  Schedule s;
  double t = o.rest_s;  // start from rest
  for (double v : o.steps_mps) {
    s.step_start_s.push_back(t);
    t += o.step_s + o.rest_s;
    (void)v;
  }
  s.end_s = t;
  const auto n = static_cast<int64_t>(std::llround(s.end_s * kCommandRateHz));
  for (int64_t k = 0; k <= n; ++k) {
    const double tk = static_cast<double>(k) / kCommandRateHz;
    const double v = s.command_at(tk, o.steps_mps, o.step_s);
    s.commands.push_back(MotorCommand::wheel_speeds(seconds_to_us(tk), v, v));
  }
  return s;
}

class Recorder : public SimObserver {
 public:
  Recorder(const Schedule& s, const WheelStepOptions& o) : schedule_(s), options_(o) {}
  void on_firmware_tick(const FirmwareTick& tick, const WheelTruth& truth) override {
    const double t = us_to_seconds(tick.utime);
    series.t_s.push_back(t);
    series.command_mps.push_back(schedule_.command_at(t, options_.steps_mps, options_.step_s));
    series.left_true_mps.push_back(truth.left_motor_mps);
    series.right_true_mps.push_back(truth.right_motor_mps);
    series.left_measured_mps.push_back(tick.left.measured_mps);
    series.right_measured_mps.push_back(tick.right.measured_mps);
    series.left_duty.push_back(tick.left.duty);
    series.right_duty.push_back(tick.right.duty);
  }
  WheelStepSeries series;

 private:
  const Schedule& schedule_;
  const WheelStepOptions& options_;
};

}  // namespace

std::vector<WheelGains> wheel_step_gains() {
  const mbot_wheel_controller_params_t d = mbot_wheel_controller_default_params();
  return {{"ff-only", MBOT_WHEEL_MODE_FF_ONLY, d.kp, d.ki, d.kd, 11.1},
          {"ff-pd", MBOT_WHEEL_MODE_FF_PD, d.kp, d.ki, d.kd, 11.1},
          {"ff-pid", MBOT_WHEEL_MODE_FF_PD, 4.0f, 15.0f, 0.1f, 11.1},
          {"ff-pd-matched", MBOT_WHEEL_MODE_FF_PD, d.kp, d.ki, d.kd, 12.0}};
}

WheelStepResult run_wheel_step_experiment(const RunSetup& setup, const WheelStepOptions& options) {
  if (options.repeats < 1) throw std::invalid_argument("wheel steps: repeats must be >= 1");
  WheelStepResult result;
  result.options = options;
  const Schedule plan = schedule(options);
  for (const WheelGains& g : options.gains) {
    WheelStepRun run;
    run.gains = g;
    for (int k = 0; k < options.repeats; ++k) {
      RunSetup repeat = setup;
      repeat.seed = setup.seed + static_cast<uint64_t>(k);
      // Start at the arena's west side facing east: the steps drive ~2.4 m forward.
      SimOptions o = base_options(repeat, {-4.0, 0.0, 0.0});
      o.lidar.enabled = false;
      o.motors.battery_voltage_v = g.battery_voltage_v;
      o.firmware.drive.wheel.mode = g.mode;
      o.firmware.drive.wheel.kp = g.kp;
      o.firmware.drive.wheel.ki = g.ki;
      o.firmware.drive.wheel.kd = g.kd;
      CommandList commands(plan.commands);
      Simulation sim(open_arena(), o, commands);
      Recorder rec(plan, options);
      sim.add_observer(rec);
      if (g.name == "ff-pd" && k == 0) {
        for (SimObserver* obs : setup.observers) sim.add_observer(*obs);
      }
      sim.run_until(seconds_to_us(plan.end_s));
      WheelStepSeries& s = run.series;
      if (k == 0) {
        s = rec.series;
        s.left_mean_mps.assign(s.t_s.size(), 0.0);
        s.right_mean_mps.assign(s.t_s.size(), 0.0);
      }
      for (std::size_t i = 0; i < s.t_s.size(); ++i) {
        s.left_mean_mps[i] += rec.series.left_true_mps[i] / options.repeats;
        s.right_mean_mps[i] += rec.series.right_true_mps[i] / options.repeats;
      }
    }
    StepMeasureOptions mo;
    mo.smoothing_s = 0.05;
    for (std::size_t i = 0; i < options.steps_mps.size(); ++i) {
      const double t0 = plan.step_start_s[i];
      const double t1 = t0 + options.step_s;
      for (bool left : {true, false}) {
        const StepMeasures m = measure_step(run.series.t_s, left ? run.series.left_mean_mps : run.series.right_mean_mps,
                                            t0, t1, options.steps_mps[i], mo);
        (left ? run.left : run.right).push_back(m);
        run.worst_steady_state_error = std::max(run.worst_steady_state_error, std::abs(m.steady_state_error));
        run.worst_overshoot = std::max(run.worst_overshoot, m.overshoot);
        if (m.settling_time_s < 0.0 || run.worst_settling_time_s < 0.0) {
          run.worst_settling_time_s = -1.0;
        } else {
          run.worst_settling_time_s = std::max(run.worst_settling_time_s, m.settling_time_s);
        }
      }
    }
    run.meets_claim = run.worst_settling_time_s >= 0.0 && run.worst_settling_time_s <= 0.5 &&
                      run.worst_steady_state_error < 0.02 && run.worst_overshoot < 0.10;
    result.runs.push_back(std::move(run));
  }
  return result;
}

}  // namespace botlab::sim::experiments
