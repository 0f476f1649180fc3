#include "sim/experiments/experiment_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "sim/experiments/body_step_experiment.hpp"
#include "sim/experiments/calibration_experiment.hpp"
#include "sim/experiments/rtr_experiments.hpp"
#include "sim/experiments/gyrodometry_experiment.hpp"
#include "sim/experiments/wheel_step_experiment.hpp"

namespace botlab::sim::experiments {
namespace {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

nlohmann::json fit_json(const FitComparison& c) {
  return {{"true_slope", c.true_slope},
          {"fitted_slope", c.fitted_slope},
          {"slope_error", c.slope_error},
          {"true_intercept_mps", c.true_intercept_mps},
          {"fitted_intercept_mps", c.fitted_intercept_mps},
          {"intercept_error", c.intercept_error}};
}

nlohmann::json sweep_json(const CalibrationSweepResult& s) {
  return {{"duty_step", s.params.duty_step},
          {"max_duty", s.params.max_duty},
          {"settle_s", s.params.settle_s},
          {"measure_s", s.params.measure_s},
          {"samples", s.duty.size()},
          {"duration_s", s.duration_s},
          {"left_forward", fit_json(s.left_forward)},
          {"left_backward", fit_json(s.left_backward)},
          {"right_forward", fit_json(s.right_forward)},
          {"right_backward", fit_json(s.right_backward)},
          {"worst_error", s.worst_error}};
}

std::string fit_line(const char* what, const FitComparison& c) {
  return format("  %-14s slope %.4f (true %.4f, %+.2f%%)  intercept %+.4f m/s (true %+.4f, %+.2f%%)\n", what,
                c.fitted_slope, c.true_slope, 100.0 * c.slope_error, c.fitted_intercept_mps, c.true_intercept_mps,
                100.0 * c.intercept_error);
}

std::string sweep_summary(const CalibrationSweepResult& s) {
  std::string out =
      format("%s sweep (step %.3f, settle %.1f s, measure %.1f s, %zu samples, %.1f s):\n", s.name.c_str(),
             s.params.duty_step, s.params.settle_s, s.params.measure_s, s.duty.size(), s.duration_s);
  out += fit_line("left forward", s.left_forward);
  out += fit_line("left backward", s.left_backward);
  out += fit_line("right forward", s.right_forward);
  out += fit_line("right backward", s.right_backward);
  out += format("  worst error %.2f%%\n", 100.0 * s.worst_error);
  return out;
}

CsvTable sweep_table(const CalibrationSweepResult& s) {
  CsvTable t({"duty", "left_mps", "right_mps"});
  for (std::size_t i = 0; i < s.duty.size(); ++i) t.add({s.duty[i], s.left_mps[i], s.right_mps[i]});
  return t;
}

}  // namespace

ExperimentOutput calibration_output(const RunSetup& setup) {
  const CalibrationResult r = run_calibration_experiment(setup);
  ExperimentOutput out;
  out.numbers = {{"firmware_sweep", sweep_json(r.firmware)},
                 {"experiment_sweep", sweep_json(r.experiment)},
                 {"claim", "experiment sweep recovers every true slope and intercept within 2%"}};
  out.claims_hold = r.experiment.worst_error < 0.02;
  out.numbers["claim_holds"] = out.claims_hold;
  out.tables.emplace_back("_experiment_sweep", sweep_table(r.experiment));
  out.tables.emplace_back("_firmware_sweep", sweep_table(r.firmware));
  // The true curves, for the plot.
  CsvTable truth({"duty", "left_mps", "right_mps"});
  const auto speed = [](const FitComparison& fwd, const FitComparison& bwd, double d) {
    if (d > 0.0) return std::max(0.0, fwd.true_slope * d + fwd.true_intercept_mps);
    if (d < 0.0) return std::min(0.0, bwd.true_slope * d + bwd.true_intercept_mps);
    return 0.0;
  };
  for (int i = -100; i <= 100; ++i) {
    const double d = 0.01 * i;
    truth.add({d, speed(r.experiment.left_forward, r.experiment.left_backward, d),
               speed(r.experiment.right_forward, r.experiment.right_backward, d)});
  }
  out.tables.emplace_back("_truth", truth);
  out.summary = sweep_summary(r.firmware) + sweep_summary(r.experiment) +
                format("claim (experiment sweep within 2%%): %s", out.claims_hold ? "holds" : "FAILS");
  return out;
}

namespace {

nlohmann::json step_json(const StepMeasures& m) {
  return {{"setpoint_mps", m.setpoint},
          {"steady_state_error", m.steady_state_error},
          {"overshoot", m.overshoot},
          {"time_to_band_s", m.time_to_band_s},
          {"settling_time_s", m.settling_time_s}};
}

}  // namespace

ExperimentOutput wheel_steps_output(const RunSetup& setup) {
  const WheelStepResult r = run_wheel_step_experiment(setup);
  ExperimentOutput out;
  out.numbers["calibration_voltage_v"] = 12.0;
  out.numbers["repeats"] = r.options.repeats;
  out.numbers["claim"] =
      "FF only shows a steady-state error; FF + feedback settles within 2% in 0.5 s (ensemble "
      "mean of the repeats), overshoot < 10%";
  std::string summary =
      format("wheel steps to 0.2, 0.4, 0.6 m/s, ensemble means of %d runs; calibration at 12 V\n", r.options.repeats);
  bool report_meets = false;
  bool some_meets = false;
  for (const WheelStepRun& run : r.runs) {
    nlohmann::json j = {{"kp", run.gains.kp},
                        {"ki", run.gains.ki},
                        {"kd", run.gains.kd},
                        {"battery_voltage_v", run.gains.battery_voltage_v},
                        {"worst_steady_state_error", run.worst_steady_state_error},
                        {"worst_overshoot", run.worst_overshoot},
                        {"worst_settling_time_s", run.worst_settling_time_s},
                        {"meets_claim", run.meets_claim}};
    for (std::size_t i = 0; i < run.left.size(); ++i) {
      j["steps"].push_back({{"left", step_json(run.left[i])}, {"right", step_json(run.right[i])}});
    }
    out.numbers["runs"][run.gains.name] = j;
    summary += format(
        "  %-13s %4.1f V kp %.2f ki %5.2f kd %.2f: worst steady-state error %5.2f%%, "
        "overshoot %5.2f%%, settling into 2%% %s: claim %s\n",
        run.gains.name.c_str(), run.gains.battery_voltage_v, run.gains.kp, run.gains.ki, run.gains.kd,
        100.0 * run.worst_steady_state_error, 100.0 * run.worst_overshoot,
        run.worst_settling_time_s < 0.0 ? "never" : format("%.2f s", run.worst_settling_time_s).c_str(),
        run.meets_claim ? "met" : "not met");
    if (run.gains.name == "ff-pd") report_meets = run.meets_claim;
    if (run.gains.name == "ff-pid" && run.meets_claim) some_meets = true;
    CsvTable t({"t_s", "command_mps", "left_mean_mps", "right_mean_mps", "left_true_mps", "right_true_mps",
                "left_measured_mps", "right_measured_mps", "left_duty", "right_duty"});
    const WheelStepSeries& s = run.series;
    for (std::size_t i = 0; i < s.t_s.size(); ++i) {
      t.add({s.t_s[i], s.command_mps[i], s.left_mean_mps[i], s.right_mean_mps[i], s.left_true_mps[i],
             s.right_true_mps[i], s.left_measured_mps[i], s.right_measured_mps[i], s.left_duty[i], s.right_duty[i]});
    }
    out.tables.emplace_back("_" + run.gains.name, t);
  }
  // FF only must show the steady-state error the feedback removes.
  const bool ff_shows_error = r.runs.front().worst_steady_state_error > 0.02;
  out.numbers["report_gains_meet_claim"] = report_meets;
  out.numbers["ff_only_shows_steady_state_error"] = ff_shows_error;
  out.claims_hold = ff_shows_error && some_meets;
  out.numbers["claim_holds"] = out.claims_hold;
  summary += format(
      "FF only shows a steady-state error: %s; the report's FF+PD gains %s the claim; "
      "%s",
      ff_shows_error ? "yes" : "NO", report_meets ? "meet" : "do not meet",
      some_meets ? "ff-pid meets it" : "ff-pid does NOT meet it");
  out.summary = summary;
  return out;
}

ExperimentOutput gyrodometry_output(const RunSetup& setup) {
  const GyrodometryResult r = run_gyrodometry_experiment(setup);
  ExperimentOutput out;
  out.numbers["speed_mps"] = r.options.speed_mps;
  for (const SlipEvent& b : r.options.bumps) {
    out.numbers["bumps"].push_back({{"start_s", b.start_s},
                                    {"duration_s", b.duration_s},
                                    {"left_slip", b.left_fraction},
                                    {"right_slip", b.right_fraction}});
  }
  out.numbers["claim"] = "gyrodometry's bump heading error at least 5x smaller than odometry's";
  std::string summary = format(
      "straight at %.2f m/s, %zu bumps (a wheel spinning free for "
      "50 ms); heading error the bumps caused:\n",
      r.options.speed_mps, r.options.bumps.size());
  out.claims_hold = false;
  for (const GyrodometryRun& run : r.runs) {
    const std::string key = format("threshold_%g_rad", static_cast<double>(run.threshold_rad));
    out.numbers["runs"][key] = {{"threshold_rad", run.threshold_rad},
                                {"plain_bump_error_rad", run.plain_bump_error_rad},
                                {"gyro_bump_error_rad", run.gyro_bump_error_rad},
                                {"ratio", run.ratio},
                                {"plain_final_error_rad", run.plain_final_error_rad},
                                {"gyro_final_error_rad", run.gyro_final_error_rad},
                                {"gyro_updates", run.gyro_updates}};
    summary += format(
        "  threshold %.3f rad/update: odometry %.4f rad, gyrodometry %.4f rad "
        "(%.1fx smaller; gyro taken on %llu updates); final |heading error| "
        "%.4f vs %.4f rad\n",
        static_cast<double>(run.threshold_rad), run.plain_bump_error_rad, run.gyro_bump_error_rad, run.ratio,
        static_cast<unsigned long long>(run.gyro_updates), run.plain_final_error_rad, run.gyro_final_error_rad);
    if (run.threshold_rad == MBOT_GYRODOMETRY_THRESHOLD_RAD && run.ratio >= 5.0) {
      out.claims_hold = true;
    }
    CsvTable t({"t_s", "true_heading_rad", "odometry_heading_rad", "gyrodometry_heading_rad", "gyro_used"});
    const GyrodometrySeries& s = run.series;
    for (std::size_t i = 0; i < s.t_s.size() && i < s.true_heading_rad.size(); ++i) {
      t.add({s.t_s[i], s.true_heading_rad[i], s.plain_heading_rad[i], s.gyro_heading_rad[i], s.gyro_used[i]});
    }
    out.tables.emplace_back("_" + key, t);
  }
  out.numbers["claim_holds"] = out.claims_hold;
  summary +=
      format("claim (>= 5x at the firmware's default threshold): %s; the report's threshold (0.109 rad) %s",
             out.claims_hold ? "holds" : "FAILS", r.runs.front().gyro_updates == 0 ? "never fires at 100 Hz" : "fires");
  out.summary = summary;
  return out;
}

namespace {

nlohmann::json pose_json(const Pose2& p) { return {p.x, p.y, p.theta}; }

nlohmann::json rtr_json(const RtrRun& r) {
  return {{"pose_source", r.pose_source == RtrPoseSource::kOdometry ? "odometry" : "true"},
          {"done", r.done},
          {"done_s", r.done_s},
          {"final_truth", pose_json(r.final_truth)},
          {"final_odometry", pose_json(r.final_odometry)},
          {"final_truth_distance_from_start_m", std::hypot(r.final_truth.x, r.final_truth.y)},
          {"final_odometry_distance_from_start_m", std::hypot(r.final_odometry.x, r.final_odometry.y)},
          {"rms_odometry_error_m", r.errors.rms_position_m},
          {"max_odometry_error_m", r.errors.max_position_m},
          {"final_odometry_error_m", r.errors.final_position_m},
          {"final_heading_error_rad", r.errors.final_heading_rad},
          {"lap_end_s", r.lap_end_s},
          {"lap_end_truth_distance_from_start_m", r.lap_end_truth_distance_m},
          {"collisions", r.collisions},
          {"watchdog_stops", r.watchdog_stops}};
}

CsvTable rtr_table(const RtrSeries& s) {
  CsvTable t({"t_s", "true_x_m", "true_y_m", "true_theta_rad", "odometry_x_m", "odometry_y_m", "odometry_theta_rad",
              "command_v_mps", "command_w_radps", "measured_v_mps", "measured_w_radps", "target"});
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    t.add({s.t_s[i], s.truth[i].x, s.truth[i].y, s.truth[i].theta, s.odometry[i].x, s.odometry[i].y,
           s.odometry[i].theta, s.command_v_mps[i], s.command_w_radps[i], s.measured_v_mps[i], s.measured_w_radps[i],
           static_cast<double>(s.target[i])});
  }
  return t;
}

// One line per lap of `r`: "  WHATlap N ends at T s, truth D m from the start".
std::string lap_lines(const char* what, const RtrRun& r) {
  std::string lines;
  for (std::size_t i = 0; i < r.lap_end_s.size(); ++i) {
    lines += format("  %slap %zu ends at %.1f s, truth %.3f m from the start\n", what, i + 1, r.lap_end_s[i],
                    r.lap_end_truth_distance_m[i]);
  }
  return lines;
}

std::string rtr_line(const char* what, const RtrRun& r) {
  return format(
      "  %s: %s at %.1f s; end: truth %.3f m from the start, odometry %.3f m; odometry "
      "vs truth RMS %.3f m, max %.3f m, final %.3f m and %.3f rad\n",
      what, r.done ? "done" : "NOT done", r.done_s, std::hypot(r.final_truth.x, r.final_truth.y),
      std::hypot(r.final_odometry.x, r.final_odometry.y), r.errors.rms_position_m, r.errors.max_position_m,
      r.errors.final_position_m, r.errors.final_heading_rad);
}

}  // namespace

