#include "botlab/logtools/carmen/carmen_import.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "botlab/messages/channels.hpp"
#include "botlab/messages/log_file.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"

namespace botlab::carmen {

namespace {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

nlohmann::json pose_json(const Pose2& p) { return {{"x", p.x}, {"y", p.y}, {"theta", p.theta}}; }

// A pose message (pose_xyt_t or odometry_t: utime, x, y, theta) on `channel` at the pose's time.
template <class Message>
void write_pose(LogWriter& writer, const char* channel, const StampedPose2& p, CarmenImportResult& result) {
  Message msg;
  msg.utime = p.utime;
  msg.x = static_cast<float>(p.pose.x);
  msg.y = static_cast<float>(p.pose.y);
  msg.theta = static_cast<float>(p.pose.theta);
  writer.write_message(p.utime, channel, msg);
  ++result.events_by_channel[channel];
}

}  // namespace

void write_converted_log(const ConvertedLog& converted, const std::string& out_path, CarmenImportResult& result) {
  try {
    LogWriter writer(out_path);
    std::size_t t = 0, o = 0, l = 0;
    const auto& truth = converted.true_poses;
    const auto& odom = converted.odometry;
    const auto& scans = converted.scans;
    constexpr TimestampUs kNever = INT64_MAX;
    while (t < truth.size() || o < odom.size() || l < scans.size()) {
      const TimestampUs tt = t < truth.size() ? truth[t].utime : kNever;
      const TimestampUs to = o < odom.size() ? odom[o].utime : kNever;
      const TimestampUs tl = l < scans.size() ? scans[l].utime : kNever;
      if (tt <= to && tt <= tl) {
        write_pose<lcmtypes::pose_xyt_t>(writer, channels::kTruePose, truth[t++], result);
      } else if (to <= tl) {
        write_pose<lcmtypes::odometry_t>(writer, channels::kOdometry, odom[o++], result);
      } else {
        const OutputScan& s = scans[l];
        lcmtypes::lidar_t msg;
        msg.utime = tl;
        msg.num_ranges = static_cast<int32_t>(s.ranges_m.size());
        msg.ranges = s.ranges_m;
        msg.thetas = s.thetas_rad;
        msg.times.assign(s.ranges_m.size(), tl);
        msg.intensities.assign(s.ranges_m.size(), 0.0f);
        writer.write_message(tl, channels::kLidar, msg);
        ++result.events_by_channel[channels::kLidar];
        ++l;
      }
      ++result.events;
    }
    writer.flush();
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(out_path, ignored);
    throw;
  }
  result.output = out_path;
  result.output_bytes = std::filesystem::file_size(out_path);
}

CarmenImportResult import_carmen_log(const std::string& in_path, const std::string& out_path,
                                     const CarmenImportOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  options.check();
  CarmenImportResult result;
  const CarmenLog log = read_carmen_log(in_path);
  const ConvertedLog converted = convert_carmen_log(log, options);
  result.summary = converted.summary;
  write_converted_log(converted, out_path, result);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

nlohmann::json to_json(const CarmenImportResult& r) {
  const ImportSummary& s = r.summary;
  nlohmann::json timing = nlohmann::json::array();
  for (const auto& st : s.timing) {
    timing.push_back({{"stream", st.stream},
                      {"records", st.records},
                      {"repaired", st.repair.repaired()},
                      {"repeated", st.repair.repeated},
                      {"backwards", st.repair.backwards},
                      {"groups_spread", st.repair.groups},
                      {"moved", st.repair.moved},
                      {"rounding_bumps", st.repair.rounding_bumps},
                      {"max_shift_s", st.repair.max_shift_s},
                      {"extrapolated_last_group", st.repair.extrapolated_last_group},
                      {"extrapolation_step_s", st.repair.extrapolation_step_s}});
  }
  nlohmann::json beams = nlohmann::json::object();
  for (const auto& [n, count] : s.beams) beams[std::to_string(n)] = count;
  return {
      {"input", s.input},
      {"output", r.output},
      {"output_bytes", r.output_bytes},
      {"events", r.events},
      {"events_by_channel", r.events_by_channel},
      {"wall_s", r.wall_s},
      {"lines", s.lines},
      {"comment_lines", s.comment_lines},
      {"blank_lines", s.blank_lines},
      {"truncated_input", s.truncated},
      {"not_converted", s.not_converted},
      {"skipped_lines_by_reason", s.skipped_by_reason},
      {"problem_count", s.problem_count},
      {"problems", s.problems},
      {"laser_message", s.laser_message},
      {"scans_in_file", s.scans_in_file},
      {"scans", s.scans},
      {"beams_per_scan", beams},
      {"rays", s.rays},
      {"max_reading_m", s.max_reading_m},
      {"no_return_rule", s.no_return_rule},
      {"no_return_threshold_m",
       std::isfinite(s.no_return_threshold_m) ? nlohmann::json(s.no_return_threshold_m) : nlohmann::json(nullptr)},
      {"no_return_rays", s.no_return_rays},
      {"invalid_rays", s.invalid_rays},
      {"zero_rays", s.zero_rays},
      {"scans_without_returns", s.scans_without_returns},
      {"pose_reference", s.pose_reference},
      {"laser_pose_is_robot_pose", s.laser_pose_is_robot_pose},
      {"laser_offset",
       {{"max_m", s.laser_offset_max_m},
        {"max_rad", s.laser_offset_max_rad},
        {"median", pose_json(s.laser_offset_median)}}},
      {"odometry_source", s.odometry_source},
      {"odometry_reason", s.odometry_reason},
      {"odometry_noise",
       {{"trans_std_per_m", s.noise.trans_std_per_m},
        {"rot_std_per_rad", s.noise.rot_std_per_rad},
        {"rot_std_per_m", s.noise.rot_std_per_m},
        {"trans_std_per_rad", s.noise.trans_std_per_rad},
        {"min_trans_for_heading_m", s.noise.min_trans_for_heading_m},
        {"seed", s.seed}}},
      {"odometry_poses", s.odometry_poses},
      {"true_poses", s.true_poses},
      {"true_pose_source", s.true_pose_source},
      {"first_pose", pose_json(s.first_pose)},
      {"clock", s.clock},
      {"timestamps", timing},
      {"span_s", s.span_s},
      {"median_scan_period_s", s.median_scan_period_s},
  };
}

std::string format_import_warnings(const ImportSummary& s, std::size_t max_problems) {
  std::ostringstream out;
  const std::size_t shown = std::min(max_problems, s.problems.size());
  for (std::size_t i = 0; i < shown; ++i) out << "warning: " << s.problems[i] << "\n";
  if (s.problems.size() > shown) {
    out << "warning: ... " << (s.problem_count - shown) << " more problems (all of them with --json)\n";
  }
  return out.str();
}

std::string format_import_summary(const CarmenImportResult& r) {
  const ImportSummary& s = r.summary;
  std::ostringstream out;
  out << "imported " << s.input << " -> " << r.output << " (" << r.output_bytes << " bytes, " << r.events << " events, "
      << fixed(r.wall_s, 2) << " s)\n";
  out << "  scans:      " << s.scans << " " << s.laser_message << " of " << s.scans_in_file << " in the file; beams";
  for (const auto& [n, count] : s.beams) out << " " << n << " (" << count << " scans)";
  out << "\n";
  out << "  rays:       " << s.rays << ", no return (written as 0): " << s.no_return_rays << " at or beyond "
      << (std::isfinite(s.no_return_threshold_m) ? fixed(s.no_return_threshold_m, 2) + " m"
                                                 : std::string("no threshold"))
      << " [" << s.no_return_rule << "], " << s.invalid_rays << " unusable, " << s.zero_rays
      << " logged as 0; largest reading " << fixed(s.max_reading_m, 2)
      << " m; scans with no return at all: " << s.scans_without_returns << "\n";
  out << "  TRUE_POSE:  " << s.true_poses << " (" << s.true_pose_source << ")\n";
  out << "  ODOMETRY:   " << s.odometry_poses << " " << s.odometry_source << " (" << s.odometry_reason << ")";
  if (s.odometry_source == "synthesized") {
    out << "; noise: trans " << s.noise.trans_std_per_m << " m/m, rot " << s.noise.rot_std_per_rad << " rad/rad";
    if (s.noise.rot_std_per_m > 0 || s.noise.trans_std_per_rad > 0) {
      out << ", rot per m " << s.noise.rot_std_per_m << ", trans per rad " << s.noise.trans_std_per_rad;
    }
    out << ", seed " << s.seed;
  }
  out << "\n";
  out << "  poses:      of the " << s.pose_reference << "; laser pose = robot pose in " << s.laser_pose_is_robot_pose
      << " of " << s.scans << " scans, apart by at most " << fixed(s.laser_offset_max_m, 4) << " m, "
      << fixed(s.laser_offset_max_rad, 4) << " rad";
  if (s.pose_reference == "robot" && (s.laser_offset_max_m > 0 || s.laser_offset_max_rad > 0)) {
    out << " (slam --lidar-pose " << s.laser_offset_median.x << " " << s.laser_offset_median.y << " "
        << s.laser_offset_median.theta << ")";
  }
  out << "\n";
  out << "  first pose: " << s.first_pose.x << " " << s.first_pose.y << " " << s.first_pose.theta
      << " (slam --initial-pose with these puts SLAM's map in TRUE_POSE's frame)\n";
  for (const auto& st : s.timing) {
    out << "  times (" << s.clock << ", " << st.stream << "): " << st.repair.repaired() << " of " << st.records
        << " repaired (" << st.repair.repeated << " repeated, " << st.repair.backwards << " backwards; "
        << st.repair.groups << " groups spread, " << st.repair.moved << " moved, max shift "
        << fixed(st.repair.max_shift_s, 3) << " s";
    if (st.repair.extrapolated_last_group)
      out << ", last group at the median step " << fixed(st.repair.extrapolation_step_s, 3) << " s";
    out << ")\n";
  }
  out << "  span:       " << fixed(s.span_s, 3) << " s, median scan period " << fixed(s.median_scan_period_s, 3)
      << " s\n";
  out << "  lines:      " << s.lines << " (" << s.comment_lines << " comments, " << s.blank_lines << " blank)";
  if (!s.not_converted.empty()) {
    out << "; not converted:";
    for (const auto& [type, n] : s.not_converted) out << " " << type << " " << n;
  }
  out << "\n";
  out << "  skipped:    ";
  if (s.skipped_by_reason.empty()) out << "none";
  bool first = true;
  for (const auto& [reason, n] : s.skipped_by_reason) {
    out << (first ? "" : ", ") << n << " " << reason;
    first = false;
  }
  if (s.truncated) out << " (the compressed input is truncated)";
  out << "\n";
  return out.str();
}

}  // namespace botlab::carmen
