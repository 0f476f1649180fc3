#include "botlab/drivers/rplidar/protocol.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace botlab::rplidar {
namespace {

uint16_t u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
void put_u16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFF);
  p[1] = static_cast<uint8_t>(v >> 8);
}
uint32_t u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) | (static_cast<uint32_t>(p[2]) << 16) |
         (static_cast<uint32_t>(p[3]) << 24);
}
void put_u32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>((v >> (8 * i)) & 0xFF);
}

uint8_t xor_of(const uint8_t* p, size_t n) {
  uint8_t x = 0;
  for (size_t i = 0; i < n; ++i) x ^= p[i];
  return x;
}

bool has_payload(uint8_t cmd) { return (cmd & 0x80) != 0; }

}  // namespace

std::vector<uint8_t> encode_request(const Request& request) {
  std::vector<uint8_t> out{kSyncByte, request.command};
  if (!has_payload(request.command)) {
    if (!request.payload.empty()) {
      throw std::invalid_argument("rplidar request " + command_name(request.command) + " carries no payload");
    }
    return out;
  }
  if (request.payload.size() > 255) {
    throw std::invalid_argument("rplidar request payload longer than 255 bytes");
  }
  out.push_back(static_cast<uint8_t>(request.payload.size()));
  out.insert(out.end(), request.payload.begin(), request.payload.end());
  out.push_back(xor_of(out.data(), out.size()));
  return out;
}

std::vector<uint8_t> express_scan_request() { return encode_request({command::kExpressScan, {0, 0, 0, 0, 0}}); }

std::vector<uint8_t> set_motor_pwm_request(uint16_t pwm) {
  if (pwm > kMaxMotorPwm) pwm = kMaxMotorPwm;
  std::vector<uint8_t> payload(2);
  put_u16(payload.data(), pwm);
  return encode_request({command::kSetMotorPwm, payload});
}

std::vector<uint8_t> get_acc_board_flag_request() { return encode_request({command::kGetAccBoardFlag, {0, 0, 0, 0}}); }

std::string command_name(uint8_t cmd) {
  switch (cmd) {
    case command::kStop: return "STOP";
    case command::kScan: return "SCAN";
    case command::kForceScan: return "FORCE_SCAN";
    case command::kReset: return "RESET";
    case command::kGetInfo: return "GET_INFO";
    case command::kGetHealth: return "GET_HEALTH";
    case command::kGetSampleRate: return "GET_SAMPLERATE";
    case command::kExpressScan: return "EXPRESS_SCAN";
    case command::kSetMotorPwm: return "SET_MOTOR_PWM";
    case command::kGetAccBoardFlag: return "GET_ACC_BOARD_FLAG";
    default: {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02X", cmd);
      return buf;
    }
  }
}

void RequestParser::feed(const uint8_t* data, size_t len, std::vector<Request>& out) {
  stats_.bytes += len;
  buffer_.insert(buffer_.end(), data, data + len);
  size_t pos = 0;
  while (pos < buffer_.size()) {
    if (buffer_[pos] != kSyncByte) {
      ++stats_.skipped_bytes;
      ++pos;
      continue;
    }
    if (pos + 2 > buffer_.size()) break;
    const uint8_t cmd = buffer_[pos + 1];
    if (!has_payload(cmd)) {
      out.push_back({cmd, {}});
      ++stats_.requests;
      pos += 2;
      continue;
    }
    if (pos + 3 > buffer_.size()) break;
    const size_t size = buffer_[pos + 2];
    const size_t total = 3 + size + 1;
    if (pos + total > buffer_.size()) break;
    if (xor_of(&buffer_[pos], total - 1) != buffer_[pos + total - 1]) {
      ++stats_.bad_checksums;
      ++stats_.skipped_bytes;  // the A5: resume the hunt right after it
      ++pos;
      continue;
    }
    out.push_back({cmd, std::vector<uint8_t>(buffer_.begin() + static_cast<long>(pos + 3),
                                             buffer_.begin() + static_cast<long>(pos + 3 + size))});
    ++stats_.requests;
    pos += total;
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<long>(pos));
}

std::array<uint8_t, kDescriptorBytes> encode_descriptor(const Descriptor& d) {
  std::array<uint8_t, kDescriptorBytes> out{};
  out[0] = kSyncByte;
  out[1] = kDescriptorSync2;
  put_u32(&out[2], (d.length & 0x3FFFFFFFu) | (static_cast<uint32_t>(d.send_mode & 3u) << 30));
  out[6] = d.type;
  return out;
}

std::optional<Descriptor> decode_descriptor(const uint8_t* b) {
  if (b[0] != kSyncByte || b[1] != kDescriptorSync2) return std::nullopt;
  const uint32_t word = u32(b + 2);
  return Descriptor{word & 0x3FFFFFFFu, static_cast<uint8_t>(word >> 30), b[6]};
}

