#pragma once
// `botlab-log export`: one channel of a log as CSV, one row per message (one per ray for lidar,
// per waypoint for robot_path_t, per particle for particles_t; a path or particle set with no
// elements gets one row with the element columns empty).
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "botlab/messages/log_file.hpp"

namespace botlab {

struct CsvExportResult {
  std::string type;  // type of the exported channel
  uint64_t rows = 0;
  uint64_t messages = 0;
  uint64_t skipped = 0;  // events that did not decode as the channel's type
  std::vector<LogProblem> problems;
};

// Types export supports (poses, odometry, encoders, IMU, motor commands, lidar, timesync, paths,
// particles).
std::vector<std::string> exportable_types();

// Writes `channel` of the log to `out`. Throws InputError when the channel is absent or its
// type cannot be exported (the message lists what can).
CsvExportResult export_channel_csv(const std::string& log_path, const std::string& channel, std::ostream& out);

}  // namespace botlab