ExperimentOutput odometry_rectangle_output(const RunSetup& setup) {
  const RectangleResult r = run_odometry_rectangle_experiment(setup);
  ExperimentOutput out;
  out.numbers = rtr_json(r.run);
  out.numbers["width_m"] = r.width_m;
  out.numbers["height_m"] = r.height_m;
  out.numbers["laps"] = r.laps;
  out.numbers["claim"] =
      "odometry tracks the truth on the rectangle: RTR on odometry closes it in odometry (< 2 cm) "
      "while the truth is off by the odometry's error";
  out.claims_hold = r.run.done && std::hypot(r.run.final_odometry.x, r.run.final_odometry.y) < 0.02;
  out.numbers["claim_holds"] = out.claims_hold;
  out.tables.emplace_back("", rtr_table(r.run.series));
  out.summary =
      format("%.2f m x %.2f m rectangle, %d laps, RTR on odometry (1 cm waypoints):\n", r.width_m, r.height_m, r.laps) +
      rtr_line("odometry", r.run);
  out.summary += lap_lines("", r.run);
  out.summary += format("claim: %s", out.claims_hold ? "holds" : "FAILS");
  return out;
}

ExperimentOutput rtr_square_output(const RunSetup& setup) {
  const SquareResult r = run_rtr_square_experiment(setup);
  ExperimentOutput out;
  out.numbers["side_m"] = r.side_m;
  out.numbers["laps"] = r.laps;
  out.numbers["duration_s"] = r.duration_s;
  out.numbers["on_odometry"] = rtr_json(r.on_odometry);
  out.numbers["on_true_pose"] = rtr_json(r.on_true_pose);
  out.numbers["claim"] =
      "RTR closes the square within 5 cm of its goal in the pose it follows; on odometry the "
      "true path drifts from the dead-reckoned one";
  const auto from_start = [](const Pose2& p) { return std::hypot(p.x, p.y); };
  out.claims_hold = r.on_odometry.done && r.on_true_pose.done && from_start(r.on_odometry.final_odometry) < 0.05 &&
                    from_start(r.on_true_pose.final_truth) < 0.05 &&
                    r.on_odometry.errors.final_position_m > from_start(r.on_true_pose.final_truth);
  out.numbers["claim_holds"] = out.claims_hold;
  out.tables.emplace_back("_odometry", rtr_table(r.on_odometry.series));
  out.tables.emplace_back("_true_pose", rtr_table(r.on_true_pose.series));
  out.summary = format("1 m square x %d, RTR (defaults):\n", r.laps) + rtr_line("on odometry ", r.on_odometry) +
                rtr_line("on TRUE_POSE", r.on_true_pose);
  out.summary += lap_lines("on odometry, ", r.on_odometry);
  out.summary += format("claim: %s", out.claims_hold ? "holds" : "FAILS");
  return out;
}

