// Message payloads: the documented little-endian layout of every type, round trips through
// frames and the parser, and refusal of wrong lengths, non-finite floats and out-of-range fields.
#include "mbot_protocol/messages.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>

#include "mbot_protocol/topics.h"
#include "protocol_test_support.hpp"

namespace {

using mbot_test::Bytes;

// An independent little-endian writer: the layout as README.md documents it, field by field.
class Wire {
 public:
  Wire& u8(uint8_t v) {
    bytes_.push_back(v);
    return *this;
  }
  Wire& u16(uint16_t v) { return uint(v, 2); }
  Wire& u32(uint32_t v) { return uint(v, 4); }
  Wire& u64(uint64_t v) { return uint(v, 8); }
  Wire& i32(int32_t v) { return uint(static_cast<uint32_t>(v), 4); }
  Wire& i64(int64_t v) { return uint(static_cast<uint64_t>(v), 8); }
  Wire& f32(float v) {
    uint32_t bits;
    std::memcpy(&bits, &v, 4);
    return u32(bits);
  }
  Wire& f32s(const float* v, int n) {
    for (int i = 0; i < n; ++i) f32(v[i]);
    return *this;
  }
  Wire& fits(const mbot_msg_wheel_fits_t& w) {
    return f32(w.forward.slope).f32(w.forward.intercept_mps).f32(w.backward.slope).f32(w.backward.intercept_mps);
  }
  operator Bytes() const { return bytes_; }

 private:
  Wire& uint(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<uint8_t>(v >> (8 * i)));
    return *this;
  }
  Bytes bytes_;
};

mbot_msg_wheel_fits_t fits(float fs, float fi, float bs, float bi) {
  mbot_msg_wheel_fits_t w;
  w.forward = {fs, fi};
  w.backward = {bs, bi};
  return w;
}

