// Unit tests of the PIL plant: encoder pin edges (decoded by the firmware's own x4 decoder),
// the board's wiring, determinism per seed, the IMU sample, and the line protocol.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "board_wiring.hpp"
#include "botlab/common/pose2.hpp"
#include "mbot_app/quadrature.h"
#include "plant_protocol.hpp"
#include "quadrature_pins.hpp"
#include "robot_plant.hpp"
#include "sim/lib/noise_presets.hpp"

namespace botlab::pil {
namespace {

constexpr double kTicksPerRad = 1560.0 / (2.0 * kPi);
constexpr double kTickRad = 1.0 / kTicksPerRad;

sim::SimOptions options(sim::NoisePreset preset, uint64_t seed = 1) {
  sim::SimOptions o;
  o.seed = seed;
  sim::apply_noise_preset(preset, o);
  return o;
}

TEST(QuadraturePins, ForwardTicksWalkTheGrayCodeEvenlyInTime) {
  const QuadraturePins pins(0, +1, kTicksPerRad);
  std::vector<EncoderEdge> edges;
  // 0.5 tick in, 4 ticks over the step: crossings at 1/8, 3/8, 5/8, 7/8 of it.
  pins.step(0.5 * kTickRad, 4.5 * kTickRad, 0, 4, 1000000, edges);
  ASSERT_EQ(edges.size(), 4u);
  const uint8_t expected[] = {0b01, 0b11, 0b10, 0b00};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(edges[i].state, expected[i]);
    EXPECT_EQ(edges[i].encoder, 0);
    EXPECT_EQ(edges[i].offset_ns, 125000 + 250000 * static_cast<int64_t>(i));
  }
}

TEST(QuadraturePins, MirroredEncoderRunsTheCodeBackwards) {
  const QuadraturePins pins(1, -1, kTicksPerRad);
  std::vector<EncoderEdge> edges;
  pins.step(0.0, 2.5 * kTickRad, 0, 2, 1000, edges);
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_EQ(edges[0].state, quadrature_state(-1));  // 0b10
  EXPECT_EQ(edges[1].state, quadrature_state(-2));  // 0b11
  EXPECT_EQ(edges[0].encoder, 1);
}

TEST(QuadraturePins, BackwardCrossingsAreTimedAtTheUpperBoundary) {
  const QuadraturePins pins(0, +1, kTicksPerRad);
  std::vector<EncoderEdge> edges;
  // From 2.0 ticks down to 0.0: the count falls to 1 at 2.0 (t = 0) and to 0 at 1.0 (t = 1/2).
  pins.step(2.0 * kTickRad, 0.0, 2, 0, 1000, edges);
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_EQ(edges[0].offset_ns, 0);
  EXPECT_EQ(edges[0].state, quadrature_state(1));
  EXPECT_EQ(edges[1].offset_ns, 500);
  EXPECT_EQ(edges[1].state, quadrature_state(0));
}

// The promise that matters: the firmware's x4 decoder, fed the pin states in order, counts
// exactly the plant's raw count with no error, whatever the drive.
TEST(RobotPlant, FirmwareDecoderRecoversEveryCount) {
  RobotPlant plant(options(sim::NoisePreset::kRealistic, 3));
  mbot_quadrature_t left;
  mbot_quadrature_t right;
  mbot_quadrature_init(&left, 0, 0);
  mbot_quadrature_init(&right, 0, 0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> duty(-0.9, 0.9);
  double m0 = 0.0;
  double m1 = 0.0;
  for (int step = 0; step < 4000; ++step) {
    if (step % 200 == 0) {
      m0 = duty(rng);
      m1 = duty(rng);
    }
    int64_t last_ns = -1;
    for (const EncoderEdge& e : plant.step(1000, m0, m1)) {
      EXPECT_GE(e.offset_ns, last_ns);
      last_ns = e.offset_ns;
      mbot_quadrature_t& q = e.encoder == 0 ? left : right;
      mbot_quadrature_update(&q, (e.state >> 1) & 1u, e.state & 1u);
    }
  }
  const PlantTruth t = plant.truth();
  EXPECT_GT(std::abs(t.left.forward_ticks), 100);
  EXPECT_EQ(left.count, kLeftEncoderRawSign * t.left.forward_ticks);
  EXPECT_EQ(right.count, kRightEncoderRawSign * t.right.forward_ticks);
  EXPECT_EQ(left.errors + right.errors, 0u);
}

TEST(RobotPlant, BoardWiringDrivesForwardWithM0HighAndM1Low) {
  RobotPlant plant(options(sim::NoisePreset::kIdeal));
  for (int i = 0; i < 1000; ++i) plant.step(1000, +0.5, -0.5);
  const PlantTruth t = plant.truth();
  EXPECT_GT(t.pose.x, 0.2);
  EXPECT_NEAR(t.pose.y, 0.0, 0.05);  // the report's fits differ a little
  EXPECT_GT(t.left.motor_mps, 0.3);
  EXPECT_GT(t.right.motor_mps, 0.3);
  EXPECT_GT(t.left.forward_ticks, 0);
  EXPECT_NEAR(t.path_m, t.pose.x, 1e-3);
  EXPECT_EQ(t.t_us, 1000000);
}

TEST(RobotPlant, ReachesTheMotorModelsSteadyState) {
  const sim::SimOptions o = options(sim::NoisePreset::kIdeal);
  RobotPlant plant(o);
  for (int i = 0; i < 2000; ++i) plant.step(1000, 0.4, -0.4);  // 20 time constants
  const sim::WheelMotor reference(o.motors.left, o.motors, Rng(1, "left_motor"));
  EXPECT_NEAR(plant.truth().left.motor_mps, reference.steady_state_speed_mps(0.4), 1e-9);
}

TEST(RobotPlant, SameSeedSameRunOtherSeedOtherRun) {
  auto run = [](uint64_t seed) {
    RobotPlant plant(options(sim::NoisePreset::kRealistic, seed));
    std::vector<int64_t> offsets;
    for (int i = 0; i < 1500; ++i) {
      for (const EncoderEdge& e : plant.step(1000, 0.6, 0.3)) offsets.push_back(e.offset_ns);
    }
    return std::make_pair(plant.truth().pose.theta, offsets);
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_NE(run(4).first, run(5).first);
}

TEST(RobotPlant, ImuReadsTheMeanTurnRateSinceTheLastSample) {
  RobotPlant plant(options(sim::NoisePreset::kIdeal));
  for (int i = 0; i < 1000; ++i) plant.step(1000, -0.5, -0.5);  // turn in place, CCW
  plant.read_imu();
  const double theta0 = plant.truth().pose.theta;
  for (int i = 0; i < 10; ++i) plant.step(1000, -0.5, -0.5);
  const sim::ImuSample s = plant.read_imu();
  EXPECT_GT(s.gyro_z_radps, 1.0);
  EXPECT_NEAR(s.gyro_z_radps * 0.01, wrap_angle(plant.truth().pose.theta - theta0), 1e-9);
}

TEST(PlantProtocol, ParsesRequests) {
  std::string error;
  const auto step = parse_request("step 250 0.5 -0.125", &error);
  ASSERT_TRUE(step.has_value()) << error;
  EXPECT_EQ(step->kind, RequestKind::kStep);
  EXPECT_EQ(step->dt_us, 250);
  EXPECT_EQ(step->m0_duty, 0.5);
  EXPECT_EQ(step->m1_duty, -0.125);
  EXPECT_EQ(parse_request("imu", &error)->kind, RequestKind::kImu);
  EXPECT_EQ(parse_request("truth", &error)->kind, RequestKind::kTruth);
  EXPECT_EQ(parse_request("quit", &error)->kind, RequestKind::kQuit);
}

TEST(PlantProtocol, RefusesMalformedRequests) {
  for (const char* bad : {"", "step", "step 0 0 0", "step 1000001 0 0", "step 10 1.5 0", "step 10 nan 0",
                          "step 10 0 0 0", "step 1.5 0 0", "step 10  0 0", "imu 3", "fly"}) {
    std::string error;
    EXPECT_FALSE(parse_request(bad, &error).has_value()) << bad;
    EXPECT_FALSE(error.empty()) << bad;
  }
}

TEST(PlantProtocol, FormatsRepliesExactly) {
  EXPECT_EQ(format_edges(2000, {{125, 0, 1}, {900, 1, 2}}), "edges 2000 2 125 0 1 900 1 2");
  EXPECT_EQ(format_edges(5, {}), "edges 5 0");
  sim::ImuSample s;
  s.gyro_z_radps = 0.1;
  EXPECT_EQ(format_imu(s), "imu 0 0 0.1 0 0 9.80665");
  PlantTruth t;
  t.t_us = 7;
  t.pose = {1.0 / 3.0, 0.0, -2.5};
  t.left.forward_ticks = -4;
  EXPECT_EQ(format_truth(t), "truth 7 0.3333333333333333 0 -2.5 0 0 0 -4 0");
  EXPECT_EQ(format_hello({9, "ideal", 1560, 0.04183, 0.15572, {1.0, -0.07, 1.0, 0.07}, {0.5, -0.25, 0.75, 0.125}}),
            "mbot-pil-plant 1 seed=9 noise=ideal ticks_per_rev=1560 wheel_radius_m=0.04183 "
            "track_width_m=0.15572 left_fit=1,-0.07,1,0.07 right_fit=0.5,-0.25,0.75,0.125");
}

}  // namespace
}  // namespace botlab::pil
