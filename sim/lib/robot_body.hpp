#pragma once
// The robot's body: differential-drive kinematics of the true robot, wheel slip, and motion
// through the world with the footprint collider.
//
// Wheel travel: the motors turn the wheels (angular speed); a wheel's rim speed is its angular
// speed times its own true radius, and its ground speed the rim speed less slip (slip_model.hpp).
// The true radii and track width may differ from the firmware's nominal geometry (the
// "realistic" preset, noise_presets.hpp): odometry, computed with the nominal numbers, then
// drifts from the truth as a real robot's does (Borenstein & Feng's systematic errors E_d, E_b).
//
// Motion over one step of dt with ground speeds gl, gr and track width b: v = (gl + gr)/2,
// w = (gr - gl)/b, integrated exactly along the arc (constant v, w over the step). The footprint
// is a circle, so rotation is never blocked; the translation goes through FootprintCollider::move.
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/common/time.hpp"
#include "mbot_core/params.h"
#include "sim/lib/collision.hpp"
#include "botlab/common/robot_model.hpp"
#include "sim/lib/world.hpp"

namespace botlab::sim {

// The nominal MBot Classic geometry, as the firmware believes it (mbot_core params.h).
inline constexpr double kNominalWheelRadiusM = MBOT_CLASSIC_WHEEL_RADIUS_M;  // 0.04183 m
inline constexpr double kNominalTrackWidthM = MBOT_CLASSIC_WHEEL_BASE_M;     // 0.15572 m

// The "realistic" robot's geometry errors against nominal (noise_presets.hpp). Both tyres are
// compressed under the robot's weight, so their rolling radii are below the nominal (odometry
// over-reads distance by ~0.65%), and they differ by 0.3% (0.13 mm: the robot veers right
// when odometry believes it drives straight, ~0.019 rad per metre); the effective track width
// (where the contact patches push) is 2 mm wider than the nominal, so odometry over-counts
// every turn by 1.3%. With these the open-loop 1 m square (--script square) ends with odometry
// RMS errors of ~0.08 m against ground truth; the real BotLab log's raw odometry has 0.086 m
// over its 25 s square.
inline constexpr double kRealisticLeftRadiusError = -0.005;   // -0.5%: 41.62 mm
inline constexpr double kRealisticRightRadiusError = -0.008;  // -0.8%: 41.50 mm
inline constexpr double kRealisticTrackWidthErrorM = 0.002;   // +2 mm (+1.3%): 157.72 mm

struct RobotOptions {
  // The true robot; the firmware's beliefs are separate (FirmwareOptions). Defaults: the
  // realistic robot above.
  double left_wheel_radius_m = kNominalWheelRadiusM * (1.0 + kRealisticLeftRadiusError);    // > 0
  double right_wheel_radius_m = kNominalWheelRadiusM * (1.0 + kRealisticRightRadiusError);  // > 0
  double track_width_m = kNominalTrackWidthM + kRealisticTrackWidthErrorM;                  // contact points, > 0
  double footprint_radius_m = kMbotClassic.footprint_radius_m;                              // collision circle, > 0

  void check() const;  // throws std::invalid_argument naming the first field out of range
};

// The pose after driving with constant body speeds v [m/s], w [rad/s] for dt [s], exact arc.
Pose2 integrate_arc(const Pose2& pose, double v_mps, double w_radps, double dt_s);

struct BodyStep {
  double forward_speed_mps = 0.0;  // actual speed along the heading over the step (after collision)
  double yaw_rate_radps = 0.0;     // actual rotation rate over the step
  FootprintMove move;
};

class RobotBody {
 public:
  // Throws std::invalid_argument when the options are bad. The world must outlive the body.
  RobotBody(const World& world, const RobotOptions& options, const Pose2& start);

  const Pose2& pose() const { return pose_; }
  const FootprintCollider& collider() const { return collider_; }

  // Moves with the given wheel ground speeds [m/s] for dt_s [s].
  BodyStep step(double left_ground_mps, double right_ground_mps, double dt_s);

 private:
  RobotOptions options_;
  FootprintCollider collider_;
  Pose2 pose_;
};

}  // namespace botlab::sim
