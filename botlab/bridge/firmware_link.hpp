#pragma once
// The host end of the serial link to the MBot firmware, with no LCM in it: keeps the device
// open (reopening it with exponential backoff after it disappears), turns received bytes into
// decoded firmware messages for the handlers, queues outgoing messages as whole frames, sends
// time sync, and counts everything (LinkStats). Garbage on the line is counted, never fatal.
//
// Single-threaded: the owner waits until fd() is readable (or writable when wants_write()) or
// next_deadline() passes, then calls service().
//
// Time sync: on every connect, after every boot banner, and every timesync_period, the link
// sends MBOT_TOPIC_TIMESYNC stamped with the host clock plus the time the frame needs on the
// wire behind the bytes already queued (10 bits per byte at the configured baud), i.e. the host
// time at which the firmware finishes receiving it. The firmware stamps its messages with its
// own clock plus the offset learnt from the latest sync (protocol README, "Time").
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "botlab/bridge/link_stats.hpp"
#include "botlab/bridge/reconnect_backoff.hpp"
#include "botlab/bridge/serial_port.hpp"
#include "mbot_protocol/messages.h"
#include "mbot_protocol/parser.h"

namespace botlab::bridge {

struct FirmwareLinkOptions {
  std::string device;  // e.g. /dev/ttyACM0; a symlink is resolved again on every open
  int baud = 115200;
  std::chrono::milliseconds reconnect_initial{100};
  std::chrono::milliseconds reconnect_max{2000};
  std::chrono::milliseconds timesync_period{1000};  // 0: send no time sync of our own
  size_t tx_queue_max_bytes = 4096;                 // frames that do not fit are dropped, never cut
};

// What to do with each firmware message. Any may be empty: the message is then only counted.
struct FirmwareHandlers {
  std::function<void(const mbot_msg_encoders_t&)> on_encoders;
  std::function<void(const mbot_msg_imu_t&)> on_imu;
  std::function<void(const mbot_msg_odometry_t&)> on_odometry;
  std::function<void(const mbot_msg_status_t&)> on_status;
  std::function<void(const mbot_msg_boot_banner_t&)> on_banner;
  std::function<void(const mbot_msg_calib_data_t&)> on_calib_data;
  // One human-readable line per link event: connected, lost, cannot open (once per outage).
  std::function<void(const std::string&)> on_event;
};

// Microseconds since the Unix epoch (LCM's utime) from the system clock.
int64_t wall_clock_utime_us();

class FirmwareLink {
 public:
  using Clock = std::chrono::steady_clock;

  // Nothing is opened until the first service().
  FirmwareLink(FirmwareLinkOptions options, FirmwareHandlers handlers,
               std::function<int64_t()> host_utime_us = wall_clock_utime_us);
  FirmwareLink(const FirmwareLink&) = delete;
  FirmwareLink& operator=(const FirmwareLink&) = delete;

  bool connected() const { return port_.is_open(); }
  int fd() const { return port_.fd(); }  // -1 while disconnected
  bool wants_write() const { return !tx_queue_.empty(); }
  // When service() has timed work even if fd() stays quiet: the next open attempt while
  // disconnected, else the next time sync (Clock::time_point::max() if none is due).
  Clock::time_point next_deadline() const;

  // Does everything due at `now`: an open attempt when disconnected and its backoff has passed;
  // reading and dispatching every byte available; writing queued frames; a periodic time sync.
  void service(Clock::time_point now);

  // Queue a message for the firmware. False when it is not sent: refused by the encoder
  // (counted tx_refused), or the link is down or the queue full (counted tx_dropped). Queued
  // frames of a link that goes down are dropped too: stale commands are not replayed.
  bool send(const mbot_msg_velocity_cmd_t& msg);
  bool send(const mbot_msg_reset_odometry_t& msg);
  bool send(const mbot_msg_timesync_t& msg);

  const LinkStats& stats() const { return stats_; }
  const FirmwareLinkOptions& options() const { return options_; }

 private:
  void try_open(Clock::time_point now);
  void lose_connection(const std::string& why, Clock::time_point now);
  void read_available(Clock::time_point now);
  void dispatch(const mbot_frame_view_t& frame);
  void flush_queue(Clock::time_point now);
  bool queue_frame(uint16_t topic, const uint8_t* payload, size_t len);
  void send_own_timesync();
  void event(const std::string& line) const;
  template <class Msg>
  bool send_encoded(uint16_t topic, const Msg& msg, size_t (*encode)(const Msg*, uint8_t*, size_t));

  FirmwareLinkOptions options_;
  FirmwareHandlers handlers_;
  std::function<int64_t()> host_utime_us_;
  SerialPort port_;
  mbot_parser_t parser_;
  mbot_parser_stats_t parser_seen_{};
  ReconnectBackoff backoff_;
  Clock::time_point next_open_attempt_{};
  Clock::time_point next_timesync_{};
  bool timesync_due_now_ = false;  // a boot banner asks for a sync at once
  bool open_failure_reported_ = false;
  std::deque<std::vector<uint8_t>> tx_queue_;  // whole frames; the front may be partly written
  size_t tx_front_written_ = 0;
  size_t tx_queued_bytes_ = 0;
  LinkStats stats_;
};

}  // namespace botlab::bridge
