#pragma once
// LCM log files. An event is: sync word 0xEDA1DA01, int64 event number, int64 timestamp [us],
// int32 channel length, int32 data length, channel bytes, data bytes (all big-endian).
//
// LogReader parses the format itself rather than through lcm::LogFile, because lcm::LogFile
// skips damaged bytes silently and trusts the data length it reads (allocating whatever a
// corrupt length says). This reader's policy on damage, applied consistently:
//  - A header with an implausible channel or data length, a channel name that is not
//    printable text, bytes that do not start with a sync word, or an event whose declared
//    length runs over the next sync word, is corruption: the reader records a LogProblem
//    with the byte offset, then RESYNCHRONISES on the next sync word and goes on: no complete
//    event after the damage is lost.
//  - An event cut short by the end of the file is a truncation: every complete event before it
//    has been returned, and the problem is recorded with its offset.
// LogWriter writes through lcm::LogFile, which numbers events from 0 in write order.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/time.hpp"

namespace lcm {
class LogFile;
}

namespace botlab {

struct LogEvent {
  int64_t event_number = 0;
  TimestampUs timestamp_us = 0;  // the logging computer's clock
  std::string channel;
  std::vector<uint8_t> data;  // starts with the message type's 8-byte fingerprint
  uint64_t file_offset = 0;   // offset of the event's sync word (reading only)
};

struct LogProblem {
  enum class Kind { kCorrupt, kTruncated };
  Kind kind = Kind::kCorrupt;
  uint64_t offset = 0;         // byte offset where the damage starts
  uint64_t skipped_bytes = 0;  // bytes skipped before the next good event (or to end of file)
  std::string message;
};

std::string describe(const LogProblem& problem);  // "corrupt at byte N: ... (skipped M bytes)"

struct LogReadOptions {
  uint32_t max_channel_length = 1024;             // LCM allows 63; real logs never exceed it
  uint32_t max_data_length = 256u * 1024 * 1024;  // larger is corruption, not a message
};

class LogReader {
 public:
  // Throws InputError when the file cannot be opened.
  explicit LogReader(const std::string& path, LogReadOptions options = {});
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  // The next complete event, or nullopt at the end of the file.
  std::optional<LogEvent> next();

  const std::string& path() const { return path_; }
  uint64_t file_size() const { return file_size_; }
  uint64_t bytes_consumed() const { return position_; }  // for progress reporting
  const std::vector<LogProblem>& problems() const { return problems_; }

 private:
  struct EventHeader {
    int64_t event_number = 0;
    int64_t timestamp_us = 0;
    uint64_t channel_length = 0;  // [bytes], in (0, max_channel_length]
    uint64_t data_length = 0;     // [bytes], at most max_data_length
  };

  bool read_at(uint64_t offset, void* dst, uint64_t n);
  // read_at, throwing InputError naming `event_start` on a read error.
  void read_or_throw(uint64_t offset, void* dst, uint64_t n, uint64_t event_start);
  std::optional<uint64_t> find_sync(uint64_t from);
  // One attempt at the event at `start`. When there is none, the problem is recorded and
  // position_ has moved on: to the next sync word, or to the end of the file.
  std::optional<LogEvent> read_event_at(uint64_t start);
  // The plausible header at `start` (sync word, event number, time, lengths), or nullopt.
  std::optional<EventHeader> read_header(uint64_t start);
  // False when the event's declared extent [start, end) runs past the end of the file.
  bool fits_in_file(uint64_t start, uint64_t end);
  // True when the event's length swallowed the next event (a sync word inside [start, end)).
  bool overruns_next_sync(uint64_t start, uint64_t end, const std::string& channel);
  // Records corruption at `start` and moves to the next sync word after `search_from`.
  // Returns false when no sync word is left (position_ is then the end of the file).
  bool resync(uint64_t start, uint64_t search_from, const std::string& why);
  // Records that the file ends inside the event at `start`, and stops reading.
  void stop_truncated(uint64_t start, std::string message);

  std::string path_;
  LogReadOptions options_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  uint64_t file_size_ = 0;
  uint64_t position_ = 0;
  std::vector<LogProblem> problems_;
  uint64_t stream_position_ = 0;  // where the FILE* is, to avoid needless seeks
};

// Reads every event of a file; problems are appended to `problems` when given.
std::vector<LogEvent> read_log_file(const std::string& path, std::vector<LogProblem>* problems = nullptr,
                                    LogReadOptions options = {});

class LogWriter {
 public:
  // Creates or overwrites the file; throws std::runtime_error naming it on failure.
  explicit LogWriter(const std::string& path);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  void write(const LogEvent& event);
  void write(TimestampUs timestamp_us, const std::string& channel, const std::vector<uint8_t>& data);
  // Encodes an LCM message (any lcm-gen type) and writes it.
  template <class Message>
  void write_message(TimestampUs timestamp_us, const std::string& channel, const Message& msg) {
    std::vector<uint8_t> data(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(data.data(), 0, static_cast<int>(data.size()));
    write(timestamp_us, channel, data);
  }
  void flush();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<lcm::LogFile> log_;
};

}  // namespace botlab
