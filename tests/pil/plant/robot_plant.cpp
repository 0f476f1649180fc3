#include "robot_plant.hpp"

#include <cmath>
#include <stdexcept>

#include "board_wiring.hpp"
#include "open_floor.hpp"
#include "sim/lib/encoder_model.hpp"
#include "sim/lib/motor_model.hpp"
#include "sim/lib/robot_body.hpp"
#include "sim/lib/slip_model.hpp"
#include "sim/lib/world.hpp"

namespace botlab::pil {

struct RobotPlant::Parts {
  Parts(const sim::SimOptions& o, sim::World w)
      : options((o.check(), o)),
        world(std::move(w)),
        body(world, o.robot, o.start_pose),
        left_motor(o.motors.left, o.motors, Rng(o.seed, "left_motor")),
        right_motor(o.motors.right, o.motors, Rng(o.seed, "right_motor")),
        left_encoder(o.encoders),
        right_encoder(o.encoders),
        slip(o.slip, o.seed),
        imu(o.imu, o.seed),
        ticks_per_rad(static_cast<double>(o.encoders.ticks_per_wheel_rev()) / (2.0 * kPi)),
        left_pins(0, kLeftEncoderRawSign, ticks_per_rad),
        right_pins(1, kRightEncoderRawSign, ticks_per_rad) {}

  sim::SimOptions options;
  sim::World world;
  sim::RobotBody body;
  sim::WheelMotor left_motor;
  sim::WheelMotor right_motor;
  sim::WheelEncoder left_encoder;
  sim::WheelEncoder right_encoder;
  sim::SlipModel slip;
  sim::ImuModel imu;
  double ticks_per_rad;
  QuadraturePins left_pins;
  QuadraturePins right_pins;

  TimestampUs now_us = 0;
  double yaw_rate_radps = 0.0;  // true turn rate of the last step (slip demand input)
  double path_m = 0.0;
  double left_ground_mps = 0.0;
  double right_ground_mps = 0.0;
  std::vector<EncoderEdge> edges;  // scratch, reused every step
};

RobotPlant::RobotPlant(const sim::SimOptions& options) : RobotPlant(options, open_floor_world()) {}

RobotPlant::RobotPlant(const sim::SimOptions& options, sim::World world)
    : parts_(std::make_unique<Parts>(options, std::move(world))) {}

RobotPlant::~RobotPlant() = default;

const std::vector<EncoderEdge>& RobotPlant::step(TimestampUs dt_us, double m0_duty, double m1_duty) {
  if (dt_us <= 0) throw std::invalid_argument("plant step: dt must be > 0 us");
  Parts& p = *parts_;
  const double dt_s = us_to_seconds(dt_us);
  const double left_duty = kLeftMotorDirForwardSign * m0_duty;
  const double right_duty = kRightMotorDirForwardSign * m1_duty;

  // As Simulation::physics_step: motors, encoders, tyre radii, slip, body, IMU.
  p.left_motor.step(left_duty, dt_s);
  p.right_motor.step(right_duty, dt_s);
  const double left_radps = p.left_motor.angular_speed_radps();
  const double right_radps = p.right_motor.angular_speed_radps();
  const double left_angle0 = p.left_encoder.angle_rad();
  const double right_angle0 = p.right_encoder.angle_rad();
  const int64_t left_ticks0 = p.left_encoder.ticks();
  const int64_t right_ticks0 = p.right_encoder.ticks();
  p.left_encoder.advance(left_radps * dt_s);
  p.right_encoder.advance(right_radps * dt_s);

  const sim::SimOptions& o = p.options;
  const double to_rim_left = o.robot.left_wheel_radius_m / o.motors.fit_wheel_radius_m;
  const double to_rim_right = o.robot.right_wheel_radius_m / o.motors.fit_wheel_radius_m;
  const sim::WheelSlip slip = p.slip.step(p.now_us, dt_s, p.left_motor.drive_accel_mps2() * to_rim_left,
                                          p.right_motor.drive_accel_mps2() * to_rim_right, p.yaw_rate_radps);
  p.left_ground_mps = left_radps * o.robot.left_wheel_radius_m * (1.0 - slip.left);
  p.right_ground_mps = right_radps * o.robot.right_wheel_radius_m * (1.0 - slip.right);
  const sim::BodyStep body = p.body.step(p.left_ground_mps, p.right_ground_mps, dt_s);
  p.yaw_rate_radps = body.yaw_rate_radps;
  p.imu.integrate(body.yaw_rate_radps, body.forward_speed_mps, dt_s);
  p.path_m += std::abs(body.forward_speed_mps) * dt_s;
  p.now_us += dt_us;

  p.edges.clear();
  const int64_t step_ns = dt_us * 1000;
  p.left_pins.step(left_angle0, p.left_encoder.angle_rad(), left_ticks0, p.left_encoder.ticks(), step_ns, p.edges);
  p.right_pins.step(right_angle0, p.right_encoder.angle_rad(), right_ticks0, p.right_encoder.ticks(), step_ns, p.edges);
  sort_edges(p.edges);
  return p.edges;
}

sim::ImuSample RobotPlant::read_imu() { return parts_->imu.read(parts_->now_us); }

PlantTruth RobotPlant::truth() const {
  const Parts& p = *parts_;
  PlantTruth t;
  t.t_us = p.now_us;
  t.pose = p.body.pose();
  t.path_m = p.path_m;
  t.left = {p.left_motor.speed_mps(), p.left_ground_mps, p.left_encoder.ticks()};
  t.right = {p.right_motor.speed_mps(), p.right_ground_mps, p.right_encoder.ticks()};
  return t;
}

TimestampUs RobotPlant::now_us() const { return parts_->now_us; }

double RobotPlant::ticks_per_rad() const { return parts_->ticks_per_rad; }

}  // namespace botlab::pil
