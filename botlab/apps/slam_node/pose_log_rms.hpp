#pragma once
// `botlab-log rms` and the JSON of the `slam --log` report's accuracy: reading pose channels from
// a log and printing their errors against a truth channel. What the clocks are and how estimate
// and truth are put on one of them is botlab/evaluation/pose_clocks.hpp.
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json_fwd.hpp>

#include "botlab/evaluation/pose_clocks.hpp"
#include "botlab/messages/log_file.hpp"

namespace botlab {

struct LoggedPoses {
  std::map<std::string, std::vector<evaluation::LoggedPose>>
      channels;                                  // pose_xyt_t / odometry_t channels read, in log order
  std::map<std::string, uint64_t> event_counts;  // every channel of the log
  std::optional<TimestampUs> lidar_offset_us;    // median over the LIDAR channel
  std::vector<LogProblem> problems;
  uint64_t undecodable = 0;
};

// Reads the named pose channels (pose_xyt_t or odometry_t) of a log and the LIDAR clock offset.
LoggedPoses read_logged_poses(const std::string& log_path, const std::set<std::string>& channels,
                              const std::string& lidar_channel = "LIDAR");

nlohmann::json to_json(const evaluation::TrajectoryErrors& errors);
nlohmann::json to_json(const evaluation::TruthReference& reference);  // offsets, lag fits, retiming, tracked point
std::string format_errors(const std::string& label, const evaluation::TrajectoryErrors& errors);

// `botlab-log rms LOG --channel C [--truth T] [--clock all|log-time|lidar-offset|lag-corrected|
// retimed] [--align none|first-pose|best-fit] [--truth-point none|auto] [--max-truth-gap S] [--json]`.
struct RmsCommand {
  std::string log_path;
  std::string channel = "SLAM_POSE";
  std::string truth = "TRUE_POSE";
  std::string odometry = "ODOMETRY";
  std::string clock = "all";
  std::string align = "none";
  std::string truth_point = "none";  // none | auto (from the odometry's turns in place)
  double max_truth_gap_s = evaluation::TrajectoryCompareOptions{}.max_truth_gap_s;
  std::string errors_csv;  // per-estimate errors of one clock; empty: none
  bool json = false;
};
// Declares the subcommand on `app`, bound to `command`.
CLI::App* add_rms_subcommand(CLI::App& app, RmsCommand& command);
// Runs it: the errors on `out`, log damage on `err`. Throws InputError when a channel is missing.
void run_rms_command(const RmsCommand& command, std::ostream& out, std::ostream& err);

}  // namespace botlab
