// The noise presets end to end: ideal odometry equals the truth, realistic odometry drifts by a
// plausible, bounded amount (sim/lib/noise_presets.hpp states the numbers), per seed exactly.
#include "sim/lib/noise_presets.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sim/lib/scripts.hpp"
#include "sim/lib/world_builder.hpp"
#include "sim_test_support.hpp"

namespace botlab::sim {
namespace {

struct OdometryErrors {
  double rms_m = 0.0;
  double max_m = 0.0;
  double max_heading_rad = 0.0;
  double final_m = 0.0;
  double final_heading_rad = 0.0;
};

// Odometry against the truth moved into the odometry frame (which starts at 0, 0, 0 where the
// robot starts), paired by tick.
class OdometryVsTruth : public SimObserver {
 public:
  explicit OdometryVsTruth(const Pose2& start) : start_(start) {}
  void on_odometry(TimestampUs, const Pose2& p) override { odometry_ = p; }
  void on_true_pose(const StampedPose2& t) override {
    const Pose2 truth = start_.between(t.pose);
    const double d = std::hypot(odometry_.x - truth.x, odometry_.y - truth.y);
    const double h = std::abs(angle_diff(odometry_.theta, truth.theta));
    sum2_ += d * d;
    ++n_;
    e_.max_m = std::max(e_.max_m, d);
    e_.max_heading_rad = std::max(e_.max_heading_rad, h);
    e_.final_m = d;
    e_.final_heading_rad = h;
  }
  OdometryErrors errors() const {
    OdometryErrors e = e_;
    e.rms_m = std::sqrt(sum2_ / static_cast<double>(n_));
    return e;
  }

 private:
  Pose2 start_;
  Pose2 odometry_;
  double sum2_ = 0.0;
  int n_ = 0;
  OdometryErrors e_;
};

OdometryErrors run(const World& world, const SimOptions& o, std::vector<MotorCommand> commands,
                   TimestampUs duration_us) {
  CommandList source(std::move(commands));
  Simulation sim(world, o, source);
  OdometryVsTruth errors(o.start_pose);
  sim.add_observer(errors);
  sim.run_until(duration_us);
  return errors.errors();
}

SimOptions preset(NoisePreset p, uint64_t seed) {
  SimOptions o;
  apply_noise_preset(p, o);
  o.seed = seed;
  o.lidar.enabled = false;
  o.start_pose = {-0.5, -0.5, 0.3};
  return o;
}

TEST(NoisePresets, Parse) {
  EXPECT_EQ(parse_noise_preset("ideal"), NoisePreset::kIdeal);
  EXPECT_EQ(parse_noise_preset("realistic"), NoisePreset::kRealistic);
  EXPECT_FALSE(parse_noise_preset("Ideal").has_value());
  EXPECT_STREQ(to_string(NoisePreset::kIdeal), "ideal");
}

TEST(NoisePresets, RealisticIsTheDefaultAndIdealUndoesEveryPart) {
  SimOptions o;
  apply_noise_preset(NoisePreset::kIdeal, o);
  EXPECT_EQ(o.robot.left_wheel_radius_m, kNominalWheelRadiusM);
  EXPECT_EQ(o.robot.track_width_m, kNominalTrackWidthM);
  EXPECT_FALSE(o.slip.has_noise());
  EXPECT_EQ(o.motors.noise_fraction, 0.0);
  apply_noise_preset(NoisePreset::kRealistic, o);
  const SimOptions defaults;
  EXPECT_EQ(o.robot.left_wheel_radius_m, defaults.robot.left_wheel_radius_m);
  EXPECT_EQ(o.slip.noise_std, defaults.slip.noise_std);
  EXPECT_EQ(o.lidar.dropout_probability, defaults.lidar.dropout_probability);
}

TEST(NoisePresets, IdealOdometryEqualsTheTruth) {
  const World room = testing::square_room(2.5);
  for (uint64_t seed : {1, 2}) {
    const OdometryErrors e = run(room, preset(NoisePreset::kIdeal, seed), square_script({}), 26000000);
    // Up to the encoders' tick quantum (0.17 mm of travel) and the firmware's float arithmetic.
    EXPECT_LT(e.max_m, 5e-4) << seed;
    EXPECT_LT(e.max_heading_rad, 2.5e-3) << seed;
  }
}

TEST(NoisePresets, RealisticOdometryDriftsPlausiblyOnTheSquare) {
  const World room = testing::square_room(2.5);
  for (uint64_t seed : {1, 2, 3}) {
    const OdometryErrors e = run(room, preset(NoisePreset::kRealistic, seed), square_script({}), 26000000);
    // The real BotLab log's raw odometry: 0.086 m RMS over its 25 s square.
    EXPECT_GT(e.rms_m, 0.04) << seed;
    EXPECT_LT(e.rms_m, 0.15) << seed;
    EXPECT_GT(e.final_heading_rad, 0.1) << seed;  // the systematic errors add on a CCW square
    EXPECT_LT(e.final_heading_rad, 0.35) << seed;
  }
}

TEST(NoisePresets, SlipNoiseAloneDriftsAFewCentimetresPerTenMetres) {
  GridBuilder b(14.0, 4.0, 0.05, {-1.0, -2.0}, kFreeOdds);
  const World open(b.grid());
  for (uint64_t seed : {1, 2, 3, 4}) {
    SimOptions o = preset(NoisePreset::kIdeal, seed);
    const SimOptions realistic;
    o.slip = realistic.slip;
    o.start_pose = {0.0, 0.0, 0.0};
    // 0.25 m/s for 41.6 s: 10.4 m.
    const OdometryErrors e = run(open, o, constant_script(0.25, 0.0, 41.6, 20.0), 42000000);
    EXPECT_GT(e.final_m, 0.005) << seed;
    EXPECT_LT(e.final_m, 0.12) << seed;
    EXPECT_LT(e.final_heading_rad, 0.03) << seed;
  }
}

}  // namespace
}  // namespace botlab::sim
