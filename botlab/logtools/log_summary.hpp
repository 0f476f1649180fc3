#pragma once
// What a log holds, per channel: `botlab-log info`.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "botlab/common/time.hpp"
#include "botlab/messages/log_file.hpp"

namespace botlab {

struct ChannelSummary {
  std::string channel;
  uint64_t fingerprint = 0;
  std::string type;  // type name, or "unknown 0x..." when no known type has the fingerprint
  bool type_known = false;
  uint64_t count = 0;
  uint64_t bytes = 0;
  uint64_t decode_failures = 0;  // events of a known type whose bytes did not decode
  TimestampUs first_us = 0;      // log timestamps
  TimestampUs last_us = 0;
  double span_s() const { return us_to_seconds(last_us - first_us); }
  // Messages per second over the span; 0 for a single message.
  double rate_hz() const { return count > 1 && last_us > first_us ? (count - 1) / span_s() : 0.0; }
  // Median of (log timestamp - message utime) [s], for types that carry a utime.
  std::optional<double> median_clock_offset_s;
};

struct LogSummary {
  std::string path;
  uint64_t file_size = 0;
  uint64_t events = 0;
  TimestampUs first_us = 0;
  TimestampUs last_us = 0;
  std::vector<ChannelSummary> channels;  // one per (channel, fingerprint), in order of first appearance
  std::vector<LogProblem> problems;
};

LogSummary summarize_log(const std::string& path);
nlohmann::json to_json(const LogSummary& summary);
std::string format_summary(const LogSummary& summary);  // a table for people

}  // namespace botlab
