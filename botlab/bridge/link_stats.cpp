#include "botlab/bridge/link_stats.hpp"

#include <cstdio>

#include "mbot_protocol/topics.h"

namespace botlab::bridge {

void absorb_parser_stats(const mbot_parser_stats_t& now, mbot_parser_stats_t& seen, ParserTotals& totals) {
  const auto delta = [](uint32_t a, uint32_t b) { return static_cast<uint32_t>(a - b); };
  totals.skipped_bytes += delta(now.skipped_bytes, seen.skipped_bytes);
  totals.bad_length_checksum += delta(now.bad_length_checksum, seen.bad_length_checksum);
  totals.oversize += delta(now.oversize, seen.oversize);
  totals.bad_payload_checksum += delta(now.bad_payload_checksum, seen.bad_payload_checksum);
  totals.unknown_topic += delta(now.unknown_topic, seen.unknown_topic);
  seen = now;
}

namespace {

std::string rate(double count, double interval_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", interval_s > 0 ? count / interval_s : 0.0);
  return buf;
}

std::string topic_rates(const LinkStats& now, const LinkStats& before, double interval_s,
                        uint64_t TopicCounts::*field) {
  std::string out;
  for (const auto& [topic, counts] : now.topics) {
    const auto it = before.topics.find(topic);
    const uint64_t prev = it == before.topics.end() ? 0 : it->second.*field;
    const uint64_t n = counts.*field - prev;
    if (n == 0) continue;
    if (!out.empty()) out += ' ';
    out += std::string(mbot_topic_name(topic)) + (mbot_topic_is_known(topic) ? "" : "(" + std::to_string(topic) + ")") +
           " " + rate(static_cast<double>(n), interval_s);
  }
  return out.empty() ? "-" : out;
}

}  // namespace

std::string format_link_stats(const LinkStats& now, const LinkStats& before, double interval_s, bool connected) {
  uint64_t decode_failures = 0;
  for (const auto& [topic, counts] : now.topics) decode_failures += counts.decode_failures;
  const ParserTotals& p = now.parser;
  std::string line = connected ? "link up" : "link DOWN";
  line += " | rx " + rate(static_cast<double>(now.rx_bytes - before.rx_bytes), interval_s) + " B/s, tx " +
          rate(static_cast<double>(now.tx_bytes - before.tx_bytes), interval_s) + " B/s";
  line += " | rx/s " + topic_rates(now, before, interval_s, &TopicCounts::rx_frames);
  line += " | tx/s " + topic_rates(now, before, interval_s, &TopicCounts::tx_frames);
  line += " | totals: rx " + std::to_string(now.rx_bytes) + " B, tx " + std::to_string(now.tx_bytes) + " B, skipped " +
          std::to_string(p.skipped_bytes) + " B, bad length cksum " + std::to_string(p.bad_length_checksum) +
          ", oversize " + std::to_string(p.oversize) + ", bad payload cksum " + std::to_string(p.bad_payload_checksum) +
          ", unknown topic " + std::to_string(p.unknown_topic) + ", unexpected topic " +
          std::to_string(now.unexpected_topic) + ", decode failures " + std::to_string(decode_failures) +
          ", tx dropped " + std::to_string(now.tx_dropped) + ", tx refused " + std::to_string(now.tx_refused) +
          ", reconnects " + std::to_string(now.reconnects()) + ", failed opens " + std::to_string(now.open_failures);
  if (now.status_stamp_lag_us) {
    char buf[48];
    std::snprintf(buf, sizeof buf, " | status stamp lag %.3f ms", static_cast<double>(*now.status_stamp_lag_us) * 1e-3);
    line += buf;
  }
  return line;
}

}  // namespace botlab::bridge
