// The RPLidar codec: every packet type round-trips, the published example bytes come out, and
// malformed packets are told apart by what is wrong with them.
#include <gtest/gtest.h>

#include <cmath>

#include "botlab/drivers/rplidar/protocol.hpp"

namespace botlab::rplidar {
namespace {

TEST(RplidarRequest, CommandsWithoutPayloadAreTwoBytes) {
  EXPECT_EQ(encode_request({command::kScan, {}}), (std::vector<uint8_t>{0xA5, 0x20}));
  EXPECT_EQ(encode_request({command::kGetHealth, {}}), (std::vector<uint8_t>{0xA5, 0x52}));
  EXPECT_THROW(encode_request({command::kStop, {1}}), std::invalid_argument);
}

TEST(RplidarRequest, PayloadRequestsCarrySizeAndXorChecksum) {
  // The protocol document's express scan request: A5 82 05 00 00 00 00 00 22.
  EXPECT_EQ(express_scan_request(), (std::vector<uint8_t>{0xA5, 0x82, 0x05, 0, 0, 0, 0, 0, 0x22}));
  const auto pwm = set_motor_pwm_request(660);  // 0x0294
  ASSERT_EQ(pwm.size(), 6u);
  EXPECT_EQ(pwm[2], 2);
  EXPECT_EQ(pwm[3], 0x94);
  EXPECT_EQ(pwm[4], 0x02);
  EXPECT_EQ(pwm[5], 0xA5 ^ 0xF0 ^ 0x02 ^ 0x94 ^ 0x02);
  EXPECT_EQ(set_motor_pwm_request(5000)[3], 0xFF);  // clamped to 1023 = 0x03FF
}

TEST(RplidarRequest, ParserSkipsGarbageAndDropsBadChecksums) {
  std::vector<uint8_t> bytes{0x00, 0x13, 0xA5, 0x25};  // garbage, STOP
  auto express = express_scan_request();
  express.back() ^= 0x01;  // broken checksum
  bytes.insert(bytes.end(), express.begin(), express.end());
  const auto pwm = set_motor_pwm_request(0);
  bytes.insert(bytes.end(), pwm.begin(), pwm.end());
  RequestParser parser;
  std::vector<Request> out;
  // Byte by byte: requests split across reads are reassembled.
  for (uint8_t b : bytes) parser.feed(&b, 1, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].command, command::kStop);
  EXPECT_EQ(out[1].command, command::kSetMotorPwm);
  EXPECT_EQ(out[1].payload, (std::vector<uint8_t>{0, 0}));
  EXPECT_EQ(parser.stats().bad_checksums, 1u);
  // The 2 garbage bytes and all 9 of the broken request (its A5, then the rest one by one).
  EXPECT_EQ(parser.stats().skipped_bytes, 2u + express.size());
  EXPECT_EQ(parser.stats().requests, 2u);
}

TEST(RplidarDescriptor, RoundTripsAndMatchesTheDocument) {
  // SCAN's descriptor in the document: A5 5A 05 00 00 40 81.
  const auto scan = encode_descriptor(*standard_descriptor(data_type::kMeasurement));
  EXPECT_EQ(std::vector<uint8_t>(scan.begin(), scan.end()),
            (std::vector<uint8_t>{0xA5, 0x5A, 0x05, 0x00, 0x00, 0x40, 0x81}));
  // EXPRESS_SCAN's: A5 5A 54 00 00 40 82.
  const auto express = encode_descriptor(*standard_descriptor(data_type::kCapsule));
  EXPECT_EQ(std::vector<uint8_t>(express.begin(), express.end()),
            (std::vector<uint8_t>{0xA5, 0x5A, 0x54, 0x00, 0x00, 0x40, 0x82}));
  const Descriptor big{0x3FFFFFFF, 2, 0x33};
  EXPECT_EQ(*decode_descriptor(encode_descriptor(big).data()), big);
  const uint8_t bad[7] = {0xA5, 0x5B, 0, 0, 0, 0, 0};
  EXPECT_FALSE(decode_descriptor(bad).has_value());
  EXPECT_FALSE(standard_descriptor(0x42).has_value());
}

TEST(RplidarSingleResponses, RoundTrip) {
  DeviceInfo info;
  info.model = 0x18;
  info.firmware_major = 1;
  info.firmware_minor = 29;
  info.hardware = 7;
  for (size_t i = 0; i < 16; ++i) info.serial[i] = static_cast<uint8_t>(0xA0 + i);
  EXPECT_EQ(decode_device_info(encode_device_info(info).data()), info);
  EXPECT_EQ(info.serial_hex(), "A0A1A2A3A4A5A6A7A8A9AAABACADAEAF");
  const DeviceHealth health{HealthStatus::kError, 0x8012};
  EXPECT_EQ(decode_health(encode_health(health).data()), health);
  EXPECT_EQ(health_name(HealthStatus::kWarning), "warning");
  const SampleRate rate{508, 254};
  EXPECT_EQ(decode_sample_rate(encode_sample_rate(rate).data()), rate);
  EXPECT_TRUE(decode_acc_board_flags(encode_acc_board_flags({1}).data()).motor_pwm_supported());
  EXPECT_FALSE(AccBoardFlags{2}.motor_pwm_supported());
}

TEST(RplidarNode, RoundTripsEveryFieldAtItsLimits) {
  for (const MeasurementNode& n : {MeasurementNode{true, 63, kFullTurnQ6, 0xFFFF}, MeasurementNode{false, 0, 0, 0},
                                   MeasurementNode{false, 47, 12345, 4000}}) {
    MeasurementNode back;
    ASSERT_EQ(decode_node(encode_node(n).data(), back), NodeCheck::kOk);
    EXPECT_EQ(back, n);
  }
  EXPECT_THROW(encode_node({false, 64, 0, 0}), std::invalid_argument);
  EXPECT_THROW(encode_node({false, 0, 0x8000, 0}), std::invalid_argument);
}

TEST(RplidarNode, ChecksTellWhatIsWrong) {
  auto b = encode_node({true, 10, 100, 200});
  MeasurementNode n;
  auto flags = b;
  flags[0] |= 0x03;
  EXPECT_EQ(decode_node(flags.data(), n), NodeCheck::kStartFlagsEqual);
  flags[0] &= 0xFC;
  EXPECT_EQ(decode_node(flags.data(), n), NodeCheck::kStartFlagsEqual);
  auto check_bit = b;
  check_bit[1] &= 0xFE;
  EXPECT_EQ(decode_node(check_bit.data(), n), NodeCheck::kCheckBitClear);
  auto angle = b;
  angle[1] = 0xFF;
  angle[2] = 0xFF;  // 32767 q6 = 512 degrees
  EXPECT_EQ(decode_node(angle.data(), n), NodeCheck::kAngleBeyondFullTurn);
}

Capsule sample_capsule() {
  Capsule c;
  c.start = true;
  c.start_angle_q6 = 359 * 64 + 17;
  for (int i = 0; i < kCabinsPerCapsule; ++i) {
    Cabin& cab = c.cabins[static_cast<size_t>(i)];
    cab.distance_mm = {static_cast<uint16_t>(1000 + 997 * i), static_cast<uint16_t>(16383 - i)};
    cab.dtheta_q3 = {static_cast<int8_t>(-32 + 4 * i), static_cast<int8_t>(31 - 3 * i)};
  }
  return c;
}

TEST(RplidarCapsule, RoundTripsDistancesAndSignedCompensation) {
  const Capsule c = sample_capsule();
  const auto bytes = encode_capsule(c);
  EXPECT_EQ(bytes[0] & 0xF0, 0xA0);
  EXPECT_EQ(bytes[1] & 0xF0, 0x50);
  Capsule back;
  ASSERT_EQ(decode_capsule(bytes.data(), back), CapsuleCheck::kOk);
  EXPECT_EQ(back.start, c.start);
  EXPECT_EQ(back.start_angle_q6, c.start_angle_q6);
  for (size_t i = 0; i < c.cabins.size(); ++i) {
    EXPECT_EQ(back.cabins[i].distance_mm, c.cabins[i].distance_mm) << "cabin " << i;
    EXPECT_EQ(back.cabins[i].dtheta_q3, c.cabins[i].dtheta_q3) << "cabin " << i;
  }
  EXPECT_THROW(
      [] {
        Capsule bad;
        bad.cabins[3].distance_mm[1] = 16384;
        encode_capsule(bad);
      }(),
      std::invalid_argument);
  EXPECT_THROW(
      [] {
        Capsule bad;
        bad.cabins[0].dtheta_q3[0] = 32;
        encode_capsule(bad);
      }(),
      std::invalid_argument);
}

TEST(RplidarCapsule, EveryFlippedBitIsCaught) {
  const auto good = encode_capsule(sample_capsule());
  for (size_t byte = 0; byte < kCapsuleBytes; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto bad = good;
      bad[byte] ^= static_cast<uint8_t>(1 << bit);
      Capsule out;
      const CapsuleCheck check = decode_capsule(bad.data(), out);
      EXPECT_NE(check, CapsuleCheck::kOk) << "byte " << byte << " bit " << bit;
      if (byte < 2 && bit >= 4) {
        EXPECT_EQ(check, CapsuleCheck::kBadSync);
      }
      if (byte >= 2) {
        EXPECT_EQ(check, CapsuleCheck::kBadChecksum);
      }
    }
  }
}

