#pragma once
// The report of `slam --log` (slam_offline.hpp) as plain values, and its JSON (`--report`):
// what was read and processed, what the filter, matcher and back end did, what was published,
// the update times, and, with a truth channel, the errors of our trajectories on every clock
// (pose_log_rms.hpp) and the final map's agreement with the map drawn from the truth.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "botlab/apps/slam_node/localization_status.hpp"
#include "botlab/evaluation/map_agreement.hpp"
#include "botlab/evaluation/pose_clocks.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/nodes/slam_node.hpp"

namespace botlab {

// Errors of trajectories against the truth: clock name -> trajectory name -> errors.
using ErrorsByClock = std::map<std::string, std::map<std::string, evaluation::TrajectoryErrors>>;

struct AccuracyReport {
  std::string truth;      // the truth channel
  std::string alignment;  // the alignment applied (alignment_name)
  ErrorsByClock errors;
  std::optional<Point2> truth_tracked_point_m;  // the truth moved from this point to the rotation centre
};

// The final map against the map drawn from the truth poses (evaluation/truth_map.hpp).
struct TruthMapReport {
  std::string truth, clock, registration;
  std::optional<std::string> not_computed;  // why there is no agreement; the rest is then unset
  evaluation::MapAgreement agreement;
  std::size_t scans_drawn = 0;
  Pose2 truth_to_estimate;
  double time_s = 0.0;
};

// Localization only: our estimates from the first confident scan on, truth as logged.
struct AfterConfidentReport {
  uint64_t from_scan = 0;  // 1-based
  std::string alignment;
  std::map<std::string, evaluation::TrajectoryErrors> errors;  // by clock name
};

struct CompareMapReport {
  std::string map;
  evaluation::AlignedAgreement agreement;
};

struct PublishedCount {
  uint64_t messages = 0;
  uint64_t bytes = 0;
};

struct GyroReport {
  std::string channel;
  slam::GyroOdometryCounters counters;
  double bias_radps = 0.0;
};

struct LoopClosureReport {
  bool enabled = false;
  slam::LoopClosureCounters counters;
  double final_optimization_s = 0.0;  // processing time of the final optimisation (measured)
};

struct RayTimingReport {
  slam::RayTimingOptions::Mode mode = slam::RayTimingOptions::Mode::kAuto;
  std::optional<TimestampUs> steady_scan_period_us;
  TimestampUs median_scan_gap_us = 0;
};

struct MapScheduleReport {
  double map_period_s = 0.0, map_bytes_per_s = 0.0, final_map_interval_s = 0.0;
};

struct OfflineReport {
  std::string log;
  slam::SlamMode mode = slam::SlamMode::kFullSlam;
  uint64_t seed = 0;
  int num_particles = 0;
  slam::SlamCounters core;
  SlamNodeCounters node;
  slam::PoseHistoryCounters odometry;
  std::optional<GyroReport> gyro;                            // when the gyro was used
  std::optional<slam::PoseHistoryCounters> reference_poses;  // mapping only
  std::string reference_channel;
  bool scan_matching_enabled = false;
  std::optional<LoopClosureReport> loop_closure;  // full SLAM's back end
  int final_map_width = 0, final_map_height = 0;
  std::map<std::string, PublishedCount> published;  // by channel
  std::optional<MapScheduleReport> map_schedule;    // when there is a map
  RayTimingReport ray_timing;
  std::optional<ConfidenceTracker> confidence;  // localization only
  std::vector<double> update_time_ms;           // per processed scan
  double wall_time_s = 0.0;
  std::vector<LogProblem> log_problems;
  std::optional<TimestampUs> lidar_clock_offset_us;
  // With a truth channel and estimates:
  std::optional<evaluation::TruthReference> truth_reference;
  std::optional<AccuracyReport> accuracy;
  std::optional<TruthMapReport> truth_map;                    // in the JSON under accuracy
  std::optional<AfterConfidentReport> after_confident;        // in the JSON under localization_confidence
  std::optional<AccuracyReport> accuracy_at_rotation_centre;  // first-pose aligned
  std::optional<AccuracyReport> accuracy_at_rotation_centre_best_fit;
  std::optional<CompareMapReport> compare_map;
  std::optional<double> drift_from_first_pose_m;
  std::optional<Pose2> final_pose;
};

nlohmann::json to_json(const OfflineReport& report);

}  // namespace botlab