ExperimentOutput body_steps_output(const RunSetup& setup) {
  const BodyStepResult r = run_body_step_experiment(setup);
  ExperimentOutput out;
  out.numbers["hold_s"] = r.hold_s;
  out.numbers["claim"] =
      "every step with the report's gains reaches what the robot can do within 3%, except pi/8 "
      "rad/s (reported); the pi/8 step with the FF+PID gains does too";
  std::string summary = "robot-frame steps, held 3 s:\n";
  out.claims_hold = true;
  for (const BodyStepRun& run : r.runs) {
    const double error = (run.reached - run.expected) / run.expected;
    const bool exempt = run.turn && run.gains == "report" && run.command < 0.5;
    if (!exempt) out.claims_hold = out.claims_hold && std::abs(error) < 0.03;
    out.numbers["runs"][run.name] = {{"turn", run.turn},
                                     {"gains", run.gains},
                                     {"command", run.command},
                                     {"expected", run.expected},
                                     {"reached", run.reached},
                                     {"error", error},
                                     {"rise_time_s", run.rise_time_s},
                                     {"final_x_error_m", run.final_x_error_m},
                                     {"final_heading_error_rad", run.final_heading_error_rad}};
    summary += format(
        "  %-12s command %.3f %s: reached %.3f (%+.1f%% of the %.3f it can do), "
        "rise 10-90%% %.2f s; odometry - truth at the end: x %.4f m, heading %.4f "
        "rad%s\n",
        run.name.c_str(), run.command, run.turn ? "rad/s" : "m/s  ", run.reached, 100.0 * error, run.expected,
        run.rise_time_s, run.final_x_error_m, run.final_heading_error_rad,
        exempt ? " (report gains at +-0.03 m/s wheel speed: limit cycle)" : "");
    CsvTable t({"t_s", "command", "true_x_m", "odometry_x_m", "true_heading_rad", "odometry_heading_rad", "true_rate"});
    const BodyStepSeries& s = run.series;
    for (std::size_t i = 0; i < s.t_s.size(); ++i) {
      t.add({s.t_s[i], s.command[i], s.true_x_m[i], s.odometry_x_m[i], s.true_heading_rad[i], s.odometry_heading_rad[i],
             s.true_rate[i]});
    }
    out.tables.emplace_back("_" + run.name, t);
  }
  out.numbers["claim_holds"] = out.claims_hold;
  out.summary = summary + format("claim: %s", out.claims_hold ? "holds" : "FAILS");
  return out;
}

}  // namespace botlab::sim::experiments