// Per message type: codec, a sample with a distinct value in every field (extremes included,
// so swapped, truncated or sign-mangled fields show), its expected wire bytes, and the floats
// that must be finite.
#define MESSAGE_TRAITS(Name, name, TOPIC, BYTES)                                                           \
  struct Name {                                                                                            \
    using Msg = mbot_msg_##name##_t;                                                                       \
    static constexpr uint16_t kTopic = TOPIC;                                                              \
    static constexpr size_t kBytes = BYTES;                                                                \
    static size_t encode(const Msg* m, uint8_t* b, size_t c) { return mbot_msg_##name##_encode(m, b, c); } \
    static mbot_proto_status_t decode(const uint8_t* b, size_t n, Msg* m) {                                \
      return mbot_msg_##name##_decode(b, n, m);                                                            \
    }                                                                                                      \
    static Msg sample();                                                                                   \
    static Bytes wire(const Msg& m);                                                                       \
    static std::vector<float*> floats(Msg& m);                                                             \
  }

MESSAGE_TRAITS(Timesync, timesync, MBOT_TOPIC_TIMESYNC, MBOT_MSG_TIMESYNC_BYTES);
MESSAGE_TRAITS(Odometry, odometry, MBOT_TOPIC_ODOMETRY, MBOT_MSG_ODOMETRY_BYTES);
MESSAGE_TRAITS(ResetOdometry, reset_odometry, MBOT_TOPIC_RESET_ODOMETRY, MBOT_MSG_RESET_ODOMETRY_BYTES);
MESSAGE_TRAITS(VelocityCmd, velocity_cmd, MBOT_TOPIC_VELOCITY_CMD, MBOT_MSG_VELOCITY_CMD_BYTES);
MESSAGE_TRAITS(Imu, imu, MBOT_TOPIC_IMU, MBOT_MSG_IMU_BYTES);
MESSAGE_TRAITS(Encoders, encoders, MBOT_TOPIC_ENCODERS, MBOT_MSG_ENCODERS_BYTES);
MESSAGE_TRAITS(WheelDutyCmd, wheel_duty_cmd, MBOT_TOPIC_WHEEL_DUTY_CMD, MBOT_MSG_WHEEL_DUTY_CMD_BYTES);
MESSAGE_TRAITS(WheelSpeedCmd, wheel_speed_cmd, MBOT_TOPIC_WHEEL_SPEED_CMD, MBOT_MSG_WHEEL_SPEED_CMD_BYTES);
MESSAGE_TRAITS(CalibRequest, calib_request, MBOT_TOPIC_CALIB_REQUEST, MBOT_MSG_CALIB_REQUEST_BYTES);
MESSAGE_TRAITS(CalibData, calib_data, MBOT_TOPIC_CALIB_DATA, MBOT_MSG_CALIB_DATA_BYTES);
MESSAGE_TRAITS(CalibWrite, calib_write, MBOT_TOPIC_CALIB_WRITE, MBOT_MSG_CALIB_WRITE_BYTES);
MESSAGE_TRAITS(Status, status, MBOT_TOPIC_STATUS, MBOT_MSG_STATUS_BYTES);
MESSAGE_TRAITS(BootBanner, boot_banner, MBOT_TOPIC_BOOT_BANNER, MBOT_MSG_BOOT_BANNER_BYTES);

constexpr int64_t kI64Min = std::numeric_limits<int64_t>::min();
constexpr int64_t kI64Max = std::numeric_limits<int64_t>::max();

Timesync::Msg Timesync::sample() { return {1'700'000'000'123'456}; }
Bytes Timesync::wire(const Msg& m) { return Wire().i64(m.utime_us); }
std::vector<float*> Timesync::floats(Msg&) { return {}; }

Odometry::Msg Odometry::sample() { return {0x0102030405060708, 1.0f, -0.0f, 3.14159f}; }
Bytes Odometry::wire(const Msg& m) { return Wire().i64(m.utime_us).f32(m.x_m).f32(m.y_m).f32(m.theta_rad); }
std::vector<float*> Odometry::floats(Msg& m) { return {&m.x_m, &m.y_m, &m.theta_rad}; }

ResetOdometry::Msg ResetOdometry::sample() { return {-2.5f, 1e-40f /* subnormal */, FLT_MAX}; }
Bytes ResetOdometry::wire(const Msg& m) { return Wire().f32(m.x_m).f32(m.y_m).f32(m.theta_rad); }
std::vector<float*> ResetOdometry::floats(Msg& m) { return {&m.x_m, &m.y_m, &m.theta_rad}; }

VelocityCmd::Msg VelocityCmd::sample() { return {-1, 0.25f, -1.5f}; }
Bytes VelocityCmd::wire(const Msg& m) { return Wire().i64(m.utime_us).f32(m.trans_v_mps).f32(m.angular_v_radps); }
std::vector<float*> VelocityCmd::floats(Msg& m) { return {&m.trans_v_mps, &m.angular_v_radps}; }

Imu::Msg Imu::sample() {
  return {kI64Max, {0.1f, -0.2f, 0.3f}, {9.81f, -0.5f, 0.02f}, {20.0f, -30.0f, 40.5f}, {0.01f, -0.02f, 1.57f}, 31.5f};
}
Bytes Imu::wire(const Msg& m) {
  return Wire()
      .i64(m.utime_us)
      .f32s(m.gyro_radps, 3)
      .f32s(m.accel_mps2, 3)
      .f32s(m.mag_ut, 3)
      .f32s(m.tb_angles_rad, 3)
      .f32(m.temp_c);
}
std::vector<float*> Imu::floats(Msg& m) {
  std::vector<float*> f;
  for (float* v : {m.gyro_radps, m.accel_mps2, m.mag_ut, m.tb_angles_rad}) {
    for (int i = 0; i < 3; ++i) f.push_back(v + i);
  }
  f.push_back(&m.temp_c);
  return f;
}

Encoders::Msg Encoders::sample() {
  return {42, kI64Min, kI64Max, std::numeric_limits<int32_t>::min(), 12345, std::numeric_limits<uint32_t>::max()};
}
Bytes Encoders::wire(const Msg& m) {
  return Wire()
      .i64(m.utime_us)
      .i64(m.left_ticks)
      .i64(m.right_ticks)
      .i32(m.left_delta_ticks)
      .i32(m.right_delta_ticks)
      .u32(m.delta_time_us);
}
std::vector<float*> Encoders::floats(Msg&) { return {}; }

WheelDutyCmd::Msg WheelDutyCmd::sample() { return {7, -1.0f, 1.0f}; }
Bytes WheelDutyCmd::wire(const Msg& m) { return Wire().i64(m.utime_us).f32(m.left_duty).f32(m.right_duty); }
std::vector<float*> WheelDutyCmd::floats(Msg& m) { return {&m.left_duty, &m.right_duty}; }

WheelSpeedCmd::Msg WheelSpeedCmd::sample() { return {8, 0.5f, -0.45f}; }
Bytes WheelSpeedCmd::wire(const Msg& m) { return Wire().i64(m.utime_us).f32(m.left_mps).f32(m.right_mps); }
std::vector<float*> WheelSpeedCmd::floats(Msg& m) { return {&m.left_mps, &m.right_mps}; }

CalibRequest::Msg CalibRequest::sample() { return {0xBEEF}; }
Bytes CalibRequest::wire(const Msg& m) { return Wire().u16(m.request_id); }
std::vector<float*> CalibRequest::floats(Msg&) { return {}; }

std::vector<float*> fit_floats(mbot_msg_wheel_fits_t& l, mbot_msg_wheel_fits_t& r) {
  return {&l.forward.slope, &l.forward.intercept_mps, &l.backward.slope, &l.backward.intercept_mps,
          &r.forward.slope, &r.forward.intercept_mps, &r.backward.slope, &r.backward.intercept_mps};
}

CalibData::Msg CalibData::sample() {
  return {513,
          MBOT_CALIB_SOURCE_STORED,
          MBOT_CALIB_WRITE_STORAGE_FAILED,
          fits(0.9977f, -0.07f, 0.9901f, 0.071f),
          fits(0.97f, -0.0633f, 0.96f, 0.064f),
          MBOT_CALIB_VALID_LEFT_FORWARD | MBOT_CALIB_VALID_RIGHT_BACKWARD};
}
Bytes CalibData::wire(const Msg& m) {
  return Wire().u16(m.request_id).u8(m.source).u8(m.write_result).fits(m.left).fits(m.right).u8(m.valid_mask);
}
std::vector<float*> CalibData::floats(Msg& m) { return fit_floats(m.left, m.right); }

CalibWrite::Msg CalibWrite::sample() {
  return {0xFFFF, fits(1.1f, -0.1f, 1.2f, 0.11f), fits(1.3f, -0.12f, 1.4f, 0.13f)};
}
Bytes CalibWrite::wire(const Msg& m) { return Wire().u16(m.request_id).fits(m.left).fits(m.right); }
std::vector<float*> CalibWrite::floats(Msg& m) { return fit_floats(m.left, m.right); }

Status::Msg Status::sample() {
  Msg m;
  m.utime_us = 1'700'000'000'000'001;
  m.uptime_us = 0xFEDCBA9876543210ull;
  m.loop_period_us = 10'000;
  m.loop_period_max_us = 10'250;
  m.exec_time_max_us = 812;
  m.exec_time_max_cycles = 101'500;
  m.loop_overruns = 3;
  m.rx = {11, 12, 13, 14, 15, 16};
  m.command_timeouts = 17;
  m.imu_errors = 0xFFFFFFFFu;
  m.fw_version_major = 1;
  m.fw_version_minor = 2;
  m.fw_version_patch = 255;
  m.protocol_version = MBOT_PROTOCOL_VERSION;
  m.calib_source = MBOT_CALIB_SOURCE_STORED;
  m.calib_valid = true;
  m.time_synced = false;
  m.imu_kind = MBOT_IMU_KIND_BHI160B;
  m.imu_load = 5;
  return m;
}
Bytes Status::wire(const Msg& m) {
  return Wire()
      .i64(m.utime_us)
      .u64(m.uptime_us)
      .u32(m.loop_period_us)
      .u32(m.loop_period_max_us)
      .u32(m.exec_time_max_us)
      .u32(m.exec_time_max_cycles)
      .u32(m.loop_overruns)
      .u32(m.rx.skipped_bytes)
      .u32(m.rx.bad_length_checksum)
      .u32(m.rx.oversize)
      .u32(m.rx.bad_payload_checksum)
      .u32(m.rx.unknown_topic)
      .u32(m.rx.decode_failures)
      .u32(m.command_timeouts)
      .u32(m.imu_errors)
      .u8(m.fw_version_major)
      .u8(m.fw_version_minor)
      .u8(m.fw_version_patch)
      .u8(m.protocol_version)
      .u8(m.calib_source)
      .u8(m.calib_valid ? 1 : 0)
      .u8(m.time_synced ? 1 : 0)
      .u8(m.imu_kind)
      .u8(m.imu_load);
}
std::vector<float*> Status::floats(Msg&) { return {}; }

BootBanner::Msg BootBanner::sample() {
  Msg m{};
  m.protocol_version = MBOT_PROTOCOL_VERSION;
  m.fw_version_major = 0;
  m.fw_version_minor = 1;
  m.fw_version_patch = 7;
  std::strcpy(m.text, "mbot-botlab 0.1.7 rp2040");
  return m;
}
Bytes BootBanner::wire(const Msg& m) {
  Wire w;
  w.u8(m.protocol_version).u8(m.fw_version_major).u8(m.fw_version_minor).u8(m.fw_version_patch);
  for (char c : m.text) w.u8(static_cast<uint8_t>(c));
  return w;
}
std::vector<float*> BootBanner::floats(Msg&) { return {}; }

template <class T>
class MessageCodec : public ::testing::Test {};

using AllMessages = ::testing::Types<Timesync, Odometry, ResetOdometry, VelocityCmd, Imu, Encoders, WheelDutyCmd,
                                     WheelSpeedCmd, CalibRequest, CalibData, CalibWrite, Status, BootBanner>;
TYPED_TEST_SUITE(MessageCodec, AllMessages);

TYPED_TEST(MessageCodec, EncodesTheDocumentedLayout) {
  using T = TypeParam;
  const auto msg = T::sample();
  ASSERT_EQ(T::wire(msg).size(), T::kBytes);
  ASSERT_LE(T::kBytes, MBOT_MSG_MAX_PAYLOAD_BYTES);
  Bytes buf(T::kBytes + 5, 0xA5);
  ASSERT_EQ(T::encode(&msg, buf.data(), buf.size()), T::kBytes);
  EXPECT_EQ(Bytes(buf.begin(), buf.begin() + T::kBytes), T::wire(msg));
  EXPECT_EQ(Bytes(buf.begin() + T::kBytes, buf.end()), Bytes(5, 0xA5)) << "wrote past the payload";
  EXPECT_TRUE(mbot_topic_is_known(T::kTopic));
}

TYPED_TEST(MessageCodec, RoundTripsThroughAFrameAndTheParser) {
  using T = TypeParam;
  const auto msg = T::sample();
  Bytes payload(T::kBytes);
  ASSERT_EQ(T::encode(&msg, payload.data(), payload.size()), T::kBytes);
  const Bytes stream = mbot_test::make_frame(T::kTopic, payload);
  mbot_parser_t parser;
  mbot_parser_init(&parser);
  const auto frames = mbot_test::feed_all(parser, stream);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].topic, T::kTopic);
  typename T::Msg out;
  ASSERT_EQ(T::decode(frames[0].payload.data(), frames[0].payload.size(), &out), MBOT_PROTO_OK);
  EXPECT_EQ(T::wire(out), T::wire(msg)) << "every field survives, bit for bit";
}

TYPED_TEST(MessageCodec, RefusesWrongLengthsAndLeavesTheMessageAlone) {
  using T = TypeParam;
  const auto msg = T::sample();
  const Bytes junk(T::kBytes + 1, 0x11);
  for (size_t len : {size_t{0}, T::kBytes - 1, T::kBytes + 1}) {
    auto out = msg;
    EXPECT_EQ(T::decode(junk.data(), len, &out), MBOT_PROTO_ERR_LENGTH) << "length " << len;
    EXPECT_EQ(T::wire(out), T::wire(msg));
  }
}

TYPED_TEST(MessageCodec, RefusesNullAndShortBuffersWithoutWriting) {
  using T = TypeParam;
  const auto msg = T::sample();
  Bytes buf(T::kBytes, 0x5A);
  EXPECT_EQ(T::encode(&msg, buf.data(), T::kBytes - 1), 0u);
  EXPECT_EQ(buf, Bytes(T::kBytes, 0x5A));
  EXPECT_EQ(T::encode(nullptr, buf.data(), buf.size()), 0u);
  EXPECT_EQ(T::encode(&msg, nullptr, buf.size()), 0u);
  auto out = msg;
  EXPECT_EQ(T::decode(nullptr, T::kBytes, &out), MBOT_PROTO_ERR_NULL);
  EXPECT_EQ(T::decode(buf.data(), buf.size(), nullptr), MBOT_PROTO_ERR_NULL);
}

TYPED_TEST(MessageCodec, RefusesNonFiniteFloatsBothWays) {
  using T = TypeParam;
  const auto good = T::sample();
  auto probe = good;
  const size_t n = T::floats(probe).size();
  for (size_t i = 0; i < n; ++i) {
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                      -std::numeric_limits<float>::infinity()}) {
      auto msg = good;
      *T::floats(msg)[i] = bad;
      Bytes buf(T::kBytes);
      EXPECT_EQ(T::encode(&msg, buf.data(), buf.size()), 0u) << "float " << i;
      const Bytes wire = T::wire(msg);
      auto out = good;
      EXPECT_EQ(T::decode(wire.data(), wire.size(), &out), MBOT_PROTO_ERR_NONFINITE) << "float " << i;
      EXPECT_EQ(T::wire(out), T::wire(good));
    }
  }
}

