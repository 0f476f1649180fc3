// The emulated RPLidar's device model without a terminal: its answers parse with the driver's
// parser, its scans decode back to the lidar model's rays, its motor and health behave as the
// real device's, and its trajectory files are read strictly.
#include <gtest/gtest.h>

#include <cmath>

#include "botlab/common/input_error.hpp"
#include "botlab/drivers/rplidar/response_parser.hpp"
#include "botlab/drivers/rplidar/scan_assembler.hpp"
#include "sim/lib/world_builder.hpp"
#include "sim/rplidar/emulated_rplidar.hpp"
#include "sim/rplidar/emulator_runner.hpp"
#include "sim/rplidar/pose_track.hpp"

namespace botlab::sim::rplidar {
namespace {

World room() {
  GridBuilder b(6.0, 6.0, 0.05, {-3.0, -3.0}, 0);
  b.room({-2.0, -2.0}, {2.0, 2.0}, 0.1);
  return World(b.grid());
}

struct Device {
  World world = room();
  EmulatorOptions options;
  std::unique_ptr<EmulatedRplidar> device;
  proto::ResponseParser parser;
  std::vector<SentRay> sent;
  TimestampUs now = 1'000'000'000;
  explicit Device(DeviceModel model = DeviceModel::kA1) {
    options.model = model;
    options.lidar.dropout_probability = 0.0;
    device = std::make_unique<EmulatedRplidar>(
        options, world,
        [](TimestampUs) {
          return Pose2{0.1, 0.2, 0.3};
        },
        now);
    device->set_ray_observer([this](const SentRay& r) { sent.push_back(r); });
  }
  void request(const std::vector<uint8_t>& bytes) { device->receive(bytes.data(), bytes.size(), now); }
  std::vector<proto::Response> run_for(TimestampUs us) {
    std::vector<proto::Response> out;
    std::vector<uint8_t> bytes;
    for (TimestampUs end = now + us; now < end; now += 1000) {
      bytes.clear();
      device->advance(now, bytes);
      parser.feed(bytes.data(), bytes.size(), out);
    }
    return out;
  }
};

TEST(RplidarEmulator, AnswersInfoHealthSampleRateAndAccBoardFlagAsItsModel) {
  Device a2(DeviceModel::kA2);
  a2.parser.expect(proto::data_type::kDeviceInfo);
  a2.request(proto::encode_request({proto::command::kGetInfo, {}}));
  auto out = a2.run_for(10'000);
  ASSERT_EQ(out.size(), 2u);  // descriptor, answer
  EXPECT_EQ(std::get<proto::DeviceInfo>(out[1]).model, 0x28);
  a2.parser.expect(proto::data_type::kSampleRate);
  a2.request(proto::encode_request({proto::command::kGetSampleRate, {}}));
  out = a2.run_for(10'000);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(std::get<proto::SampleRate>(out[1]), (proto::SampleRate{500, 250}));
  a2.parser.expect(proto::data_type::kAccBoardFlag);
  a2.request(proto::get_acc_board_flag_request());
  out = a2.run_for(10'000);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(std::get<proto::AccBoardFlags>(out[1]).motor_pwm_supported());

  Device a1(DeviceModel::kA1);
  a1.parser.expect(proto::data_type::kAccBoardFlag);
  a1.request(proto::get_acc_board_flag_request());
  EXPECT_TRUE(a1.run_for(50'000).empty());  // an A1 does not know the request
  EXPECT_EQ(a1.device->stats().ignored_requests, 1u);
}

TEST(RplidarEmulator, AnswersArriveAfterTheirWireTime) {
  Device d;
  d.parser.expect(proto::data_type::kHealth);
  d.request(proto::encode_request({proto::command::kGetHealth, {}}));
  std::vector<uint8_t> bytes;
  d.device->advance(d.now + 867, bytes);  // 10 bytes at 115200 baud take 868 us
  EXPECT_TRUE(bytes.empty());
  d.device->advance(d.now + 868, bytes);
  EXPECT_EQ(bytes.size(), 10u);
}

TEST(RplidarEmulator, ExpressCapsulesDecodeToTheModelsRays) {
  Device d(DeviceModel::kA2);
  d.request(proto::set_motor_pwm_request(600));
  d.parser.expect(proto::data_type::kCapsule);
  d.request(proto::express_scan_request());
  const auto out = d.run_for(400'000);
  proto::ScanAssembler assembler(proto::AssemblerOptions{250});
  std::vector<proto::Revolution> revs;
  for (const auto& r : out) {
    if (const auto* c = std::get_if<proto::CapsulePacket>(&r)) assembler.add_capsule(*c, 0, revs);
  }
  ASSERT_GE(revs.size(), 2u);
  size_t checked = 0;
  for (const auto& rev : revs) {
    ASSERT_EQ(rev.rays.size(), 400u);
    for (size_t i = 0; i < rev.rays.size(); ++i) {
      const double truth = 2 * kPi * (i + 0.5) / 400;
      EXPECT_NEAR(rev.rays[i].angle_rad, truth, (1.0 / 16 + 1.0 / 64) * kPi / 180);
      ++checked;
    }
  }
  // Ranges: every decoded range is one sent at that angle, to the half millimetre.
  std::vector<std::vector<double>> sent_by_index(400);
  for (const auto& s : d.sent) sent_by_index[static_cast<size_t>(s.index)].push_back(s.range_m);
  for (const auto& rev : revs) {
    for (size_t i = 0; i < rev.rays.size(); ++i) {
      bool found = false;
      for (double r : sent_by_index[i]) found = found || std::abs(r - rev.rays[i].range_m) <= 0.0005 + 1e-6;
      EXPECT_TRUE(found) << "ray " << i << " range " << rev.rays[i].range_m;
    }
  }
  EXPECT_EQ(checked, 400u * revs.size());
  EXPECT_GT(d.sent.size(), 1400u);
}

TEST(RplidarEmulator, A2MotorStoppedMeansNoSamples) {
  Device d(DeviceModel::kA2);  // PWM 0 at power-on
  d.parser.expect(proto::data_type::kMeasurement);
  d.request(proto::encode_request({proto::command::kScan, {}}));
  const auto out = d.run_for(200'000);
  ASSERT_EQ(out.size(), 1u);  // the descriptor only
  EXPECT_TRUE(std::holds_alternative<proto::Descriptor>(out[0]));
  EXPECT_GT(d.device->stats().stalled_samples, 300u);
  EXPECT_TRUE(d.sent.empty());
}

TEST(RplidarEmulator, HealthErrorStopsTheScanUntilReset) {
  Device d;
  d.request(proto::encode_request({proto::command::kScan, {}}));
  d.run_for(50'000);
  EXPECT_TRUE(d.device->scanning());
  d.device->set_health({proto::HealthStatus::kError, 9}, true);
  EXPECT_FALSE(d.device->scanning());
  d.request(proto::encode_request({proto::command::kScan, {}}));
  EXPECT_FALSE(d.device->scanning());  // protection stop
  d.request(proto::encode_request({proto::command::kReset, {}}));
  d.run_for(400'000);  // reboot and banner
  d.parser.expect(proto::data_type::kHealth);
  d.request(proto::encode_request({proto::command::kGetHealth, {}}));
  const auto out = d.run_for(10'000);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(std::get<proto::DeviceHealth>(out[1]).status, proto::HealthStatus::kGood);
}

TEST(RplidarEmulator, RefusesModesTheBaudRateCannotCarry) {
  EmulatorOptions o;
  o.express_sample_us = 200;  // 13125 B/s > 11520 B/s
  EXPECT_THROW(o.check(), std::invalid_argument);
  o.baud = 256000;
  EXPECT_NO_THROW(o.check());
}

TEST(RplidarEmulator, FaultTextIsParsedStrictly) {
  EXPECT_EQ(parse_fault("garbage:100").bytes, 100u);
  EXPECT_EQ(parse_fault("health:error:0x10:sticky").health.error_code, 16);
  EXPECT_TRUE(parse_fault("health:error:0x10:sticky").sticky);
  EXPECT_DOUBLE_EQ(parse_fault("unplug:0.5").seconds, 0.5);
  for (const char* bad : {"garbage", "garbage:-1", "stall:x", "health:ill", "dtr:2", "boom:1", "drop:1:2"}) {
    EXPECT_THROW(parse_fault(bad), std::invalid_argument) << bad;
  }
}

TEST(RplidarPoseTrack, InterpolatesAndHoldsAtTheEnds) {
  const auto t = PoseTrack::from_text("# t x y theta\n0 0 0 0\n\n2 2 -2 1\n", "track");
  EXPECT_DOUBLE_EQ(t.at(-1).x, 0.0);
  EXPECT_DOUBLE_EQ(t.at(1).x, 1.0);
  EXPECT_DOUBLE_EQ(t.at(1).y, -1.0);
  EXPECT_DOUBLE_EQ(t.at(1).theta, 0.5);
  EXPECT_DOUBLE_EQ(t.at(5).x, 2.0);
}

TEST(RplidarPoseTrack, BadLinesNameTheLine) {
  try {
    PoseTrack::from_text("0 0 0 0\n1 1 1\n", "track.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
  }
  EXPECT_THROW(PoseTrack::from_text("1 0 0 0\n1 1 1 1\n", "t"), InputError);  // not increasing
  EXPECT_THROW(PoseTrack::from_text("0 0 nan 0\n", "t"), InputError);
  EXPECT_THROW(PoseTrack::from_text("# nothing\n", "t"), InputError);
}

}  // namespace
}  // namespace botlab::sim::rplidar