TEST(RplidarCapsule, AnglesInterpolateToTheNextStartAngleAndSubtractTheCompensation) {
  Capsule c;
  c.start_angle_q6 = 100 * 64;
  for (int i = 0; i < kCabinsPerCapsule; ++i) {
    c.cabins[static_cast<size_t>(i)].distance_mm = {static_cast<uint16_t>(10 * i + 1), 0};
    c.cabins[static_cast<size_t>(i)].dtheta_q3 = {8, -4};  // +1 deg, -0.5 deg
  }
  const auto s = capsule_samples(c, 132 * 64);  // 32 deg ahead: 1 deg per sample
  for (int k = 0; k < kSamplesPerCapsule; ++k) {
    const double raw = 100.0 + k;
    EXPECT_DOUBLE_EQ(s[static_cast<size_t>(k)].raw_angle_deg, raw);
    EXPECT_DOUBLE_EQ(s[static_cast<size_t>(k)].angle_deg, k % 2 == 0 ? raw - 1.0 : raw + 0.5);
  }
  EXPECT_EQ(s[4].distance_mm, 21);  // cabin 2, first sample
  EXPECT_EQ(s[5].distance_mm, 0);
}

TEST(RplidarCapsule, AngleDiffWrapsThroughZero) {
  EXPECT_EQ(angle_diff_q6(350 * 64, 6 * 64), 16u * 64u);
  EXPECT_EQ(angle_diff_q6(10, 10), 0u);
  Capsule c;
  c.start_angle_q6 = 350 * 64;
  c.cabins[0].dtheta_q3 = {-16, 0};           // -2 deg: sample 0 at 352
  const auto s = capsule_samples(c, 6 * 64);  // 16 deg over 32 samples: 0.5 deg per sample
  EXPECT_DOUBLE_EQ(s[0].angle_deg, 352.0);
  EXPECT_DOUBLE_EQ(s[20].raw_angle_deg, 0.0);
  EXPECT_DOUBLE_EQ(s[31].raw_angle_deg, 5.5);
  // Compensation below zero wraps to the top of the turn.
  Capsule d;
  d.start_angle_q6 = 0;
  d.cabins[0].dtheta_q3 = {8, 0};
  EXPECT_DOUBLE_EQ(capsule_samples(d, 32 * 64)[0].angle_deg, 359.0);
}

}  // namespace
}  // namespace botlab::rplidar