// ---- field rules beyond finiteness ----

template <class T>
mbot_proto_status_t decode_wire(const typename T::Msg& m) {
  const Bytes w = T::wire(m);
  typename T::Msg out;
  return T::decode(w.data(), w.size(), &out);
}

TEST(MessageRules, DutiesMustLieInMinusOneToOne) {
  auto m = WheelDutyCmd::sample();
  Bytes buf(WheelDutyCmd::kBytes);
  for (float duty : {1.0001f, -1.0001f, 3.0f}) {
    m.left_duty = duty;
    EXPECT_EQ(mbot_msg_wheel_duty_cmd_encode(&m, buf.data(), buf.size()), 0u);
    EXPECT_EQ(decode_wire<WheelDutyCmd>(m), MBOT_PROTO_ERR_RANGE);
  }
  m.left_duty = -1.0f;
  m.right_duty = 1.0f;
  EXPECT_EQ(decode_wire<WheelDutyCmd>(m), MBOT_PROTO_OK);
}

TEST(MessageRules, BoolBytesMustBeZeroOrOne) {
  const Bytes good = Status::wire(Status::sample());
  for (size_t at : {Status::kBytes - 4, Status::kBytes - 3}) {  // calib_valid, time_synced
    Bytes bad = good;
    bad[at] = 2;
    mbot_msg_status_t out;
    EXPECT_EQ(mbot_msg_status_decode(bad.data(), bad.size(), &out), MBOT_PROTO_ERR_RANGE);
  }
}

