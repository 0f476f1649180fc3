#include "botlab/bridge/firmware_link.hpp"

#include <array>
#include <optional>

#include "mbot_protocol/frame.h"
#include "mbot_protocol/topics.h"

namespace botlab::bridge {

int64_t wall_clock_utime_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

FirmwareLink::FirmwareLink(FirmwareLinkOptions options, FirmwareHandlers handlers,
                           std::function<int64_t()> host_utime_us)
    : options_(std::move(options)),
      handlers_(std::move(handlers)),
      host_utime_us_(std::move(host_utime_us)),
      backoff_(options_.reconnect_initial, options_.reconnect_max) {
  mbot_parser_init(&parser_);
}

void FirmwareLink::event(const std::string& line) const {
  if (handlers_.on_event) handlers_.on_event(line);
}

FirmwareLink::Clock::time_point FirmwareLink::next_deadline() const {
  // A sync asked for by a connect or a banner goes out within the same service() call.
  if (!connected()) return next_open_attempt_;
  return options_.timesync_period.count() > 0 ? next_timesync_ : Clock::time_point::max();
}

void FirmwareLink::service(Clock::time_point now) {
  if (!connected() && now >= next_open_attempt_) try_open(now);
  if (!connected()) return;
  read_available(now);
  if (!connected()) return;
  if (timesync_due_now_ || (options_.timesync_period.count() > 0 && now >= next_timesync_)) {
    send_own_timesync();
    timesync_due_now_ = false;
    if (options_.timesync_period.count() > 0) next_timesync_ = now + options_.timesync_period;
  }
  flush_queue(now);
}

void FirmwareLink::try_open(Clock::time_point now) {
  std::string error;
  if (!port_.open(options_.device, options_.baud, &error)) {
    ++stats_.open_failures;
    const auto delay = backoff_.next_delay();
    next_open_attempt_ = now + delay;
    if (!open_failure_reported_) {
      event("cannot open " + options_.device + " (" + error + "); retrying, at most every " +
            std::to_string(options_.reconnect_max.count()) + " ms");
      open_failure_reported_ = true;
    }
    return;
  }
  backoff_.reset();
  open_failure_reported_ = false;
  ++stats_.connects;
  // Bytes of a frame in progress before the outage cannot continue after it.
  mbot_parser_drop_held(&parser_);
  absorb_parser_stats(parser_.stats, parser_seen_, stats_.parser);
  timesync_due_now_ = true;  // the firmware may have rebooted while we were away
  event("connected to " + options_.device + " at " + std::to_string(options_.baud) + " baud" +
        (stats_.connects > 1 ? " (reconnect " + std::to_string(stats_.reconnects()) + ")" : ""));
}

void FirmwareLink::lose_connection(const std::string& why, Clock::time_point now) {
  port_.close();
  ++stats_.disconnects;
  stats_.tx_dropped += tx_queue_.size();
  tx_queue_.clear();
  tx_front_written_ = 0;
  tx_queued_bytes_ = 0;
  next_open_attempt_ = now + backoff_.next_delay();
  event("lost " + options_.device + " (" + why + "); reopening");
}

void FirmwareLink::read_available(Clock::time_point now) {
  // Bounded per call, so a flooding device cannot starve the owner's other work.
  constexpr size_t kMaxBytesPerService = 64 * 1024;
  std::array<uint8_t, 4096> buf;
  size_t total = 0;
  while (total < kMaxBytesPerService) {
    const IoResult r = port_.read_some(buf.data(), buf.size());
    if (r.status == IoStatus::kClosed) {
      lose_connection(r.error, now);
      break;
    }
    if (r.status == IoStatus::kWouldBlock || r.bytes == 0) break;
    total += r.bytes;
    stats_.rx_bytes += r.bytes;
    const uint8_t* data = buf.data();
    size_t left = r.bytes;
    size_t used = 0;
    mbot_frame_view_t frame;
    while (mbot_parser_feed(&parser_, data, left, &used, &frame)) {
      data += used;
      left -= used;
      dispatch(frame);
    }
    absorb_parser_stats(parser_.stats, parser_seen_, stats_.parser);
  }
}

namespace {

template <class Msg>
std::optional<Msg> decode_frame(const mbot_frame_view_t& frame,
                                mbot_proto_status_t (*decode)(const uint8_t*, size_t, Msg*), TopicCounts& counts) {
  Msg msg;
  if (decode(frame.payload, frame.payload_len, &msg) != MBOT_PROTO_OK) {
    ++counts.decode_failures;
    return std::nullopt;
  }
  return msg;
}

template <class Msg>
void call(const std::function<void(const Msg&)>& handler, const std::optional<Msg>& msg) {
  if (msg && handler) handler(*msg);
}

}  // namespace

void FirmwareLink::dispatch(const mbot_frame_view_t& frame) {
  TopicCounts& counts = stats_.topics[frame.topic];
  ++counts.rx_frames;
  switch (frame.topic) {
    case MBOT_TOPIC_ENCODERS: call(handlers_.on_encoders, decode_frame(frame, mbot_msg_encoders_decode, counts)); break;
    case MBOT_TOPIC_IMU: call(handlers_.on_imu, decode_frame(frame, mbot_msg_imu_decode, counts)); break;
    case MBOT_TOPIC_ODOMETRY: call(handlers_.on_odometry, decode_frame(frame, mbot_msg_odometry_decode, counts)); break;
    case MBOT_TOPIC_STATUS: {
      const auto msg = decode_frame(frame, mbot_msg_status_decode, counts);
      if (msg) stats_.status_stamp_lag_us = host_utime_us_() - msg->utime_us;
      call(handlers_.on_status, msg);
      break;
    }
    case MBOT_TOPIC_BOOT_BANNER: {
      const auto msg = decode_frame(frame, mbot_msg_boot_banner_decode, counts);
      if (msg) timesync_due_now_ = true;  // a fresh boot knows no host time
      call(handlers_.on_banner, msg);
      break;
    }
    case MBOT_TOPIC_CALIB_DATA:
      call(handlers_.on_calib_data, decode_frame(frame, mbot_msg_calib_data_decode, counts));
      break;
    default:
      // Unknown ids were counted by the parser; known ones here only flow the other way.
      if (mbot_topic_is_known(frame.topic)) ++stats_.unexpected_topic;
      break;
  }
}

bool FirmwareLink::queue_frame(uint16_t topic, const uint8_t* payload, size_t len) {
  const size_t frame_len = MBOT_FRAME_BYTES(len);
  if (!connected() || tx_queued_bytes_ + frame_len > options_.tx_queue_max_bytes) {
    ++stats_.tx_dropped;
    return false;
  }
  std::vector<uint8_t> frame(frame_len);
  mbot_frame_encode(topic, payload, len, frame.data(), frame.size());
  tx_queue_.push_back(std::move(frame));
  tx_queued_bytes_ += frame_len;
  ++stats_.topics[topic].tx_frames;
  return true;
}

template <class Msg>
bool FirmwareLink::send_encoded(uint16_t topic, const Msg& msg, size_t (*encode)(const Msg*, uint8_t*, size_t)) {
  std::array<uint8_t, MBOT_MSG_MAX_PAYLOAD_BYTES> payload;
  const size_t len = encode(&msg, payload.data(), payload.size());
  if (len == 0) {
    ++stats_.tx_refused;
    return false;
  }
  return queue_frame(topic, payload.data(), len);
}

bool FirmwareLink::send(const mbot_msg_velocity_cmd_t& msg) {
  return send_encoded(MBOT_TOPIC_VELOCITY_CMD, msg, mbot_msg_velocity_cmd_encode);
}

bool FirmwareLink::send(const mbot_msg_reset_odometry_t& msg) {
  return send_encoded(MBOT_TOPIC_RESET_ODOMETRY, msg, mbot_msg_reset_odometry_encode);
}

bool FirmwareLink::send(const mbot_msg_timesync_t& msg) {
  return send_encoded(MBOT_TOPIC_TIMESYNC, msg, mbot_msg_timesync_encode);
}

void FirmwareLink::send_own_timesync() {
  // The firmware takes the stamp when the frame's last byte arrives: after the bytes queued
  // ahead of it and its own, at 10 bits per byte (8N1).
  const size_t bytes_ahead = tx_queued_bytes_ - tx_front_written_ + MBOT_FRAME_BYTES(MBOT_MSG_TIMESYNC_BYTES);
  const int64_t wire_us = static_cast<int64_t>(bytes_ahead) * 10 * 1'000'000 / static_cast<int64_t>(options_.baud);
  send(mbot_msg_timesync_t{host_utime_us_() + wire_us});
}

void FirmwareLink::flush_queue(Clock::time_point now) {
  while (!tx_queue_.empty()) {
    const std::vector<uint8_t>& front = tx_queue_.front();
    const IoResult r = port_.write_some(front.data() + tx_front_written_, front.size() - tx_front_written_);
    if (r.status == IoStatus::kClosed) {
      lose_connection(r.error, now);
      return;
    }
    if (r.status == IoStatus::kWouldBlock) return;
    stats_.tx_bytes += r.bytes;
    tx_front_written_ += r.bytes;
    if (tx_front_written_ < front.size()) return;  // the device took part; wait for room
    tx_queued_bytes_ -= front.size();
    tx_queue_.pop_front();
    tx_front_written_ = 0;
  }
}

}  // namespace botlab::bridge
