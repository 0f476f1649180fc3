#include "sim/experiments/body_step_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/lib/motor_model.hpp"
#include "sim/lib/scripts.hpp"

namespace botlab::sim::experiments {
namespace {

class Recorder : public SimObserver {
 public:
  Recorder(const Pose2& start, bool turn, double command, double hold_s)
      : start_(start), turn_(turn), command_(command), hold_s_(hold_s) {}
  void on_odometry(TimestampUs, const Pose2& p) override { odometry_ = p; }
  void on_true_pose(const StampedPose2& p) override {
    const Pose2 truth = start_.between(p.pose);
    const double t = us_to_seconds(p.utime);
    double rate = 0.0;
    if (has_last_) {
      const double dt = t - last_t_;
      rate = turn_ ? angle_diff(truth.theta, last_.theta) / dt
                   : ((truth.x - last_.x) * std::cos(last_.theta) + (truth.y - last_.y) * std::sin(last_.theta)) / dt;
    }
    has_last_ = true;
    last_ = truth;
    last_t_ = t;
    series.t_s.push_back(t);
    series.command.push_back(t < hold_s_ ? command_ : 0.0);
    series.true_x_m.push_back(truth.x);
    series.odometry_x_m.push_back(odometry_.x);
    series.true_heading_rad.push_back(wrap_angle(truth.theta));
    series.odometry_heading_rad.push_back(wrap_angle(odometry_.theta));
    series.true_rate.push_back(rate);
  }
  BodyStepSeries series;

 private:
  Pose2 start_;
  bool turn_;
  double command_;
  double hold_s_;
  Pose2 odometry_;
  Pose2 last_;
  double last_t_ = 0.0;
  bool has_last_ = false;
};

// The forward speed the robot reaches for a command: each wheel's setpoint limited to the
// firmware's wheel limit and its speed to what the duty limit gives (the motor's steady state
// at that duty), converted to ground speed with the tyre's true radius.
double expected_speed_mps(const SimOptions& o, double command_mps) {
  const double limit = std::min<double>(command_mps, o.firmware.drive.max_wheel_mps);
  const double duty = o.firmware.drive.wheel.duty_limit;
  const auto wheel = [&](const WheelMotorFit& fit, double radius_m) {
    const WheelMotor motor(fit, o.motors, Rng(0, "left_motor"));
    return std::min(limit, motor.steady_state_speed_mps(duty)) * radius_m / o.motors.fit_wheel_radius_m;
  };
  return 0.5 *
         (wheel(o.motors.left, o.robot.left_wheel_radius_m) + wheel(o.motors.right, o.robot.right_wheel_radius_m));
}

}  // namespace

BodyStepResult run_body_step_experiment(const RunSetup& setup) {
  BodyStepResult result;
  const struct {
    bool turn;
    double value;
    bool pid;
  } steps[] = {{false, 0.25, false},     {false, 0.5, false}, {false, 1.0, false},    {true, kPi / 8.0, false},
               {true, kPi / 2.0, false}, {true, kPi, false},  {true, kPi / 8.0, true}};
  for (const auto& step : steps) {
    BodyStepRun run;
    run.turn = step.turn;
    run.command = step.value;
    run.gains = step.pid ? "ff-pid" : "report";
    char name[32];
    std::snprintf(name, sizeof name, "%s%.2f%s", step.turn ? "w" : "v", step.value, step.pid ? "_ff-pid" : "");
    run.name = name;
    const bool observed = step.turn && step.value == kPi;
    SimOptions o = base_options(setup, {-5.0, 0.0, 0.0});
    o.lidar.enabled = observed;  // the logged run is a whole robot log
    if (step.pid) {
      o.firmware.drive.wheel.kp = 4.0f;
      o.firmware.drive.wheel.ki = 15.0f;
      o.firmware.drive.wheel.kd = 0.1f;
    }
    run.expected = step.turn ? step.value : expected_speed_mps(o, step.value);
    CommandList commands(
        constant_script(step.turn ? 0.0 : step.value, step.turn ? step.value : 0.0, result.hold_s, 20.0));
    Simulation sim(open_arena(), o, commands);
    if (observed) {
      for (SimObserver* obs : setup.observers) sim.add_observer(*obs);
    }
    Recorder rec(o.start_pose, step.turn, step.value, result.hold_s);
    sim.add_observer(rec);
    sim.run_until(seconds_to_us(result.run_s));
    const BodyStepSeries& s = rec.series;
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < s.t_s.size(); ++i) {
      if (s.t_s[i] > result.hold_s - 1.5 && s.t_s[i] <= result.hold_s) {
        sum += s.true_rate[i];
        ++n;
      }
    }
    run.reached = sum / n;
    double t10 = -1.0;
    for (std::size_t i = 0; i < s.t_s.size() && s.t_s[i] <= result.hold_s; ++i) {
      if (t10 < 0.0 && s.true_rate[i] >= 0.1 * run.reached) t10 = s.t_s[i];
      if (s.true_rate[i] >= 0.9 * run.reached) {
        if (t10 >= 0.0) run.rise_time_s = s.t_s[i] - t10;
        break;
      }
    }
    run.final_x_error_m = std::abs(s.odometry_x_m.back() - s.true_x_m.back());
    run.final_heading_error_rad = std::abs(angle_diff(s.odometry_heading_rad.back(), s.true_heading_rad.back()));
    run.series = rec.series;
    result.runs.push_back(std::move(run));
  }
  return result;
}

}  // namespace botlab::sim::experiments