TEST(MessageRules, EnumsMustBeOneOfTheirValues) {
  Bytes status = Status::wire(Status::sample());
  status[Status::kBytes - 5] = 2;  // calib_source
  mbot_msg_status_t st;
  EXPECT_EQ(mbot_msg_status_decode(status.data(), status.size(), &st), MBOT_PROTO_ERR_RANGE);
  for (const auto& [at, value] : {std::pair{Status::kBytes - 2, 3}, {Status::kBytes - 1, 9}}) {
    Bytes imu = Status::wire(Status::sample());  // imu_kind 0..2, imu_load 0..8
    imu[at] = static_cast<uint8_t>(value);
    EXPECT_EQ(mbot_msg_status_decode(imu.data(), imu.size(), &st), MBOT_PROTO_ERR_RANGE);
  }
  auto bad_source = Status::sample();
  bad_source.calib_source = 7;
  Bytes buf(Status::kBytes);
  EXPECT_EQ(mbot_msg_status_encode(&bad_source, buf.data(), buf.size()), 0u);

  auto data = CalibData::sample();
  data.write_result = 4;
  EXPECT_EQ(decode_wire<CalibData>(data), MBOT_PROTO_ERR_RANGE);
  data = CalibData::sample();
  data.source = 2;
  EXPECT_EQ(decode_wire<CalibData>(data), MBOT_PROTO_ERR_RANGE);
}

