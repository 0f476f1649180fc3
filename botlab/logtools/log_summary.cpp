#include "botlab/logtools/log_summary.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "botlab/common/statistics.hpp"
#include "botlab/messages/message_types.hpp"

namespace botlab {

LogSummary summarize_log(const std::string& path) {
  LogSummary summary;
  summary.path = path;
  LogReader reader(path);
  summary.file_size = reader.file_size();
  std::map<std::pair<std::string, uint64_t>, std::size_t> index;
  std::vector<std::vector<double>> offsets;
  while (auto event = reader.next()) {
    if (summary.events == 0) summary.first_us = event->timestamp_us;
    summary.first_us = std::min(summary.first_us, event->timestamp_us);
    summary.last_us = std::max(summary.last_us, event->timestamp_us);
    ++summary.events;
    const uint64_t fp = read_fingerprint(event->data).value_or(0);
    auto [it, inserted] = index.try_emplace({event->channel, fp}, summary.channels.size());
    if (inserted) {
      ChannelSummary c;
      c.channel = event->channel;
      c.fingerprint = fp;
      const MessageType* type = identify_type(fp, event->channel);
      c.type_known = type != nullptr;
      c.type = type_display_name(fp, event->channel);
      c.first_us = c.last_us = event->timestamp_us;
      summary.channels.push_back(c);
      offsets.emplace_back();
    }
    ChannelSummary& c = summary.channels[it->second];
    ++c.count;
    c.bytes += event->data.size();
    c.first_us = std::min(c.first_us, event->timestamp_us);
    c.last_us = std::max(c.last_us, event->timestamp_us);
    if (c.type_known) {
      const MessageType* type = identify_type(fp, event->channel);
      if (!type->decodes(event->data)) {
        ++c.decode_failures;
      } else if (type->starts_with_utime) {
        const auto utime = read_message_utime(event->data);
        offsets[it->second].push_back(us_to_seconds(event->timestamp_us - *utime));
      }
    }
  }
  for (std::size_t i = 0; i < summary.channels.size(); ++i) {
    summary.channels[i].median_clock_offset_s = median(offsets[i]);  // none without decodable utimes
  }
  summary.problems = reader.problems();
  return summary;
}

nlohmann::json to_json(const LogSummary& s) {
  nlohmann::json channels = nlohmann::json::array();
  for (const auto& c : s.channels) {
    nlohmann::json j = {{"channel", c.channel},
                        {"type", c.type},
                        {"type_known", c.type_known},
                        {"fingerprint", hex_fingerprint(c.fingerprint)},
                        {"count", c.count},
                        {"bytes", c.bytes},
                        {"decode_failures", c.decode_failures},
                        {"first_timestamp_us", c.first_us},
                        {"last_timestamp_us", c.last_us},
                        {"span_s", c.span_s()},
                        {"rate_hz", c.rate_hz()}};
    j["median_clock_offset_s"] =
        c.median_clock_offset_s ? nlohmann::json(*c.median_clock_offset_s) : nlohmann::json(nullptr);
    channels.push_back(j);
  }
  nlohmann::json problems = nlohmann::json::array();
  for (const auto& p : s.problems) {
    problems.push_back({{"kind", p.kind == LogProblem::Kind::kCorrupt ? "corrupt" : "truncated"},
                        {"offset", p.offset},
                        {"skipped_bytes", p.skipped_bytes},
                        {"message", p.message}});
  }
  return {{"path", s.path},
          {"file_size", s.file_size},
          {"events", s.events},
          {"first_timestamp_us", s.first_us},
          {"last_timestamp_us", s.last_us},
          {"duration_s", us_to_seconds(s.last_us - s.first_us)},
          {"channels", channels},
          {"problems", problems}};
}

std::string format_summary(const LogSummary& s) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof(line), "%s: %llu events, %.3f s, %llu bytes\n", s.path.c_str(),
                static_cast<unsigned long long>(s.events), us_to_seconds(s.last_us - s.first_us),
                static_cast<unsigned long long>(s.file_size));
  out << line;
  std::snprintf(line, sizeof(line), "%-22s %-28s %7s %9s %9s %9s %13s\n", "channel", "type", "count", "rate_Hz",
                "start_s", "span_s", "clock_off_s");
  out << line;
  for (const auto& c : s.channels) {
    std::string offset = c.median_clock_offset_s ? std::to_string(*c.median_clock_offset_s) : "-";
    std::snprintf(line, sizeof(line), "%-22s %-28s %7llu %9.2f %9.3f %9.3f %13s\n", c.channel.c_str(), c.type.c_str(),
                  static_cast<unsigned long long>(c.count), c.rate_hz(), us_to_seconds(c.first_us - s.first_us),
                  c.span_s(), offset.c_str());
    out << line;
    if (c.decode_failures > 0) {
      out << "  warning: " << c.decode_failures << " " << c.channel << " events do not decode as " << c.type << "\n";
    }
  }
  for (const auto& p : s.problems) out << "problem: " << describe(p) << "\n";
  return out.str();
}

}  // namespace botlab
