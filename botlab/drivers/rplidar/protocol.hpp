#pragma once
// The Slamtec RPLidar A1/A2 serial protocol, written from Slamtec's published "Interface
// Protocol and Application Notes": request packets, response descriptors and the data packets of
// GET_INFO, GET_HEALTH, GET_SAMPLERATE, GET_ACC_BOARD_FLAG, SCAN (5-byte measurement nodes) and
// EXPRESS_SCAN (legacy 84-byte capsules). Both directions are encoded and decoded here, so the
// driver and the emulated device share one definition. No I/O, no LCM.
//
// Byte layouts (multi-byte fields little-endian):
//   request      A5 cmd                                (commands without payload)
//                A5 cmd size payload[size] checksum    (cmd >= 0x80; checksum = XOR of every
//                                                       byte before it, A5 included)
//   descriptor   A5 5A len[0..2] (len[3] & 0x3F | mode << 6) type
//                (30-bit packet length, 2-bit send mode: 0 one packet, 1 packets until STOP)
//   node         b0 = quality << 2 | !S << 1 | S; u16 = angle_q6 << 1 | C (C = 1); u16 distance_q2
//   capsule      b0 = 0xA0 | checksum & 0x0F; b1 = 0x50 | checksum >> 4;
//                u16 = S << 15 | start_angle_q6; 16 cabins of 5 bytes:
//                u16 = distance1_mm << 2 | dtheta1[5:4]; u16 = distance2_mm << 2 | dtheta2[5:4];
//                b4 = dtheta2[3:0] << 4 | dtheta1[3:0]
//                (checksum = XOR of bytes 2..83; dtheta 6-bit two's complement, 1/8 degree)
// Angles are in degrees clockwise seen from above (the RPLidar's own convention), q6 = 1/64 deg;
// distances q2 = 1/4 mm (nodes) or mm (capsules); 0 = no measurement.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace botlab::rplidar {

// Request command bytes.
namespace command {
inline constexpr uint8_t kStop = 0x25;
inline constexpr uint8_t kScan = 0x20;
inline constexpr uint8_t kForceScan = 0x21;
inline constexpr uint8_t kReset = 0x40;
inline constexpr uint8_t kGetInfo = 0x50;
inline constexpr uint8_t kGetHealth = 0x52;
inline constexpr uint8_t kGetSampleRate = 0x59;
inline constexpr uint8_t kExpressScan = 0x82;      // payload: working mode (0) + 4 reserved bytes
inline constexpr uint8_t kSetMotorPwm = 0xF0;      // payload: u16 PWM 0..1023 (A2 and later)
inline constexpr uint8_t kGetAccBoardFlag = 0xFF;  // payload: u32 reserved (0)
}  // namespace command

// Response data types (the descriptor's last byte).
namespace data_type {
inline constexpr uint8_t kDeviceInfo = 0x04;
inline constexpr uint8_t kHealth = 0x06;
inline constexpr uint8_t kSampleRate = 0x15;
inline constexpr uint8_t kMeasurement = 0x81;  // SCAN / FORCE_SCAN nodes
inline constexpr uint8_t kCapsule = 0x82;      // EXPRESS_SCAN legacy capsules
inline constexpr uint8_t kAccBoardFlag = 0xFF;
}  // namespace data_type

inline constexpr uint8_t kSyncByte = 0xA5;
inline constexpr uint8_t kDescriptorSync2 = 0x5A;
inline constexpr size_t kDescriptorBytes = 7;
inline constexpr size_t kNodeBytes = 5;
inline constexpr size_t kCapsuleBytes = 84;
inline constexpr size_t kDeviceInfoBytes = 20;
inline constexpr size_t kHealthBytes = 3;
inline constexpr size_t kSampleRateBytes = 4;
inline constexpr size_t kAccBoardFlagBytes = 4;
inline constexpr int kCabinsPerCapsule = 16;
inline constexpr int kSamplesPerCapsule = 32;
inline constexpr uint16_t kFullTurnQ6 = 360 * 64;  // 23040
inline constexpr uint16_t kMaxMotorPwm = 1023;
inline constexpr uint16_t kDefaultMotorPwm = 660;  // Slamtec's documented default duty

// ---- requests ----

struct Request {
  uint8_t command = 0;
  std::vector<uint8_t> payload;  // empty for commands below 0x80
};

// The bytes of a request. Commands >= 0x80 carry a size byte, the payload (<= 255 bytes) and
// the checksum; the others carry nothing (a payload given to them throws std::invalid_argument).
std::vector<uint8_t> encode_request(const Request& request);
std::vector<uint8_t> express_scan_request();               // working mode 0 (legacy capsules)
std::vector<uint8_t> set_motor_pwm_request(uint16_t pwm);  // pwm clamped to kMaxMotorPwm
std::vector<uint8_t> get_acc_board_flag_request();
std::string command_name(uint8_t command);  // "SCAN", ..., or "0x3C"

struct RequestParserStats {
  uint64_t bytes = 0;
  uint64_t requests = 0;
  uint64_t skipped_bytes = 0;  // not the start of a request (no A5 where one was due)
  uint64_t bad_checksums = 0;  // requests with payload whose checksum did not match (dropped)
};

// The device end: turns host bytes into requests. Garbage before an A5 is skipped and counted;
// a payload request with a wrong checksum is dropped, and parsing resumes after its A5.
class RequestParser {
 public:
  void feed(const uint8_t* data, size_t len, std::vector<Request>& out);
  const RequestParserStats& stats() const { return stats_; }
  void clear() { buffer_.clear(); }

 private:
  std::vector<uint8_t> buffer_;
  RequestParserStats stats_;
};

// ---- response descriptors ----

