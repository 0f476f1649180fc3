#include "botlab/messages/log_file.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

#include "botlab/common/input_error.hpp"

namespace botlab {
namespace {

constexpr uint32_t kSyncWord = 0xEDA1DA01u;
constexpr std::array<uint8_t, 4> kSyncBytes = {0xED, 0xA1, 0xDA, 0x01};
constexpr uint64_t kHeaderBytes = 4 + 8 + 8 + 4 + 4;

uint32_t load_be32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
uint64_t load_be64(const uint8_t* p) { return (uint64_t{load_be32(p)} << 32) | uint64_t{load_be32(p + 4)}; }

bool printable(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c <= 0x7e; });
}

}  // namespace

std::string describe(const LogProblem& problem) {
  const char* kind = problem.kind == LogProblem::Kind::kCorrupt ? "corrupt" : "truncated";
  return std::string(kind) + " at byte " + std::to_string(problem.offset) + ": " + problem.message + " (skipped " +
         std::to_string(problem.skipped_bytes) + " bytes)";
}

LogReader::LogReader(const std::string& path, LogReadOptions options)
    : path_(path), options_(options), file_(std::fopen(path.c_str(), "rb"), &std::fclose) {
  if (!file_) throw InputError(path, 0, "cannot open log file for reading");
  if (fseeko(file_.get(), 0, SEEK_END) != 0) throw InputError(path, 0, "cannot seek in log file");
  const off_t size = ftello(file_.get());
  if (size < 0) throw InputError(path, 0, "cannot determine log file size");
  file_size_ = static_cast<uint64_t>(size);
  stream_position_ = file_size_;
}

LogReader::~LogReader() = default;

bool LogReader::read_at(uint64_t offset, void* dst, uint64_t n) {
  if (offset + n > file_size_) return false;
  if (offset != stream_position_) {
    if (fseeko(file_.get(), static_cast<off_t>(offset), SEEK_SET) != 0) return false;
    stream_position_ = offset;
  }
  const size_t got = std::fread(dst, 1, n, file_.get());
  stream_position_ += got;
  return got == n;
}

std::optional<uint64_t> LogReader::find_sync(uint64_t from) {
  std::vector<uint8_t> chunk(64 * 1024 + 3);
  uint64_t offset = from;
  while (offset + 4 <= file_size_) {
    const uint64_t n = std::min<uint64_t>(chunk.size(), file_size_ - offset);
    if (!read_at(offset, chunk.data(), n)) return std::nullopt;
    auto hit = std::search(chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(n), kSyncBytes.begin(),
                           kSyncBytes.end());
    if (hit != chunk.begin() + static_cast<std::ptrdiff_t>(n)) {
      return offset + static_cast<uint64_t>(hit - chunk.begin());
    }
    offset += n - 3;  // a sync word may straddle chunks
  }
  return std::nullopt;
}

std::optional<LogEvent> LogReader::next() {
  // Each failed attempt moves position_ forward: past damage to the next sync word, or to the
  // end of the file.
  while (position_ < file_size_) {
    if (auto event = read_event_at(position_)) return event;
  }
  return std::nullopt;
}

bool LogReader::resync(uint64_t start, uint64_t search_from, const std::string& why) {
  const auto sync = find_sync(search_from);
  const uint64_t resume = sync.value_or(file_size_);
  problems_.push_back(
      {LogProblem::Kind::kCorrupt, start, resume - start,
       why + (sync ? "; resynchronised at byte " + std::to_string(*sync) : "; no further sync word, stopped")});
  position_ = resume;
  return sync.has_value();
}

void LogReader::stop_truncated(uint64_t start, std::string message) {
  problems_.push_back({LogProblem::Kind::kTruncated, start, file_size_ - start, std::move(message)});
  position_ = file_size_;
}

void LogReader::read_or_throw(uint64_t offset, void* dst, uint64_t n, uint64_t event_start) {
  if (!read_at(offset, dst, n)) throw InputError(path_, 0, "read error at byte " + std::to_string(event_start));
}

