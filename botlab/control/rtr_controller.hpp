#pragma once
// Rotate-translate-rotate waypoint following, the BotLab motion controller: turn in place
// towards the next waypoint (w = kw * alpha, v = 0), then drive to it (v = kd * d) correcting the
// heading on the way (w = kw * alpha), and at the last waypoint turn to its heading. alpha is the
// bearing error to the waypoint, d the distance to it. Commands pass through a VelocityLimiter.
#include <cstddef>
#include <limits>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/control/velocity_limiter.hpp"

namespace botlab {

struct RtrOptions {
  double kw = 0.8;                     // [rad/s per rad] turn gain
  double kd = 0.5;                     // [m/s per m] drive gain
  double distance_threshold_m = 0.05;  // a waypoint is reached within this distance
  double angle_threshold_rad = 0.07;   // turning ends (driving starts) within this bearing error
  // While driving, a bearing error beyond this (e.g. after overshooting) turns in place again.
  double reorient_threshold_rad = 0.8;
  // Turn to the last waypoint's heading once there. Intermediate headings are ignored: the
  // turn towards the next waypoint replaces them.
  bool align_final_heading = true;
  VelocityLimits limits;
  // Speed shaping (issue 16; off by default, BotLab's RTR as above). On: an intermediate waypoint
  // is driven through without stopping when the bearing to the next one is within
  // reorient_threshold_rad, and the forward speed is the least of
  //   - max_v, and an outside limit (set_speed_limit: e.g. from the clearance to the walls);
  //   - max_v (1 - |alpha| / reorient_threshold_rad): slower while the heading is off;
  //   - sqrt(v_turn^2 + 2 shaping_decel_mps2 d): braking in time for the turn at the waypoint
  //     ahead (d away), where v_turn = max_v (1 - turn / reorient_threshold_rad) for the turn
  //     angle between the segments meeting there (0 at the last waypoint, so kd d still ends it).
  bool shape_speed = false;
  double shaping_decel_mps2 = 0.5;

  void check() const;  // throws std::invalid_argument naming the field (gains, thresholds, limits)
};

enum class RtrPhase { kIdle, kTurning, kDriving, kFinalTurn, kDone };
const char* to_string(RtrPhase phase);

class RtrController {
 public:
  explicit RtrController(RtrOptions options = {});

  // Starts following `waypoints` from the first one not already within the distance
  // threshold of `pose`. An empty path stops the robot (kIdle). Non-finite waypoints are
  // rejected: returns false and keeps the previous path.
  bool set_path(const std::vector<Pose2>& waypoints, const Pose2& pose);

  // The command for the robot at `pose`, dt_s after the previous update. A non-finite pose or
  // dt holds the previous command (rate limits still apply on the next valid update).
  VelocityCommand update(const Pose2& pose, double dt_s);

  RtrPhase phase() const { return phase_; }
  std::size_t target_index() const { return target_; }
  std::size_t num_waypoints() const { return path_.size(); }
  bool done() const { return phase_ == RtrPhase::kDone; }
  // An upper bound on the forward speed [m/s] used while shape_speed is on (default +infinity).
  void set_speed_limit(double v_mps) { speed_limit_mps_ = v_mps; }

 private:
  void advance(const Pose2& pose);
  double shaped_speed(const Pose2& pose, double alpha, double d) const;
  double turn_angle_at(std::size_t i) const;

  RtrOptions options_;
  VelocityLimiter limiter_;
  std::vector<Pose2> path_;
  std::size_t target_ = 0;
  RtrPhase phase_ = RtrPhase::kIdle;
  double speed_limit_mps_ = std::numeric_limits<double>::infinity();
};

}  // namespace botlab