struct Descriptor {
  uint32_t length = 0;    // bytes per data packet (30 bits)
  uint8_t send_mode = 0;  // 0: a single packet, 1: packets until the next request
  uint8_t type = 0;
  bool operator==(const Descriptor& o) const {
    return length == o.length && send_mode == o.send_mode && type == o.type;
  }
};

std::array<uint8_t, kDescriptorBytes> encode_descriptor(const Descriptor& d);
// nullopt when the two sync bytes are not A5 5A.
std::optional<Descriptor> decode_descriptor(const uint8_t* bytes);
// The descriptor a device sends for a data type (its length and mode), nullopt for unknown types.
std::optional<Descriptor> standard_descriptor(uint8_t type);

// ---- single-packet responses ----

struct DeviceInfo {
  uint8_t model = 0;
  uint8_t firmware_minor = 0;
  uint8_t firmware_major = 0;
  uint8_t hardware = 0;
  std::array<uint8_t, 16> serial{};
  std::string serial_hex() const;  // 32 upper-case hex digits
  bool operator==(const DeviceInfo& o) const {
    return model == o.model && firmware_minor == o.firmware_minor && firmware_major == o.firmware_major &&
           hardware == o.hardware && serial == o.serial;
  }
};

enum class HealthStatus : uint8_t { kGood = 0, kWarning = 1, kError = 2 };
std::string health_name(HealthStatus status);

struct DeviceHealth {
  HealthStatus status = HealthStatus::kGood;  // decoded values above 2 are kept as they are
  uint16_t error_code = 0;
  bool operator==(const DeviceHealth& o) const { return status == o.status && error_code == o.error_code; }
};

struct SampleRate {
  uint16_t standard_us = 0;  // one sample in SCAN mode [us]
  uint16_t express_us = 0;   // one sample in EXPRESS_SCAN mode [us]
  bool operator==(const SampleRate& o) const { return standard_us == o.standard_us && express_us == o.express_us; }
};

struct AccBoardFlags {
  uint32_t flags = 0;
  bool motor_pwm_supported() const { return (flags & 1u) != 0; }
  bool operator==(const AccBoardFlags& o) const { return flags == o.flags; }
};

std::array<uint8_t, kDeviceInfoBytes> encode_device_info(const DeviceInfo& v);
DeviceInfo decode_device_info(const uint8_t* bytes);
std::array<uint8_t, kHealthBytes> encode_health(const DeviceHealth& v);
DeviceHealth decode_health(const uint8_t* bytes);
std::array<uint8_t, kSampleRateBytes> encode_sample_rate(const SampleRate& v);
SampleRate decode_sample_rate(const uint8_t* bytes);
std::array<uint8_t, kAccBoardFlagBytes> encode_acc_board_flags(const AccBoardFlags& v);
AccBoardFlags decode_acc_board_flags(const uint8_t* bytes);

// ---- SCAN measurement nodes ----

struct MeasurementNode {
  bool start = false;        // S: the first node of a new revolution
  uint8_t quality = 0;       // 6 bits
  uint16_t angle_q6 = 0;     // [1/64 deg] clockwise, 15 bits
  uint16_t distance_q2 = 0;  // [1/4 mm], 0 = no measurement
  bool operator==(const MeasurementNode& o) const {
    return start == o.start && quality == o.quality && angle_q6 == o.angle_q6 && distance_q2 == o.distance_q2;
  }
};

enum class NodeCheck { kOk, kStartFlagsEqual, kCheckBitClear, kAngleBeyondFullTurn };

// quality above 63 and angle_q6 above 32767 throw std::invalid_argument.
std::array<uint8_t, kNodeBytes> encode_node(const MeasurementNode& node);
// Decodes and checks one node: S and !S must differ, C must be 1, the angle within 0..360 deg.
NodeCheck decode_node(const uint8_t* bytes, MeasurementNode& out);

// ---- EXPRESS_SCAN legacy capsules ----

struct Cabin {
  std::array<uint16_t, 2> distance_mm{};  // 14 bits each, 0 = no measurement
  std::array<int8_t, 2> dtheta_q3{};      // angle compensation [1/8 deg], -32..31
};

struct Capsule {
  bool start = false;           // S: first capsule after the request (or a restart of the data)
  uint16_t start_angle_q6 = 0;  // [1/64 deg], 15 bits: the angle of the first sample
  std::array<Cabin, kCabinsPerCapsule> cabins{};
};

enum class CapsuleCheck { kOk, kBadSync, kBadChecksum, kAngleBeyondFullTurn };

// distance_mm above 16383, dtheta_q3 outside -32..31 or start_angle_q6 above 32767 throw
// std::invalid_argument.
std::array<uint8_t, kCapsuleBytes> encode_capsule(const Capsule& capsule);
CapsuleCheck decode_capsule(const uint8_t* bytes, Capsule& out);

struct ExpressSample {
  double angle_deg = 0.0;      // compensated, in [0, 360)
  double raw_angle_deg = 0.0;  // interpolated before compensation, in [0, 360)
  uint16_t distance_mm = 0;
};

// Forward angular distance from a to b in [0, 360) degrees, in q6 (the protocol's AngleDiff).
uint32_t angle_diff_q6(uint16_t from_q6, uint16_t to_q6);

// The 32 samples of `capsule` in measurement order (cabin 0 distance 1 first). Sample k's angle
// is w_i + AngleDiff(w_i, w_i+1) * k / 32 - dtheta_k, w_i this capsule's start angle and w_i+1
// the next capsule's (the protocol's formula; k counts from 0, so sample 0 lies at w_i).
std::array<ExpressSample, kSamplesPerCapsule> capsule_samples(const Capsule& capsule, uint16_t next_start_angle_q6);

}  // namespace botlab::rplidar
