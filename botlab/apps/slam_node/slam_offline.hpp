#pragma once
// `slam --log`: runs the SLAM node over a log file as fast as it can be read.
// Output log (optional): every input event, in order and unchanged, except that input events on
// the node's output channels (SLAM_POSE, SLAM_MAP, SLAM_PARTICLES) are kept under the name
// CHANNEL_INPUT (e.g. the course staff's SLAM_POSE becomes SLAM_POSE_INPUT, so both can be
// compared in one file); the node's messages are written right after the input event that
// produced them, with that event's timestamp, so the file stays in time order.
// Results depend only on the log, the options and the seed: the same inputs give the same bytes.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "botlab/apps/slam_node/localization_status.hpp"
#include "botlab/apps/slam_node/pose_log_rms.hpp"
#include "botlab/apps/slam_node/slam_report.hpp"
#include "botlab/nodes/slam_node.hpp"

namespace botlab {

struct OfflineOptions {
  std::string log_path;
  std::string out_log;  // empty: none
  std::string map_out;  // .map of the final map; empty: none
  std::string png;      // map + trajectories; empty: none
  // CSV `utime,x_m,y_m,theta_rad` of the final trajectory: the back end's optimised poses when
  // it engaged (full SLAM on sparse scans), else the online poses; empty: none.
  std::string trajectory_out;
  std::string report;       // JSON report; empty: none
  std::string compare_map;  // .map the final map is compared with (as is, and aligned); empty: none
  // With a truth channel: the final map's agreement with the map drawn from the truth's poses
  // (evaluation/truth_map.hpp), in the report as accuracy.map_agreement_with_truth_map.
  bool truth_map_agreement = true;
  std::string truth_channel = channels::kTruePose;
  evaluation::TrajectoryAlignment truth_alignment = evaluation::TrajectoryAlignment::kNone;
  std::string input_suffix = "_INPUT";
  bool progress = true;  // a progress line on stderr
  int png_pixels_per_cell = 3;
};

struct OfflineResult {
  std::vector<evaluation::LoggedPose> poses;       // ours; log_us is the timestamp they were written with
  std::vector<ConfidenceEvent> confidence_events;  // localization only (also printed on stdout)
  OfflineReport report;                            // --report writes to_json(report)
};

// Which channels a mode needs, and why; throws InputError naming the log, the missing channel
// and what the mode needs it for, before any processing.
void check_required_channels(const std::string& log_path, const LoggedPoses& inventory, slam::SlamMode mode,
                             const SlamChannels& channels);

// Runs the node over the log (replay, progress line), then writes the requested outputs (map,
// trajectory, picture) and the report, in that order. Log damage is reported on stderr
// as it is met, and processing continues. In localization only, a line on stdout each time the
// filter becomes confident or loses confidence (localization_status.hpp); the report's
// "localization_confidence" holds them, and with a truth channel the errors of the estimates
// from the first confident scan on ("accuracy_after_confident", truth as logged).
OfflineResult run_offline(const OfflineOptions& options, const SlamNodeOptions& node_options,
                          const slam::SlamOptions& slam_options, std::optional<OccupancyGrid> prior_map);

}  // namespace botlab
