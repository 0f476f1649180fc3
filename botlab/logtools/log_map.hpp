#pragma once
// `botlab-log map`: the occupancy grid a log published on a channel, last or at a given time.
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/messages/log_file.hpp"

namespace botlab {

struct LoggedMap {
  OccupancyGrid grid;
  TimestampUs log_timestamp_us = 0;
  TimestampUs utime = 0;
  double seconds_from_start = 0.0;  // log timestamp relative to the log's first event
  uint64_t index = 0;               // the chosen map's place among the channel's maps, from 1
  uint64_t maps_on_channel = 0;     // every map on the channel in the log (also after --at)
  uint64_t maps_rejected = 0;       // of those up to the chosen time, maps that did not decode or were inconsistent
  std::vector<LogProblem> problems;
};

// The last map on `channel` whose log timestamp is at most `at_seconds` after the log's first
// event (no limit when absent). Throws InputError when there is none.
LoggedMap extract_map(const std::string& log_path, const std::string& channel, std::optional<double> at_seconds);

}  // namespace botlab
