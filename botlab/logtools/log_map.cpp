#include "botlab/logtools/log_map.hpp"

#include "botlab/common/input_error.hpp"
#include "botlab/messages/conversions.hpp"
#include "botlab/messages/message_types.hpp"

namespace botlab {

LoggedMap extract_map(const std::string& log_path, const std::string& channel, std::optional<double> at_seconds) {
  LogReader reader(log_path);
  std::optional<LoggedMap> chosen;
  uint64_t seen = 0, considered = 0, rejected = 0;  // on the channel; of them, up to --at; unusable
  std::optional<TimestampUs> start_us;
  std::string last_error;
  while (auto event = reader.next()) {
    if (!start_us) start_us = event->timestamp_us;
    if (event->channel != channel) continue;
    ++seen;
    const double t = us_to_seconds(event->timestamp_us - *start_us);
    if (at_seconds && t > *at_seconds) continue;  // counted, not chosen
    ++considered;
    const auto msg = decode_message<lcmtypes::occupancy_grid_t>(event->data);
    std::optional<OccupancyGrid> grid;
    if (msg) {
      grid = grid_from_message(*msg, &last_error);
    } else {
      last_error = "event at byte " + std::to_string(event->file_offset) + " does not decode as occupancy_grid_t";
    }
    if (!grid) {
      ++rejected;
      continue;
    }
    chosen = LoggedMap{std::move(*grid), event->timestamp_us, msg->utime, t, seen, 0, 0, {}};
  }
  if (!chosen) {
    std::string why = considered == 0 ? "no maps on channel '" + channel + "'"
                                      : "no usable map on channel '" + channel + "' (" + last_error + ")";
    if (at_seconds) why += " at or before " + std::to_string(*at_seconds) + " s";
    throw InputError(log_path, 0, why);
  }
  chosen->maps_on_channel = seen;
  chosen->maps_rejected = rejected;
  chosen->problems = reader.problems();
  return std::move(*chosen);
}

}  // namespace botlab
