// ScanGuard: the follower's forward speed limit from the lidar's own returns. On an ideal
// unicycle driven by the speed-shaped RTR controller: a goal behind a wall the map did not show
// is approached and the robot stops short of the wall; a wall beside the path does not slow it.
#include "botlab/control/scan_guard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "botlab/control/rtr_controller.hpp"

namespace botlab {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFootprintM = 0.10;
constexpr double kMinRangeM = 0.15;  // the RPLidar A1's: nothing nearer is reported

Pose2 step(const Pose2& p, VelocityCommand c, double dt) {
  const double th = p.theta + c.w_radps * dt / 2;
  return {p.x + c.v_mps * dt * std::cos(th), p.y + c.v_mps * dt * std::sin(th), wrap_angle(p.theta + c.w_radps * dt)};
}

// A wall along the line x = wall_x (every 1 cm from y = -1 to 1) as a 360-ray lidar at `pose`
// sees it: the returns within the lidar's range limits.
std::vector<Point2> scan_of_wall_x(const Pose2& pose, double wall_x) {
  std::vector<Point2> out;
  for (int i = 0; i < 360; ++i) {
    const double a = pose.theta + 2.0 * kPi * i / 360.0;
    const double c = std::cos(a);
    if (c <= 1e-9) continue;
    const double r = (wall_x - pose.x) / c;
    const Point2 p{pose.x + r * c, pose.y + r * std::sin(a)};
    if (r < kMinRangeM || r > 12.0 || std::abs(p.y) > 1.0) continue;
    out.push_back(p);
  }
  return out;
}

// A wall along y = wall_y (x from -1 to 3).
std::vector<Point2> scan_of_wall_y(const Pose2& pose, double wall_y) {
  std::vector<Point2> out;
  for (int i = 0; i < 360; ++i) {
    const double a = pose.theta + 2.0 * kPi * i / 360.0;
    const double s = std::sin(a);
    if (std::abs(s) <= 1e-9 || (wall_y - pose.y) / s <= 0.0) continue;
    const double r = (wall_y - pose.y) / s;
    const Point2 p{pose.x + r * std::cos(a), wall_y};
    if (r < kMinRangeM || r > 12.0 || p.x < -1.0 || p.x > 3.0) continue;
    out.push_back(p);
  }
  return out;
}

RtrOptions shaped() {
  RtrOptions o;
  o.kd = 1.5;
  o.kw = 2.5;
  o.shape_speed = true;
  o.distance_threshold_m = 0.01;
  return o;
}

struct Drive {
  Pose2 pose;
  double seconds = 0.0;
  double closest_m = std::numeric_limits<double>::infinity();  // footprint centre to the wall
  double max_v = 0.0;
};

// Drives to `goal` for at most `seconds`, a scan every 0.1 s, a command every 0.01 s.
template <class Scan, class Gap>
Drive drive(bool guarded, Pose2 goal, double seconds, Scan scan, Gap gap) {
  RtrController rtr(shaped());
  ScanGuard guard;
  Drive d;
  rtr.set_path({goal}, d.pose);
  const double dt = 0.01;
  for (int k = 0; d.seconds < seconds && !rtr.done(); ++k, d.seconds += dt) {
    if (k % 10 == 0) guard.add_scan(static_cast<TimestampUs>(d.seconds * 1e6), scan(d.pose));
    rtr.set_speed_limit(guarded ? guard.speed_limit(d.pose) : std::numeric_limits<double>::infinity());
    const VelocityCommand cmd = rtr.update(d.pose, dt);
    d.max_v = std::max(d.max_v, cmd.v_mps);
    d.pose = step(d.pose, cmd, dt);
    d.closest_m = std::min(d.closest_m, gap(d.pose));
  }
  return d;
}

TEST(ScanGuard, StopsShortOfAWallTheMapDidNotShow) {
  // The goal lies 5 cm behind a wall face at x = 1 (the map had no wall there).
  const Pose2 goal{1.05, 0.0, 0.0};
  auto scan = [](const Pose2& p) { return scan_of_wall_x(p, 1.0); };
  auto gap = [](const Pose2& p) { return 1.0 - p.x; };
  const Drive blind = drive(false, goal, 10.0, scan, gap);
  EXPECT_LT(blind.closest_m, kFootprintM);  // without the guard: through the wall
  const Drive guarded = drive(true, goal, 10.0, scan, gap);
  EXPECT_GE(guarded.closest_m, 0.165);  // stopped 0.17 m from the returns, less the last step
  EXPECT_LE(guarded.closest_m, 0.2);    // and not far before
  EXPECT_GT(guarded.max_v, 0.35);       // at speed until the wall came near
  // Stopped there, it stays there: the wall is kept in view (0.17 m is beyond the 0.15 m minimum range).
  ScanGuard guard;
  for (int k = 0; k < 50; ++k) guard.add_scan(k * 100000, scan(guarded.pose));
  EXPECT_EQ(guard.speed_limit(guarded.pose), 0.0);
}

TEST(ScanGuard, AWallBesideThePathDoesNotSlowTheRobot) {
  // Along a wall 0.17 m to the side (the planner's radius at a door jamb): the same drive.
  const Pose2 goal{2.0, 0.0, 0.0};
  auto scan = [](const Pose2& p) { return scan_of_wall_y(p, 0.17); };
  auto gap = [](const Pose2& p) { return 0.17 - p.y; };
  const Drive blind = drive(false, goal, 20.0, scan, gap);
  const Drive guarded = drive(true, goal, 20.0, scan, gap);
  EXPECT_NEAR(guarded.seconds, blind.seconds, 1e-9);
  EXPECT_NEAR(guarded.pose.x, 2.0, 0.01);
}

TEST(ScanGuard, RemembersAWallNearerThanTheLidarsMinimumRange) {
  ScanGuard guard;
  // Seen from 0.5 m away, then the robot (by odometry) is at 0.12 m: no scan shows the wall now.
  guard.add_scan(0, scan_of_wall_x(Pose2{0.5, 0.0, 0.0}, 1.0));
  guard.add_scan(100000, {});
  EXPECT_EQ(guard.speed_limit(Pose2{0.88, 0.0, 0.0}), 0.0);
  EXPECT_GT(guard.speed_limit(Pose2{0.5, 0.0, 0.0}), 0.3);
  EXPECT_EQ(guard.speed_limit(Pose2{0.88, 0.0, kPi}), std::numeric_limits<double>::infinity());  // facing away
  guard.add_scan(1200000, {});  // more than memory_s later: forgotten
  EXPECT_EQ(guard.speed_limit(Pose2{0.88, 0.0, 0.0}), std::numeric_limits<double>::infinity());
}

TEST(ScanGuard, LimitIsTheBrakingSpeed) {
  ScanGuard guard;
  guard.add_scan(0, {{1.0, 0.0}});
  const double travel = 1.0 - 0.17;
  EXPECT_NEAR(guard.speed_limit(Pose2{}), std::sqrt(2.0 * 0.5 * travel), 1e-12);
  // Off to the side by 0.1 m: the robot may go until it is 0.17 m from the point.
  EXPECT_NEAR(guard.speed_limit(Pose2{0.0, 0.1, 0.0}), std::sqrt(2.0 * 0.5 * (1.0 - std::sqrt(0.17 * 0.17 - 0.01))),
              1e-12);
  EXPECT_EQ(guard.speed_limit(Pose2{0.0, 0.13, 0.0}), std::numeric_limits<double>::infinity());
}

TEST(ScanGuard, RejectsBadOptions) {
  ScanGuardOptions o;
  o.decel_mps2 = 0.0;
  EXPECT_THROW(ScanGuard{o}, std::invalid_argument);
  o = {};
  o.stop_distance_m = 0.1;  // below the band's half width
  EXPECT_THROW(ScanGuard{o}, std::invalid_argument);
  o = {};
  o.memory_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ScanGuard{o}, std::invalid_argument);
}

}  // namespace
}  // namespace botlab
