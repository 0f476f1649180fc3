#include "protocol_test_support.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>

#include "mbot_protocol/frame.h"
#include "mbot_protocol/messages.h"
#include "mbot_protocol/topics.h"

namespace mbot_test {

Bytes make_frame(uint16_t topic, const Bytes& payload) {
  Bytes out(MBOT_FRAME_BYTES(payload.size()));
  const size_t n = mbot_frame_encode(topic, payload.data(), payload.size(), out.data(), out.size());
  if (n != out.size()) std::abort();
  return out;
}

std::vector<ParsedFrame> feed_chunked(mbot_parser_t& parser, const Bytes& data, size_t chunk) {
  std::vector<ParsedFrame> frames;
  size_t pos = 0;
  do {
    const size_t n = chunk == 0 ? data.size() - pos : std::min(chunk, data.size() - pos);
    const uint8_t* p = data.data() + pos;
    size_t left = n;
    size_t used = 0;
    mbot_frame_view_t view;
    while (mbot_parser_feed(&parser, p, left, &used, &view)) {
      frames.push_back({view.topic, Bytes(view.payload, view.payload + view.payload_len)});
      p += used;
      left -= used;
    }
    pos += n;
  } while (pos < data.size());
  return frames;
}

namespace {

template <class Msg>
std::optional<Bytes> reencode(const Bytes& payload, mbot_proto_status_t (*decode)(const uint8_t*, size_t, Msg*),
                              size_t (*encode)(const Msg*, uint8_t*, size_t)) {
  Msg msg;
  if (decode(payload.data(), payload.size(), &msg) != MBOT_PROTO_OK) return std::nullopt;
  Bytes out(MBOT_MSG_MAX_PAYLOAD_BYTES);
  out.resize(encode(&msg, out.data(), out.size()));
  return out;
}

}  // namespace

std::optional<Bytes> reencode_payload(uint16_t topic, const Bytes& p) {
  switch (topic) {
    case MBOT_TOPIC_TIMESYNC: return reencode(p, mbot_msg_timesync_decode, mbot_msg_timesync_encode);
    case MBOT_TOPIC_ODOMETRY: return reencode(p, mbot_msg_odometry_decode, mbot_msg_odometry_encode);
    case MBOT_TOPIC_RESET_ODOMETRY: return reencode(p, mbot_msg_reset_odometry_decode, mbot_msg_reset_odometry_encode);
    case MBOT_TOPIC_VELOCITY_CMD: return reencode(p, mbot_msg_velocity_cmd_decode, mbot_msg_velocity_cmd_encode);
    case MBOT_TOPIC_IMU: return reencode(p, mbot_msg_imu_decode, mbot_msg_imu_encode);
    case MBOT_TOPIC_ENCODERS: return reencode(p, mbot_msg_encoders_decode, mbot_msg_encoders_encode);
    case MBOT_TOPIC_WHEEL_DUTY_CMD: return reencode(p, mbot_msg_wheel_duty_cmd_decode, mbot_msg_wheel_duty_cmd_encode);
    case MBOT_TOPIC_WHEEL_SPEED_CMD:
      return reencode(p, mbot_msg_wheel_speed_cmd_decode, mbot_msg_wheel_speed_cmd_encode);
    case MBOT_TOPIC_CALIB_REQUEST:
    case MBOT_TOPIC_CALIB_RUN: return reencode(p, mbot_msg_calib_request_decode, mbot_msg_calib_request_encode);
    case MBOT_TOPIC_CALIB_DATA: return reencode(p, mbot_msg_calib_data_decode, mbot_msg_calib_data_encode);
    case MBOT_TOPIC_CALIB_WRITE: return reencode(p, mbot_msg_calib_write_decode, mbot_msg_calib_write_encode);
    case MBOT_TOPIC_STATUS: return reencode(p, mbot_msg_status_decode, mbot_msg_status_encode);
    case MBOT_TOPIC_BOOT_BANNER: return reencode(p, mbot_msg_boot_banner_decode, mbot_msg_boot_banner_encode);
    default: return std::nullopt;
  }
}

namespace {

struct Run {
  std::vector<ParsedFrame> frames;
  mbot_parser_stats_t stats{};
  std::string error;
};

bool same_stats(const mbot_parser_stats_t& a, const mbot_parser_stats_t& b) {
  return a.bytes_in == b.bytes_in && a.frames == b.frames && a.skipped_bytes == b.skipped_bytes &&
         a.bad_length_checksum == b.bad_length_checksum && a.oversize == b.oversize &&
         a.bad_payload_checksum == b.bad_payload_checksum && a.unknown_topic == b.unknown_topic;
}

// Chunk sizes 1..16 drawn from the data itself, so a fuzzer explores chunkings too.
size_t chunk_at(const uint8_t* data, size_t len, size_t i) { return len == 0 ? 1 : 1u + data[i % len] % 16u; }

enum class Chunking { kAllAtOnce, kByteByByte, kFromData };

Run run(const uint8_t* data, size_t len, Chunking chunking) {
  Run r;
  auto fail = [&r](const char* what) {
    r.error = what;
    return r;
  };
  mbot_parser_t parser;
  mbot_parser_init(&parser);
  std::array<uint8_t, MBOT_FRAME_MAX_BYTES> frame;
  size_t pos = 0;
  size_t calls = 0;
  size_t frame_bytes = 0;
  size_t search_from = 0;
  do {
    size_t n = len - pos;
    if (chunking == Chunking::kByteByByte) n = std::min<size_t>(1, n);
    if (chunking == Chunking::kFromData) n = std::min(chunk_at(data, len, calls), n);
    const uint8_t* p = data + pos;
    size_t left = n;
    size_t used = 0;
    mbot_frame_view_t view;
    for (;;) {
      const bool got = mbot_parser_feed(&parser, p, left, &used, &view);
      ++calls;
      if (used > left) return fail("consumed more than given");
      p += used;
      left -= used;
      if (mbot_parser_held_bytes(&parser) >= MBOT_FRAME_MAX_BYTES) return fail("held bytes out of bounds");
      if (!got && left != 0) return fail("returned false with input left");
      if (!got) break;
      if (view.payload_len > MBOT_FRAME_MAX_PAYLOAD_BYTES) return fail("oversize frame returned");
      // Re-encoding gives the frame with valid checksums; finding it in the input proves the
      // returned frame was really there, checksums included, and after the previous one.
      const size_t n_frame = mbot_frame_encode(view.topic, view.payload, view.payload_len, frame.data(), frame.size());
      const uint8_t* at = std::search(data + search_from, data + len, frame.data(), frame.data() + n_frame);
      if (n_frame == 0 || at == data + len) return fail("returned frame is not in the input after the previous one");
      search_from = static_cast<size_t>(at - data) + n_frame;
      frame_bytes += n_frame;
      r.frames.push_back({view.topic, Bytes(view.payload, view.payload + view.payload_len)});
    }
    pos += n;
  } while (pos < len);

  r.stats = parser.stats;
  if (r.stats.bytes_in != len) return fail("bytes_in differs from the input length");
  if (r.stats.frames != r.frames.size()) return fail("frames counter differs from frames returned");
  if (frame_bytes + r.stats.skipped_bytes + mbot_parser_held_bytes(&parser) != len) {
    return fail("bytes_in != frame bytes + skipped + held");
  }
  size_t unknown = 0;
  for (const auto& f : r.frames) unknown += mbot_topic_is_known(f.topic) ? 0 : 1;
  if (unknown != r.stats.unknown_topic) return fail("unknown_topic differs from unknown frames returned");
  return r;
}

}  // namespace

std::string check_parser_promises(const uint8_t* data, size_t len, mbot_parser_stats_t* stats) {
  static const uint8_t kNothing = 0;
  if (data == nullptr) {
    data = &kNothing;
    len = 0;
  }
  const Run whole = run(data, len, Chunking::kAllAtOnce);
  if (!whole.error.empty()) return "all at once: " + whole.error;
  for (Chunking chunking : {Chunking::kByteByByte, Chunking::kFromData}) {
    const char* name = chunking == Chunking::kByteByByte ? "byte by byte" : "chunked";
    const Run other = run(data, len, chunking);
    if (!other.error.empty()) return std::string(name) + ": " + other.error;
    if (other.frames != whole.frames || !same_stats(other.stats, whole.stats)) {
      return std::string(name) + " differs from all at once";
    }
  }
  for (const auto& f : whole.frames) {
    const auto again = reencode_payload(f.topic, f.payload);
    if (again && *again != f.payload) return "decoded payload re-encodes differently";
  }
  if (stats) *stats = whole.stats;
  return "";
}

}  // namespace mbot_test