std::optional<LogReader::EventHeader> LogReader::read_header(uint64_t start) {
  const uint64_t remaining = file_size_ - start;
  uint8_t header[kHeaderBytes];
  if (remaining < 4) {
    stop_truncated(start, "file ends inside an event header");
    return std::nullopt;
  }
  read_or_throw(start, header, 4, start);
  if (load_be32(header) != kSyncWord) {
    resync(start, start + 1, "expected sync word 0xEDA1DA01");
    return std::nullopt;
  }
  if (remaining < kHeaderBytes) {
    stop_truncated(start, "file ends inside an event header");
    return std::nullopt;
  }
  read_or_throw(start, header, kHeaderBytes, start);
  EventHeader h;
  h.event_number = static_cast<int64_t>(load_be64(header + 4));
  h.timestamp_us = static_cast<int64_t>(load_be64(header + 12));
  const auto channel_length = static_cast<int32_t>(load_be32(header + 20));
  const auto data_length = static_cast<int32_t>(load_be32(header + 24));
  if (channel_length <= 0 || static_cast<uint32_t>(channel_length) > options_.max_channel_length || data_length < 0 ||
      static_cast<uint32_t>(data_length) > options_.max_data_length) {
    resync(start, start + 4,
           "implausible event header (channel length " + std::to_string(channel_length) + ", data length " +
               std::to_string(data_length) + ")");
    return std::nullopt;
  }
  h.channel_length = static_cast<uint64_t>(channel_length);
  h.data_length = static_cast<uint64_t>(data_length);
  return h;
}

bool LogReader::fits_in_file(uint64_t start, uint64_t end) {
  if (end <= file_size_) return true;
  // Either the last event was cut short, or a damaged length points past the end. A sync
  // word further on means there is more to read, so it was damage.
  if (find_sync(start + 4)) {
    resync(start, start + 4, "event length runs past the end of the file");
    return false;
  }
  const uint64_t remaining = file_size_ - start;
  stop_truncated(start, "last event (" + std::to_string(end - start) + " bytes declared, " + std::to_string(remaining) +
                            " present) is cut short");
  return false;
}

bool LogReader::overruns_next_sync(uint64_t start, uint64_t end, const std::string& channel) {
  if (end + 4 > file_size_) return false;
  uint8_t following[4];
  read_or_throw(end, following, 4, end);
  // Not followed by a sync word: if a sync word lies inside the declared extent, the length
  // is damaged and swallowed the next event, so drop this one and resume there. Otherwise
  // the event is intact and damage follows it; the next call reports that.
  if (load_be32(following) == kSyncWord) return false;
  const auto sync = find_sync(start + 4);
  if (sync && *sync < end) {
    resync(start, start + 4, "event on channel '" + channel + "' overruns the next sync word");
    return true;
  }
  return false;
}

std::optional<LogEvent> LogReader::read_event_at(uint64_t start) {
  const std::optional<EventHeader> header = read_header(start);
  if (!header) return std::nullopt;
  const uint64_t end = start + kHeaderBytes + header->channel_length + header->data_length;
  if (!fits_in_file(start, end)) return std::nullopt;
  LogEvent event;
  event.file_offset = start;
  event.event_number = header->event_number;
  event.timestamp_us = header->timestamp_us;
  event.channel.resize(static_cast<std::size_t>(header->channel_length));
  read_or_throw(start + kHeaderBytes, event.channel.data(), event.channel.size(), start);
  if (!printable(event.channel)) {
    resync(start, start + 4, "channel name is not printable text");
    return std::nullopt;
  }
  if (overruns_next_sync(start, end, event.channel)) return std::nullopt;
  event.data.resize(static_cast<std::size_t>(header->data_length));
  read_or_throw(start + kHeaderBytes + header->channel_length, event.data.data(), event.data.size(), start);
  position_ = end;
  return event;
}

std::vector<LogEvent> read_log_file(const std::string& path, std::vector<LogProblem>* problems,
                                    LogReadOptions options) {
  LogReader reader(path, options);
  std::vector<LogEvent> events;
  while (auto event = reader.next()) events.push_back(std::move(*event));
  if (problems) problems->insert(problems->end(), reader.problems().begin(), reader.problems().end());
  return events;
}

LogWriter::LogWriter(const std::string& path) : path_(path), log_(std::make_unique<lcm::LogFile>(path, "w")) {
  if (!log_->good()) throw std::runtime_error(path + ": cannot open log file for writing");
}

LogWriter::~LogWriter() = default;

void LogWriter::write(TimestampUs timestamp_us, const std::string& channel, const std::vector<uint8_t>& data) {
  lcm::LogEvent event;
  event.eventnum = 0;  // lcm::LogFile numbers events itself
  event.timestamp = timestamp_us;
  event.channel = channel;
  event.datalen = static_cast<int32_t>(data.size());
  event.data = const_cast<uint8_t*>(data.data());  // lcm::LogEvent's API is not const-correct
  if (log_->writeEvent(&event) != 0) throw std::runtime_error(path_ + ": write failed");
}

void LogWriter::write(const LogEvent& event) { write(event.timestamp_us, event.channel, event.data); }

void LogWriter::flush() { std::fflush(log_->getFilePtr()); }

}  // namespace botlab
