#include "sim/lib/simulation.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mbot_core/gyrodometry.h"
#include "sim/lib/scripts.hpp"
#include "sim/lib/world_builder.hpp"
#include "sim_test_support.hpp"

namespace botlab::sim {
namespace {

// Records every output as bytes, to compare runs exactly.
class Recorder : public SimObserver {
 public:
  void on_encoders(const EncoderReading& r) override {
    add('E', r.utime, {double(r.left_ticks), double(r.right_ticks)});
  }
  void on_imu(const ImuReading& r) override { add('I', r.utime, {r.gyro_z_radps, r.yaw_rad}); }
  void on_odometry(TimestampUs t, const Pose2& p) override { add('O', t, {p.x, p.y, p.theta}); }
  void on_lidar(const LidarScan& s) override {
    for (const LidarRay& r : s.rays) add('L', r.utime, {r.range_m, r.theta_rad});
    ++scans;
  }
  void on_true_pose(const StampedPose2& p) override {
    add('T', p.utime, {p.pose.x, p.pose.y, p.pose.theta});
    poses.push_back(p);
  }
  void on_collision(const CollisionEvent& c) override { collisions.push_back(c); }

  std::string bytes;
  std::vector<StampedPose2> poses;
  std::vector<CollisionEvent> collisions;
  int scans = 0;

