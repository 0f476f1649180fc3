#pragma once
// Counters of the host <-> firmware link, summed over every connection of one bridge run, and
// their one-line report with rates over the reporting interval.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "mbot_protocol/parser.h"

namespace botlab::bridge {

struct TopicCounts {
  uint64_t rx_frames = 0;        // frames of this topic received from the firmware
  uint64_t tx_frames = 0;        // frames of this topic queued for the firmware
  uint64_t decode_failures = 0;  // received with valid checksums, but the payload did not decode
};

// The parser's counters as 64-bit totals (the parser's own are uint32 and wrap).
struct ParserTotals {
  uint64_t skipped_bytes = 0;
  uint64_t bad_length_checksum = 0;
  uint64_t oversize = 0;
  uint64_t bad_payload_checksum = 0;
  uint64_t unknown_topic = 0;
};

struct LinkStats {
  uint64_t rx_bytes = 0;
  uint64_t tx_bytes = 0;  // written to the device
  uint64_t connects = 0;  // successful opens; reconnects = connects - 1
  uint64_t disconnects = 0;
  uint64_t open_failures = 0;     // attempts to open the device that failed
  uint64_t unexpected_topic = 0;  // frames of protocol topics that only flow host -> firmware
  uint64_t tx_dropped = 0;        // messages not sent: link down or send queue full
  uint64_t tx_refused = 0;        // messages the encoder refused (non-finite or out-of-range fields)
  ParserTotals parser;
  std::map<uint16_t, TopicCounts> topics;
  // Host clock at receipt minus the stamp of the latest firmware status [us]: the link latency
  // plus the time-sync error, or a huge number while the firmware is not synced.
  std::optional<int64_t> status_stamp_lag_us;

  uint64_t reconnects() const { return connects > 0 ? connects - 1 : 0; }
};

// Adds what the parser counted since `seen` to totals (modulo 2^32, so wraps are harmless) and
// makes `seen` the current counters.
void absorb_parser_stats(const mbot_parser_stats_t& now, mbot_parser_stats_t& seen, ParserTotals& totals);

// One line: state, byte rates, frames/s per topic received and sent over interval_s (now minus
// before), error totals, reconnects, stamp lag. Topics with no frames in the interval are left
// out of the rates.
std::string format_link_stats(const LinkStats& now, const LinkStats& before, double interval_s, bool connected);

}  // namespace botlab::bridge