std::optional<Descriptor> standard_descriptor(uint8_t type) {
  switch (type) {
    case data_type::kDeviceInfo: return Descriptor{kDeviceInfoBytes, 0, type};
    case data_type::kHealth: return Descriptor{kHealthBytes, 0, type};
    case data_type::kSampleRate: return Descriptor{kSampleRateBytes, 0, type};
    case data_type::kAccBoardFlag: return Descriptor{kAccBoardFlagBytes, 0, type};
    case data_type::kMeasurement: return Descriptor{kNodeBytes, 1, type};
    case data_type::kCapsule: return Descriptor{kCapsuleBytes, 1, type};
    default: return std::nullopt;
  }
}

std::string DeviceInfo::serial_hex() const {
  std::string s;
  char buf[3];
  for (uint8_t b : serial) {
    std::snprintf(buf, sizeof buf, "%02X", b);
    s += buf;
  }
  return s;
}

std::string health_name(HealthStatus status) {
  switch (status) {
    case HealthStatus::kGood: return "good";
    case HealthStatus::kWarning: return "warning";
    case HealthStatus::kError: return "error";
  }
  return "unknown status " + std::to_string(static_cast<int>(status));
}

std::array<uint8_t, kDeviceInfoBytes> encode_device_info(const DeviceInfo& v) {
  std::array<uint8_t, kDeviceInfoBytes> out{};
  out[0] = v.model;
  out[1] = v.firmware_minor;
  out[2] = v.firmware_major;
  out[3] = v.hardware;
  for (size_t i = 0; i < 16; ++i) out[4 + i] = v.serial[i];
  return out;
}

DeviceInfo decode_device_info(const uint8_t* b) {
  DeviceInfo v;
  v.model = b[0];
  v.firmware_minor = b[1];
  v.firmware_major = b[2];
  v.hardware = b[3];
  for (size_t i = 0; i < 16; ++i) v.serial[i] = b[4 + i];
  return v;
}

std::array<uint8_t, kHealthBytes> encode_health(const DeviceHealth& v) {
  std::array<uint8_t, kHealthBytes> out{};
  out[0] = static_cast<uint8_t>(v.status);
  put_u16(&out[1], v.error_code);
  return out;
}

DeviceHealth decode_health(const uint8_t* b) { return {static_cast<HealthStatus>(b[0]), u16(b + 1)}; }

std::array<uint8_t, kSampleRateBytes> encode_sample_rate(const SampleRate& v) {
  std::array<uint8_t, kSampleRateBytes> out{};
  put_u16(&out[0], v.standard_us);
  put_u16(&out[2], v.express_us);
  return out;
}

SampleRate decode_sample_rate(const uint8_t* b) { return {u16(b), u16(b + 2)}; }

std::array<uint8_t, kAccBoardFlagBytes> encode_acc_board_flags(const AccBoardFlags& v) {
  std::array<uint8_t, kAccBoardFlagBytes> out{};
  put_u32(out.data(), v.flags);
  return out;
}

AccBoardFlags decode_acc_board_flags(const uint8_t* b) { return {u32(b)}; }

std::array<uint8_t, kNodeBytes> encode_node(const MeasurementNode& n) {
  if (n.quality > 63) throw std::invalid_argument("rplidar node quality above 63");
  if (n.angle_q6 > 0x7FFF) throw std::invalid_argument("rplidar node angle_q6 above 15 bits");
  std::array<uint8_t, kNodeBytes> out{};
  out[0] = static_cast<uint8_t>((n.quality << 2) | (n.start ? 0x01 : 0x02));
  put_u16(&out[1], static_cast<uint16_t>((n.angle_q6 << 1) | 1u));
  put_u16(&out[3], n.distance_q2);
  return out;
}

NodeCheck decode_node(const uint8_t* b, MeasurementNode& out) {
  const bool s = (b[0] & 0x01) != 0;
  const bool not_s = (b[0] & 0x02) != 0;
  if (s == not_s) return NodeCheck::kStartFlagsEqual;
  const uint16_t angle_word = u16(b + 1);
  if ((angle_word & 1u) == 0) return NodeCheck::kCheckBitClear;
  const uint16_t angle_q6 = static_cast<uint16_t>(angle_word >> 1);
  if (angle_q6 > kFullTurnQ6) return NodeCheck::kAngleBeyondFullTurn;
  out.start = s;
  out.quality = static_cast<uint8_t>(b[0] >> 2);
  out.angle_q6 = angle_q6;
  out.distance_q2 = u16(b + 3);
  return NodeCheck::kOk;
}