TEST(MessageRules, CalibrationValidMaskHasOnlyItsFourBits) {
  auto m = CalibData::sample();
  m.valid_mask = MBOT_CALIB_VALID_ALL;
  EXPECT_EQ(decode_wire<CalibData>(m), MBOT_PROTO_OK);
  m.valid_mask = 0x10;
  EXPECT_EQ(decode_wire<CalibData>(m), MBOT_PROTO_ERR_RANGE);
  Bytes buf(CalibData::kBytes);
  EXPECT_EQ(mbot_msg_calib_data_encode(&m, buf.data(), buf.size()), 0u);
}

TEST(MessageRules, BannerTextIsPrintableTerminatedAndPadded) {
  auto m = BootBanner::sample();
  EXPECT_EQ(decode_wire<BootBanner>(m), MBOT_PROTO_OK);

  auto full = m;  // 32 characters, no room for the NUL
  std::memset(full.text, 'x', sizeof full.text);
  Bytes buf(BootBanner::kBytes);
  EXPECT_EQ(mbot_msg_boot_banner_encode(&full, buf.data(), buf.size()), 0u);
  EXPECT_EQ(decode_wire<BootBanner>(full), MBOT_PROTO_ERR_RANGE);

  auto control = m;
  control.text[3] = '\n';
  EXPECT_EQ(mbot_msg_boot_banner_encode(&control, buf.data(), buf.size()), 0u);
  EXPECT_EQ(decode_wire<BootBanner>(control), MBOT_PROTO_ERR_RANGE);

  auto junk_after = m;  // bytes after the NUL are not sent, and not accepted
  junk_after.text[sizeof junk_after.text - 1] = 'z';
  EXPECT_EQ(decode_wire<BootBanner>(junk_after), MBOT_PROTO_ERR_RANGE);
  ASSERT_EQ(mbot_msg_boot_banner_encode(&junk_after, buf.data(), buf.size()), BootBanner::kBytes);
  EXPECT_EQ(buf, BootBanner::wire(m));

  auto empty = m;
  std::memset(empty.text, 0, sizeof empty.text);
  EXPECT_EQ(decode_wire<BootBanner>(empty), MBOT_PROTO_OK);
}