 private:
  void add(char tag, TimestampUs t, std::initializer_list<double> values) {
    bytes.push_back(tag);
    bytes.append(reinterpret_cast<const char*>(&t), sizeof t);
    for (double v : values) bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
};

Recorder run_square(uint64_t seed, TimestampUs chunk_us) {
  static const World room = testing::square_room(2.0);
  CommandList commands(square_script({}));
  SimOptions o;
  o.seed = seed;
  o.start_pose = {-0.5, -0.5, 0.0};
  Simulation sim(room, o, commands);
  Recorder rec;
  sim.add_observer(rec);
  for (TimestampUs t = chunk_us; t < 6000000; t += chunk_us) sim.run_until(t);
  sim.run_until(6000000);
  return rec;
}

TEST(Simulation, SameSeedSameOutputsBitForBit) {
  const Recorder a = run_square(42, 1000000);
  const Recorder b = run_square(42, 1000000);
  ASSERT_FALSE(a.bytes.empty());
  EXPECT_TRUE(a.bytes == b.bytes);
  // How run_until is called does not matter either.
  EXPECT_TRUE(a.bytes == run_square(42, 7000).bytes);
}

TEST(Simulation, DifferentSeedDifferentNoise) {
  const Recorder a = run_square(1, 1000000);
  const Recorder b = run_square(2, 1000000);
  EXPECT_EQ(a.bytes.size(), b.bytes.size());  // same messages at the same times
  EXPECT_TRUE(a.bytes != b.bytes);
}

TEST(Simulation, PublishesEveryChannelAtItsRate) {
  const Recorder r = run_square(1, 1000000);
  std::size_t odometry = 0;
  std::size_t encoders = 0;
  for (std::size_t i = 0; i < r.bytes.size();) {
    const char tag = r.bytes[i];
    odometry += tag == 'O';
    encoders += tag == 'E';
    const std::size_t n = tag == 'E' || tag == 'I' || tag == 'L' ? 2 : 3;
    i += 1 + sizeof(TimestampUs) + n * sizeof(double);
  }
  EXPECT_EQ(odometry, 601u);  // 100 Hz over 6 s, from t = 0
  EXPECT_EQ(encoders, 601u);
  EXPECT_EQ(r.poses.size(), 601u);  // 100 Hz
  EXPECT_EQ(r.scans, 60);           // 10 Hz, each complete 1/300 of a turn before the next starts
}

TEST(Simulation, StartPoseInsideAWallIsAClearError) {
  const World room = testing::square_room(2.0);
  CommandList none({});
  SimOptions o;
  o.start_pose = {1.95, 0.0, 0.0};  // footprint reaches x = 2.05, into the wall at x = 2
  try {
    Simulation sim(room, o, none);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inside a wall"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(1.95, 0, 0)"), std::string::npos) << e.what();
  }
  o.start_pose = {10.0, 0.0, 0.0};
  try {
    Simulation sim(room, o, none);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outside the world"), std::string::npos) << e.what();
  }
  o.start_pose = {std::nan(""), 0.0, 0.0};
  EXPECT_THROW(Simulation(room, o, none), std::invalid_argument);
}

TEST(Simulation, FullSpeedIntoAWallStopsAtItAndReportsOneCollision) {
  const World room = testing::square_room(1.0);
  CommandList commands(constant_script(2.0, 0.0, 4.0, 20.0));  // asks for more than the robot has
  SimOptions o;
  o.lidar.enabled = false;
  o.firmware.drive.max_wheel_mps = 10.0f;  // let the motors saturate instead of the firmware
  Simulation sim(room, o, commands);
  Recorder rec;
  sim.add_observer(rec);
  sim.run_until(4000000);
  for (const StampedPose2& p : rec.poses) {
    ASSERT_GE(testing::distance_to_walls(room, {p.pose.x, p.pose.y}), 0.1 - 1e-9) << p.utime;
  }
  EXPECT_NEAR(sim.true_pose().x, 0.9, 1e-4);  // pressed against the wall at x = 1
  ASSERT_EQ(rec.collisions.size(), 1u);
  EXPECT_EQ(sim.stats().collisions, 1u);
  EXPECT_GT(sim.stats().contact_steps, 1000u);  // pushing for seconds
  EXPECT_NEAR(rec.collisions[0].wall_normal.x, -1.0, 1e-6);
}

TEST(Simulation, DiagonalIntoAWallSlidesAlongIt) {
  const World room = testing::square_room(2.0);
  CommandList commands(constant_script(0.5, 0.0, 5.0, 20.0));
  SimOptions o;
  o.lidar.enabled = false;
  o.start_pose = {1.0, -1.5, 0.5};  // heading ~29 degrees towards the wall x = 2
  Simulation sim(room, o, commands);
  Recorder rec;
  sim.add_observer(rec);
  sim.run_until(5000000);
  ASSERT_FALSE(rec.collisions.empty());
  const TimestampUs hit = rec.collisions.front().utime;
  double y_at_hit = 0.0;
  for (const StampedPose2& p : rec.poses) {
    ASSERT_GE(testing::distance_to_walls(room, {p.pose.x, p.pose.y}), 0.1 - 1e-9);
    if (p.utime <= hit) y_at_hit = p.pose.y;
  }
  EXPECT_NEAR(sim.true_pose().x, 1.9, 1e-4);
  EXPECT_GT(sim.true_pose().y, y_at_hit + 0.3);  // kept moving along the wall
}

// Drives 5 s at 0.3 m/s with the left wheel at half grip for 0.5 s; returns (true heading, IMU
// yaw, ODOMETRY heading) at the end.
struct SlipHeadings {
  double truth = 0.0, imu_yaw = 0.0, odometry = 0.0;
};
SlipHeadings drive_with_slip(float gyrodometry_threshold_rad) {
  const World room = testing::square_room(5.0);
  CommandList commands(constant_script(0.3, 0.0, 4.0, 20.0));
  SimOptions o;
  o.lidar.enabled = false;
  o.start_pose = {-3.0, 0.0, 0.0};
  o.imu.gyro_bias_std_radps = 0.0;
  o.slip.events.push_back({1.0, 0.5, 0.5, 0.0});  // left wheel loses half its grip for 0.5 s
  o.firmware.drive.gyrodometry.threshold_rad = gyrodometry_threshold_rad;
  Simulation sim(room, o, commands);
  SlipHeadings h;
  struct Last : SimObserver {
    SlipHeadings* h;
    void on_odometry(TimestampUs, const Pose2& p) override { h->odometry = p.theta; }
    void on_imu(const ImuReading& r) override { h->imu_yaw = r.yaw_rad; }
  } last;
  last.h = &h;
  sim.add_observer(last);
  sim.run_until(5000000);
  h.truth = sim.true_pose().theta;
  return h;
}

TEST(Simulation, SlipCorruptsWheelOdometryButNotTheGyro) {
  // Gyrodometry off (a threshold no update reaches): ODOMETRY is the wheels' alone.
  const SlipHeadings wheels = drive_with_slip(10.0f);
  EXPECT_GT(wheels.truth, 0.2);                     // the slipping left wheel turned the robot left
  EXPECT_NEAR(wheels.imu_yaw, wheels.truth, 0.01);  // the gyro saw it
  EXPECT_LT(std::abs(wheels.odometry), 0.05);       // the wheels did not
  // The firmware's default threshold (5 mrad per update; half grip at 0.3 m/s differs by
  // ~9.6 mrad per update): gyrodometry takes the gyro's heading while the wheel slips.
  const SlipHeadings fused = drive_with_slip(mbot_gyrodometry_default_params().threshold_rad);
  EXPECT_NEAR(fused.truth, wheels.truth, 1e-9);  // same run otherwise
  EXPECT_NEAR(fused.odometry, fused.truth, 0.03);
}

TEST(Simulation, RejectsBadOptions) {
  const World room = testing::square_room(2.0);
  CommandList none({});
  SimOptions o;
  o.physics_rate_hz = 10.0;  // slower than the firmware
  EXPECT_THROW(Simulation(room, o, none), std::invalid_argument);
  o = SimOptions{};
  o.slip.events.push_back({0.0, -1.0, 0.5, 0.5});
  EXPECT_THROW(Simulation(room, o, none), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::sim