std::array<uint8_t, kCapsuleBytes> encode_capsule(const Capsule& c) {
  if (c.start_angle_q6 > 0x7FFF) throw std::invalid_argument("rplidar capsule angle above 15 bits");
  std::array<uint8_t, kCapsuleBytes> out{};
  put_u16(&out[2], static_cast<uint16_t>((c.start ? 0x8000u : 0u) | c.start_angle_q6));
  for (int i = 0; i < kCabinsPerCapsule; ++i) {
    const Cabin& cab = c.cabins[static_cast<size_t>(i)];
    uint8_t* p = &out[4 + 5 * static_cast<size_t>(i)];
    uint8_t low_nibbles[2];
    for (int k = 0; k < 2; ++k) {
      const uint16_t d = cab.distance_mm[static_cast<size_t>(k)];
      const int dt = cab.dtheta_q3[static_cast<size_t>(k)];
      if (d > 0x3FFF) throw std::invalid_argument("rplidar cabin distance above 14 bits");
      if (dt < -32 || dt > 31) throw std::invalid_argument("rplidar cabin dtheta outside -32..31");
      const unsigned bits6 = static_cast<unsigned>(dt) & 0x3Fu;
      put_u16(p + 2 * k, static_cast<uint16_t>((d << 2) | (bits6 >> 4)));
      low_nibbles[k] = static_cast<uint8_t>(bits6 & 0x0F);
    }
    p[4] = static_cast<uint8_t>(low_nibbles[0] | (low_nibbles[1] << 4));
  }
  const uint8_t sum = xor_of(&out[2], kCapsuleBytes - 2);
  out[0] = static_cast<uint8_t>(0xA0 | (sum & 0x0F));
  out[1] = static_cast<uint8_t>(0x50 | (sum >> 4));
  return out;
}

CapsuleCheck decode_capsule(const uint8_t* b, Capsule& out) {
  if ((b[0] & 0xF0) != 0xA0 || (b[1] & 0xF0) != 0x50) return CapsuleCheck::kBadSync;
  const uint8_t sum = static_cast<uint8_t>((b[0] & 0x0F) | ((b[1] & 0x0F) << 4));
  if (xor_of(b + 2, kCapsuleBytes - 2) != sum) return CapsuleCheck::kBadChecksum;
  const uint16_t word = u16(b + 2);
  const uint16_t angle = static_cast<uint16_t>(word & 0x7FFF);
  if (angle > kFullTurnQ6) return CapsuleCheck::kAngleBeyondFullTurn;
  out.start = (word & 0x8000) != 0;
  out.start_angle_q6 = angle;
  for (int i = 0; i < kCabinsPerCapsule; ++i) {
    const uint8_t* p = b + 4 + 5 * i;
    Cabin& cab = out.cabins[static_cast<size_t>(i)];
    for (int k = 0; k < 2; ++k) {
      const uint16_t w = u16(p + 2 * k);
      const unsigned nibble = k == 0 ? (p[4] & 0x0Fu) : (p[4] >> 4);
      const unsigned bits6 = ((w & 3u) << 4) | nibble;
      cab.distance_mm[static_cast<size_t>(k)] = static_cast<uint16_t>(w >> 2);
      cab.dtheta_q3[static_cast<size_t>(k)] =
          static_cast<int8_t>(bits6 >= 32 ? static_cast<int>(bits6) - 64 : static_cast<int>(bits6));
    }
  }
  return CapsuleCheck::kOk;
}

uint32_t angle_diff_q6(uint16_t from_q6, uint16_t to_q6) {
  return from_q6 <= to_q6 ? static_cast<uint32_t>(to_q6 - from_q6)
                          : static_cast<uint32_t>(kFullTurnQ6 + to_q6 - from_q6);
}

std::array<ExpressSample, kSamplesPerCapsule> capsule_samples(const Capsule& c, uint16_t next_start_angle_q6) {
  const double start_deg = c.start_angle_q6 / 64.0;
  const double step_deg = angle_diff_q6(c.start_angle_q6, next_start_angle_q6) / 64.0 / kSamplesPerCapsule;
  const auto wrap = [](double a) {
    a = std::fmod(a, 360.0);
    return a < 0 ? a + 360.0 : a;
  };
  std::array<ExpressSample, kSamplesPerCapsule> out{};
  for (int k = 0; k < kSamplesPerCapsule; ++k) {
    const Cabin& cab = c.cabins[static_cast<size_t>(k / 2)];
    const double raw = start_deg + step_deg * k;
    ExpressSample& s = out[static_cast<size_t>(k)];
    s.raw_angle_deg = wrap(raw);
    s.angle_deg = wrap(raw - cab.dtheta_q3[static_cast<size_t>(k % 2)] / 8.0);
    s.distance_mm = cab.distance_mm[static_cast<size_t>(k % 2)];
  }
  return out;
}

}  // namespace botlab::rplidar