TEST(MessageRules, StatusStringsExist) {
  for (auto st :
       {MBOT_PROTO_OK, MBOT_PROTO_ERR_NULL, MBOT_PROTO_ERR_LENGTH, MBOT_PROTO_ERR_NONFINITE, MBOT_PROTO_ERR_RANGE}) {
    EXPECT_STRNE(mbot_proto_status_str(st), "unknown status");
  }
}

}  // namespace

TEST(ImuNames, EveryKindAndLoadValueHasItsOwnName) {
  std::set<std::string> kinds, loads;
  for (uint8_t k = 0; k <= MBOT_IMU_KIND_BHI160B; ++k) kinds.insert(mbot_imu_kind_str(k));
  for (uint8_t l = 0; l <= MBOT_IMU_LOAD_MAX; ++l) loads.insert(mbot_imu_load_str(l));
  EXPECT_EQ(kinds.size(), 3u);
  EXPECT_EQ(loads.size(), MBOT_IMU_LOAD_MAX + 1u);
  EXPECT_EQ(kinds.count("unknown") + loads.count("unknown"), 0u);
  EXPECT_STREQ(mbot_imu_kind_str(3), "unknown");
  EXPECT_STREQ(mbot_imu_load_str(MBOT_IMU_LOAD_MAX + 1), "unknown");
  EXPECT_STREQ(mbot_imu_load_str(5), "upload CRC mismatch");
}
