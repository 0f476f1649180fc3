// The RTR controller on an ideal unicycle: properties, not traces.
#include <gtest/gtest.h>

#include <cmath>

#include "botlab/control/rtr_controller.hpp"

namespace botlab {
namespace {

Pose2 step(const Pose2& p, VelocityCommand c, double dt) {
  const double th = p.theta + c.w_radps * dt / 2;
  return {p.x + c.v_mps * dt * std::cos(th), p.y + c.v_mps * dt * std::sin(th), wrap_angle(p.theta + c.w_radps * dt)};
}

struct DriveResult {
  Pose2 final_pose;
  double seconds = 0;
  bool turned_with_v = false;  // v != 0 while in the turning phase
  double max_abs_v = 0, max_abs_w = 0, max_dv = 0, max_dw = 0;
};

DriveResult drive(RtrController& c, Pose2 pose, double max_seconds, double dt = 0.02) {
  DriveResult r;
  VelocityCommand prev;
  for (; r.seconds < max_seconds && !c.done(); r.seconds += dt) {
    const RtrPhase phase_before = c.phase();
    const VelocityCommand cmd = c.update(pose, dt);
    if (phase_before == RtrPhase::kTurning && c.phase() == RtrPhase::kTurning && cmd.v_mps != 0.0) {
      r.turned_with_v = true;
    }
    r.max_abs_v = std::max(r.max_abs_v, std::abs(cmd.v_mps));
    r.max_abs_w = std::max(r.max_abs_w, std::abs(cmd.w_radps));
    if (!c.done()) {
      r.max_dv = std::max(r.max_dv, std::abs(cmd.v_mps - prev.v_mps));
      r.max_dw = std::max(r.max_dw, std::abs(cmd.w_radps - prev.w_radps));
    }
    prev = cmd;
    pose = step(pose, cmd, dt);
  }
  r.final_pose = pose;
  return r;
}

TEST(RtrController, DrivesAOneMetreSquareAndEndsAtTheGoalPose) {
  RtrOptions options;
  RtrController c(options);
  const std::vector<Pose2> square = {{1, 0, kPi / 2}, {1, 1, kPi}, {0, 1, -kPi / 2}, {0, 0, 0}};
  ASSERT_TRUE(c.set_path(square, {}));
  const DriveResult r = drive(c, {}, 120);
  ASSERT_TRUE(c.done()) << "phase " << to_string(c.phase()) << " after " << r.seconds << " s";
  EXPECT_LT(distance(r.final_pose, {}), options.distance_threshold_m);
  EXPECT_LT(std::abs(angle_diff(r.final_pose.theta, 0.0)), options.angle_threshold_rad);
  EXPECT_FALSE(r.turned_with_v);
  EXPECT_LE(r.max_abs_v, options.limits.max_v_mps + 1e-12);
  EXPECT_LE(r.max_abs_w, options.limits.max_w_radps + 1e-12);
  EXPECT_LE(r.max_dv, options.limits.max_accel_mps2 * 0.02 + 1e-12);
  EXPECT_LE(r.max_dw, options.limits.max_angular_accel_radps2 * 0.02 + 1e-12);
}

TEST(RtrController, TurnsFirstThenDrives) {
  RtrController c;
  ASSERT_TRUE(c.set_path({{0, 1, kPi / 2}}, {}));
  EXPECT_EQ(c.phase(), RtrPhase::kTurning);
  const VelocityCommand first = c.update({}, 0.02);
  EXPECT_EQ(first.v_mps, 0.0);
  EXPECT_GT(first.w_radps, 0.0);  // goal is to the left: counter-clockwise
  drive(c, {}, 60);
  EXPECT_TRUE(c.done());
}

TEST(RtrController, WaypointAlreadyReachedIsSkipped) {
  RtrController c;
  ASSERT_TRUE(c.set_path({{0.01, 0, 0}, {1, 0, 0}}, {}));
  EXPECT_EQ(c.target_index(), 1u);
}

TEST(RtrController, EmptyPathIdlesAndStops) {
  RtrController c;
  ASSERT_TRUE(c.set_path({}, {}));
  EXPECT_EQ(c.phase(), RtrPhase::kIdle);
  const VelocityCommand cmd = c.update({}, 0.02);
  EXPECT_EQ(cmd.v_mps, 0.0);
  EXPECT_EQ(cmd.w_radps, 0.0);
}

TEST(RtrController, RejectsNonFinitePathsAndHoldsOnNonFinitePoses) {
  RtrController c;
  ASSERT_TRUE(c.set_path({{2, 0, 0}}, {}));
  EXPECT_FALSE(c.set_path({{std::nan(""), 0, 0}}, {}));
  EXPECT_EQ(c.num_waypoints(), 1u);
  Pose2 pose;
  for (int i = 0; i < 50; ++i) pose = step(pose, c.update(pose, 0.02), 0.02);
  const VelocityCommand before = c.update(pose, 0.02);
  const VelocityCommand held = c.update({std::nan(""), 0, 0}, 0.02);
  EXPECT_EQ(held.v_mps, before.v_mps);
  EXPECT_EQ(held.w_radps, before.w_radps);
  EXPECT_TRUE(std::isfinite(c.update(pose, std::nan("")).v_mps));
}

TEST(RtrController, ReorientsAfterBeingPushedPastTheWaypoint) {
  RtrController c;
  ASSERT_TRUE(c.set_path({{1, 0, 0}}, {}));
  Pose2 pose;
  for (int i = 0; i < 20; ++i) pose = step(pose, c.update(pose, 0.02), 0.02);
  EXPECT_EQ(c.phase(), RtrPhase::kDriving);
  c.update({1.5, 0, 0}, 0.02);  // teleported past the goal: bearing error pi
  EXPECT_EQ(c.phase(), RtrPhase::kTurning);
  drive(c, {1.5, 0, 0}, 60);
  EXPECT_TRUE(c.done());
}

TEST(RtrController, InvalidOptionsAreRefused) {
  RtrOptions bad;
  bad.kw = 0;
  EXPECT_THROW(RtrController{bad}, std::invalid_argument);
  bad = {};
  bad.limits.max_v_mps = -1;
  EXPECT_THROW(RtrController{bad}, std::invalid_argument);
}

// Speed shaping (issue 16): through gentle bends without stopping, faster than stop-and-turn,
// never over the limits, still ending at the goal.
TEST(RtrController, ShapedSpeedDrivesThroughGentleBendsFasterThanStopAndTurn) {
  const std::vector<Pose2> bends = {{1, 0, 0}, {2, 0.3, 0.3}, {3, 0.3, 0}, {4, 0.0, -0.3}};
  RtrOptions plain;
  RtrOptions shaped;
  shaped.shape_speed = true;
  RtrController a(plain);
  RtrController b(shaped);
  ASSERT_TRUE(a.set_path(bends, {}));
  ASSERT_TRUE(b.set_path(bends, {}));
  const DriveResult ra = drive(a, {}, 120);
  const DriveResult rb = drive(b, {}, 120);
  ASSERT_TRUE(a.done());
  ASSERT_TRUE(b.done()) << "phase " << to_string(b.phase()) << " after " << rb.seconds << " s";
  EXPECT_LT(distance(rb.final_pose, bends.back()), shaped.distance_threshold_m);
  EXPECT_LT(rb.seconds, 0.8 * ra.seconds) << "shaped " << rb.seconds << " s, stop-and-turn " << ra.seconds << " s";
  EXPECT_LE(rb.max_abs_v, shaped.limits.max_v_mps + 1e-12);
  EXPECT_LE(rb.max_dv, shaped.limits.max_accel_mps2 * 0.02 + 1e-12);
  EXPECT_LE(rb.max_dw, shaped.limits.max_angular_accel_radps2 * 0.02 + 1e-12);
}

TEST(RtrController, ShapedSpeedStopsForASharpTurnAndKeepsTheOutsideLimit) {
  RtrOptions shaped;
  shaped.shape_speed = true;
  RtrController c(shaped);
  c.set_speed_limit(0.15);
  // A right angle at (1, 0): the robot must come (nearly) to rest there and turn in place.
  ASSERT_TRUE(c.set_path({{1, 0, 0}, {1, 1, kPi / 2}}, {}));
  Pose2 pose;
  double max_v = 0.0;
  double v_at_corner = 1.0;
  for (double t = 0; t < 60 && !c.done(); t += 0.02) {
    const VelocityCommand cmd = c.update(pose, 0.02);
    max_v = std::max(max_v, cmd.v_mps);
    if (std::hypot(pose.x - 1.0, pose.y) < 0.06) v_at_corner = std::min(v_at_corner, std::abs(cmd.v_mps));
    pose = step(pose, cmd, 0.02);
  }
  EXPECT_TRUE(c.done());
  EXPECT_LE(max_v, 0.15 + 1e-12);
  EXPECT_LT(v_at_corner, 0.01);
}

TEST(VelocityLimiter, ClampsMagnitudeAndRate) {
  VelocityLimits limits;
  VelocityLimiter l(limits);
  VelocityCommand out = l.apply({10, -10}, 0.1);
  EXPECT_DOUBLE_EQ(out.v_mps, limits.max_accel_mps2 * 0.1);
  EXPECT_DOUBLE_EQ(out.w_radps, -limits.max_angular_accel_radps2 * 0.1);
  for (int i = 0; i < 100; ++i) out = l.apply({10, -10}, 0.1);
  EXPECT_DOUBLE_EQ(out.v_mps, limits.max_v_mps);
  EXPECT_DOUBLE_EQ(out.w_radps, -limits.max_w_radps);
  const VelocityCommand held = l.apply({std::nan(""), 0}, 0.1);
  EXPECT_EQ(held.v_mps, out.v_mps);
}

}  // namespace
}  // namespace botlab
