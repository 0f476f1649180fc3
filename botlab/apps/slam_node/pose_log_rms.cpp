#include "botlab/apps/slam_node/pose_log_rms.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "botlab/common/input_error.hpp"
#include "botlab/evaluation/trajectory_metrics.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"

namespace botlab {

LoggedPoses read_logged_poses(const std::string& log_path, const std::set<std::string>& channels,
                              const std::string& lidar_channel) {
  LoggedPoses out;
  evaluation::ClockOffsetCollector lidar_offsets;
  LogReader reader(log_path);
  while (auto event = reader.next()) {
    ++out.event_counts[event->channel];
    if (event->channel == lidar_channel) {
      if (const auto utime = read_message_utime(event->data)) lidar_offsets.add(event->timestamp_us, *utime);
      continue;
    }
    if (!channels.count(event->channel)) continue;
    // pose_xyt_t and odometry_t share one definition, hence one fingerprint: one decoder reads both.
    const auto msg = decode_message<lcmtypes::pose_xyt_t>(event->data);
    if (!msg) {
      ++out.undecodable;
      continue;
    }
    out.channels[event->channel].push_back({event->timestamp_us, msg->utime, {msg->x, msg->y, msg->theta}});
  }
  out.lidar_offset_us = lidar_offsets.median_us();
  out.problems = reader.problems();
  return out;
}

namespace {

nlohmann::json lag_json(const evaluation::LagFit& f) {
  return {{"lag_s", f.lag_s}, {"rms_rate_error_radps", f.rms_rate_error_radps}, {"grid_points", f.grid_points}};
}

nlohmann::json statistics_json(const evaluation::ErrorStatistics& s) {
  return {{"mean", s.mean}, {"rms", s.rms}, {"max", s.max}};
}

std::string not_enough_rpe(const evaluation::RelativePoseError& r) {
  return std::to_string(r.poses) + " compared estimates; d = " + std::to_string(r.step) + " needs at least " +
         std::to_string(r.step + 1);
}

std::string not_enough_ate(const evaluation::AbsoluteTrajectoryError& a) {
  return std::to_string(a.poses) + " compared estimates; the alignment needs at least " +
         std::to_string(evaluation::AbsoluteTrajectoryError::kMinPoses);
}

nlohmann::json to_json(const evaluation::RelativePoseError& r) {
  nlohmann::json j = {{"d", r.step}, {"poses", r.poses}, {"pairs", r.pairs}};
  if (!r.enough_poses()) {
    j["not_enough_poses"] = not_enough_rpe(r);
    return j;
  }
  j["mean_span_s"] = r.mean_span_s;
  j["translation_m"] = statistics_json(r.translation_m);
  j["rotation_rad"] = statistics_json(r.rotation_rad);
  return j;
}

nlohmann::json to_json(const evaluation::AbsoluteTrajectoryError& a) {
  nlohmann::json j = {{"poses", a.poses}};
  if (!a.enough_poses()) {
    j["not_enough_poses"] = not_enough_ate(a);
    return j;
  }
  j["position_m"] = statistics_json(a.position_m);
  j["alignment"] = {a.truth_to_estimate.x, a.truth_to_estimate.y, a.truth_to_estimate.theta};
  return j;
}

double degrees(double rad) { return rad * 180.0 / kPi; }

}  // namespace

nlohmann::json to_json(const evaluation::TrajectoryErrors& e) {
  const evaluation::TrajectoryMetrics m = evaluation::trajectory_metrics(e.residuals);
  nlohmann::json rpe = nlohmann::json::array();
  for (const evaluation::RelativePoseError& r : m.relative) rpe.push_back(to_json(r));
  return {{"compared", e.compared},
          {"skipped", e.skipped},
          {"rms_x_m", e.rms_x_m},
          {"rms_y_m", e.rms_y_m},
          {"rms_distance_m", e.rms_distance_m},
          {"rms_heading_rad", e.rms_heading_rad},
          {"max_distance_m", e.max_distance_m},
          {"final_estimate", {e.final_estimate.pose.x, e.final_estimate.pose.y, e.final_estimate.pose.theta}},
          {"final_truth", {e.final_truth.x, e.final_truth.y, e.final_truth.theta}},
          {"final_distance_m", e.final_distance_m},
          {"final_heading_rad", e.final_heading_rad},
          {"relative_pose_error", rpe},
          {"absolute_trajectory_error_best_fit", to_json(m.absolute)}};
}

nlohmann::json to_json(const evaluation::TruthReference& r) {
  nlohmann::json j = {{"samples", r.truth.size()}, {"own_clock_offset_s", us_to_seconds(r.own_offset_us)}};
  if (r.lidar_offset_us) j["lidar_clock_offset_s"] = us_to_seconds(*r.lidar_offset_us);
  if (r.lag) j["constant_lag"] = lag_json(*r.lag);
  if (!r.windowed_lags.empty()) {
    double lo = r.windowed_lags.front().fit.lag_s, hi = lo;
    for (const evaluation::WindowedLag& w : r.windowed_lags) {
      lo = std::min(lo, w.fit.lag_s);
      hi = std::max(hi, w.fit.lag_s);
    }
    j["windowed_lag"] = {{"windows", r.windowed_lags.size()},
                         {"window_s", evaluation::kWindowedLagWindowS},
                         {"min_lag_s", lo},
                         {"max_lag_s", hi}};
  }
  if (r.retimed) {
    j["retimed"] = {{"knots", r.retimed->knots},
                    {"mean_period_s", r.retimed->mean_period_s},
                    {"rms_rate_error_radps", r.retimed->rms_rate_error_radps},
                    {"constant_lag_rms_rate_error_radps", r.retimed->initial_rms_rate_error_radps}};
  }
  if (r.tracked_point) j["tracked_point_m"] = {r.tracked_point->x, r.tracked_point->y};
  return j;
}

std::string format_errors(const std::string& label, const evaluation::TrajectoryErrors& e) {
  char line[400];
  std::snprintf(line, sizeof line,
                "%-24s n=%-4zu skipped %-4zu rms x %.4f  y %.4f  dist %.4f m  heading %.4f rad  max %.3f m  "
                "final (%.3f, %.3f, %.3f) vs (%.3f, %.3f, %.3f): %.3f m\n",
                label.c_str(), e.compared, e.skipped, e.rms_x_m, e.rms_y_m, e.rms_distance_m, e.rms_heading_rad,
                e.max_distance_m, e.final_estimate.pose.x, e.final_estimate.pose.y, e.final_estimate.pose.theta,
                e.final_truth.x, e.final_truth.y, e.final_truth.theta, e.final_distance_m);
  std::string text = line;
  const evaluation::TrajectoryMetrics m = evaluation::trajectory_metrics(e.residuals);
  for (const evaluation::RelativePoseError& r : m.relative) {
    if (r.enough_poses()) {
      std::snprintf(line, sizeof line,
                    "    RPE d=%-3zu %5zu pairs, %.2f s apart: translation mean %.4f rms %.4f max %.4f m, "
                    "rotation mean %.3f rms %.3f max %.3f deg\n",
                    r.step, r.pairs, r.mean_span_s, r.translation_m.mean, r.translation_m.rms, r.translation_m.max,
                    degrees(r.rotation_rad.mean), degrees(r.rotation_rad.rms), degrees(r.rotation_rad.max));
    } else {
      std::snprintf(line, sizeof line, "    RPE d=%-3zu not enough poses (%s)\n", r.step, not_enough_rpe(r).c_str());
    }
    text += line;
  }
  const evaluation::AbsoluteTrajectoryError& a = m.absolute;
  if (a.enough_poses()) {
    std::snprintf(line, sizeof line, "    ATE best fit %5zu poses: position mean %.4f rms %.4f max %.4f m\n", a.poses,
                  a.position_m.mean, a.position_m.rms, a.position_m.max);
  } else {
    std::snprintf(line, sizeof line, "    ATE best fit not enough poses (%s)\n", not_enough_ate(a).c_str());
  }
  return text + line;
}

namespace {

void write_residuals_csv(const evaluation::TrajectoryErrors& e, const std::string& path) {
  std::ofstream out(path);
  out << "utime,x,y,theta,truth_x,truth_y,truth_theta,error_m,heading_error_rad\n";
  char line[300];
  for (const evaluation::PoseResidual& r : e.residuals) {
    std::snprintf(line, sizeof line, "%lld,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n", static_cast<long long>(r.utime),
                  r.estimate.x, r.estimate.y, r.estimate.theta, r.truth.x, r.truth.y, r.truth.theta,
                  distance(r.estimate, r.truth), angle_diff(r.estimate.theta, r.truth.theta));
    out << line;
  }
  if (!out.flush()) throw std::runtime_error(path + ": cannot write");
}

}  // namespace

CLI::App* add_rms_subcommand(CLI::App& app, RmsCommand& c) {
  auto* sub = app.add_subcommand("rms", "RMS error of a pose channel against a truth channel, on one clock");
  sub->add_option("log", c.log_path, "LCM log file")->required()->check(CLI::ExistingFile);
  sub->add_option("--channel", c.channel, "Pose channel to evaluate")->capture_default_str();
  sub->add_option("--truth", c.truth, "Ground-truth pose channel")->capture_default_str();
  sub->add_option("--odometry", c.odometry, "Odometry channel (robot clock) the truth's timing is fitted against")
      ->capture_default_str();
  sub->add_option("--clock", c.clock,
                  "log-time: event timestamps; lidar-offset: utime + LIDAR median offset; lag-corrected: robot clock, "
                  "truth moved by a constant lag fitted on heading rates; retimed: robot clock, truth re-timed by "
                  "frame index; all")
      ->check(CLI::IsMember({"all", "log-time", "lidar-offset", "lag-corrected", "retimed"}))
      ->capture_default_str();
  sub->add_option("--align", c.align,
                  "first-pose: move the truth so its first pose matches (truth in its own frame); best-fit: by the "
                  "rigid motion that best fits the positions (absolute trajectory error)")
      ->check(CLI::IsMember({"none", "first-pose", "best-fit"}))
      ->capture_default_str();
  sub->add_option("--truth-point", c.truth_point,
                  "auto: find the truth's tracked point from the odometry's turns in place and move the truth to the "
                  "rotation centre (aligned at the first pose)")
      ->check(CLI::IsMember({"none", "auto"}))
      ->capture_default_str();
  sub->add_option("--max-truth-gap", c.max_truth_gap_s,
                  "Interpolate the truth over gaps up to this [s]; estimates inside longer gaps are skipped")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option(
      "--errors-csv", c.errors_csv,
      "Write every compared estimate (utime on the clock, estimate, truth, errors) as CSV; needs one --clock");
  sub->add_flag("--json", c.json, "Print JSON");
  return sub;
}

void run_rms_command(const RmsCommand& c, std::ostream& out, std::ostream& err) {
  LoggedPoses logged = read_logged_poses(c.log_path, {c.channel, c.truth, c.odometry});
  for (const LogProblem& p : logged.problems) err << "warning: " << describe(p) << "\n";
  for (const std::string& name : {c.channel, c.truth}) {
    if (!logged.channels.count(name)) {
      throw InputError(c.log_path, 0, "no pose_xyt_t/odometry_t messages on channel '" + name + "'");
    }
  }
  const auto odometry = logged.channels.find(c.odometry);
  const evaluation::TruthReference reference = evaluation::prepare_truth(
      logged.channels.at(c.truth), odometry == logged.channels.end() ? nullptr : &odometry->second,
      logged.lidar_offset_us);
  evaluation::CompareSettings settings;
  settings.alignment = evaluation::alignment_named(c.align);
  settings.at_rotation_centre = c.truth_point == "auto";
  settings.max_truth_gap_s = c.max_truth_gap_s;
  if (settings.at_rotation_centre && !reference.tracked_point) {
    throw InputError(c.log_path, 0, "--truth-point auto needs " + c.odometry + " with turns in place");
  }
  if (!c.errors_csv.empty() && c.clock == "all") throw InputError(c.log_path, 0, "--errors-csv needs one --clock");
  nlohmann::json j = {{"log", c.log_path},
                      {"channel", c.channel},
                      {"truth", c.truth},
                      {"truth_reference", to_json(reference)},
                      {"max_truth_gap_s", c.max_truth_gap_s},
                      {"at_rotation_centre", settings.at_rotation_centre}};
  j["alignment"] = evaluation::alignment_name(settings);
  if (!c.json) {
    char line[300];
    std::snprintf(
        line, sizeof line, "truth: %zu samples; constant lag %s; retimed rate error %s\n", reference.truth.size(),
        reference.lag ? (std::to_string(reference.lag->lag_s) + " s").c_str() : "none",
        reference.retimed ? (std::to_string(reference.retimed->rms_rate_error_radps) + " rad/s").c_str() : "none");
    out << line;
    if (settings.at_rotation_centre) {
      std::snprintf(line, sizeof line,
                    "truth tracked point (%.4f, %.4f) m in the robot frame, aligned at the first pose\n",
                    reference.tracked_point->x, reference.tracked_point->y);
      out << line;
    }
  }
  for (evaluation::PoseClock clock : evaluation::kPoseClocks) {
    if (c.clock != "all" && c.clock != evaluation::clock_name(clock)) continue;
    if (!evaluation::has_clock(reference, clock)) {
      if (c.clock != "all")
        throw InputError(c.log_path, 0, std::string("no ") + evaluation::clock_name(clock) + " clock in this log");
      continue;
    }
    settings.clock = clock;
    const evaluation::TrajectoryErrors e = evaluation::pose_errors(logged.channels.at(c.channel), reference, settings);
    if (!c.errors_csv.empty()) write_residuals_csv(e, c.errors_csv);
    if (c.json) {
      j[evaluation::clock_name(clock)] = to_json(e);
    } else {
      out << format_errors(c.channel + " " + evaluation::clock_name(clock), e);
    }
  }
  if (c.json) out << j.dump(2) << "\n";
}

}  // namespace botlab
