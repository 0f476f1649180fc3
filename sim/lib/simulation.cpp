#include "sim/lib/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace botlab::sim {
namespace {

TimestampUs period_us(double rate_hz) { return static_cast<TimestampUs>(std::llround(1e6 / rate_hz)); }

}  // namespace

void SimOptions::check() const {
  const SimOptions& o = *this;
  o.robot.check();
  o.motors.check();
  o.slip.check();
  o.encoders.check();
  o.imu.check();
  o.lidar.check();
  o.firmware.check();
  if (!(std::isfinite(o.physics_rate_hz) && o.physics_rate_hz >= o.firmware.loop_rate_hz && o.physics_rate_hz <= 1e6)) {
    throw std::invalid_argument(
        "SimOptions: physics_rate_hz must be at least firmware.loop_rate_hz and at most 1e6 Hz");
  }
  if (!(std::isfinite(o.true_pose_rate_hz) && o.true_pose_rate_hz > 0.0 && o.true_pose_rate_hz <= 1e6)) {
    throw std::invalid_argument("SimOptions: true_pose_rate_hz must be in (0, 1e6] Hz");
  }
}

struct Simulation::Parts {
  Parts(const World& world, const SimOptions& o)
      : body(world, o.robot, o.start_pose),
        left_motor(o.motors.left, o.motors, Rng(o.seed, "left_motor")),
        right_motor(o.motors.right, o.motors, Rng(o.seed, "right_motor")),
        left_encoder(o.encoders),
        right_encoder(o.encoders),
        slip(o.slip, o.seed),
        imu(o.imu, o.seed),
        firmware(o.firmware),
        physics_step_us(period_us(o.physics_rate_hz)),
        firmware_period_us(o.firmware.period_us()),
        true_pose_period_us(1e6 / o.true_pose_rate_hz) {
    if (o.lidar.enabled) lidar.emplace(o.lidar, world, o.seed);
  }

  RobotBody body;
  WheelMotor left_motor;
  WheelMotor right_motor;
  WheelEncoder left_encoder;
  WheelEncoder right_encoder;
  SlipModel slip;
  ImuModel imu;
  std::optional<LidarModel> lidar;
  FirmwareSil firmware;

  TimestampUs physics_step_us;
  TimestampUs firmware_period_us;
  double true_pose_period_us;
  uint64_t firmware_ticks = 0;  // ticks done; the next is at firmware_ticks * period
  uint64_t true_poses = 0;      // samples done
  TimestampUs next_firmware_us = 0;
  TimestampUs next_true_pose_us = 0;

  double left_duty = 0.0;
  double right_duty = 0.0;
  WheelTruth wheels;
  double yaw_rate_radps = 0.0;  // true turn rate over the last physics step
  bool in_contact = false;
  SimStats stats;

  std::vector<MotorCommand> arrived;  // scratch, reused every tick
  std::vector<LidarScan> scans;       // scratch, reused every step
};

Simulation::Simulation(const World& world, const SimOptions& options, CommandSource& commands)
    : world_(world), options_((options.check(), options)), commands_(commands) {
  const Pose2& s = options_.start_pose;
  if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.theta)) {
    throw std::invalid_argument("start pose must be finite");
  }
  std::ostringstream where;
  where << "start pose (" << s.x << ", " << s.y << ", " << s.theta << ")";
  if (!world.in_grid({s.x, s.y})) {
    const Point2 hi = world.max_corner();
    where << " lies outside the world, which spans x [" << world.origin().x << ", " << hi.x << "), y ["
          << world.origin().y << ", " << hi.y << ") m";
    throw std::invalid_argument(where.str());
  }
  parts_ = std::make_unique<Parts>(world, options_);
  CellIndex cell;
  if (parts_->body.collider().overlaps({s.x, s.y}, &cell)) {
    const Point2 c = world.cell_center(cell);
    where << " is inside a wall: the footprint (radius " << options_.robot.footprint_radius_m
          << " m) overlaps wall cell (" << cell.x << ", " << cell.y << ") centred at (" << c.x << ", " << c.y << ")";
    throw std::invalid_argument(where.str());
  }
}

Simulation::~Simulation() = default;

void Simulation::add_observer(SimObserver& observer) { observers_.push_back(&observer); }

const Pose2& Simulation::true_pose() const { return parts_->body.pose(); }

const SimStats& Simulation::stats() const { return parts_->stats; }

const FirmwareSil& Simulation::firmware() const { return parts_->firmware; }

TimestampUs Simulation::next_event_us() const {
  return std::min({now_us_ + parts_->physics_step_us, parts_->next_firmware_us, parts_->next_true_pose_us});
}

void Simulation::start() {
  started_ = true;
  Parts& p = *parts_;
  firmware_tick();
  for (SimObserver* o : observers_) o->on_true_pose({0, p.body.pose()});
  p.true_poses = 1;
  p.next_true_pose_us = static_cast<TimestampUs>(std::llround(p.true_pose_period_us));
}

void Simulation::run_until(TimestampUs end_us) {
  if (!started_) start();
  Parts& p = *parts_;
  while (now_us_ < end_us) {
    physics_step(next_event_us());
    if (now_us_ == p.next_firmware_us) firmware_tick();
    if (now_us_ == p.next_true_pose_us) {
      for (SimObserver* o : observers_) o->on_true_pose({now_us_, p.body.pose()});
      ++p.true_poses;
      p.next_true_pose_us =
          static_cast<TimestampUs>(std::llround(static_cast<double>(p.true_poses) * p.true_pose_period_us));
    }
  }
}

void Simulation::physics_step(TimestampUs to_us) {
  Parts& p = *parts_;
  const double dt_s = us_to_seconds(to_us - now_us_);
  const Pose2 pose0 = p.body.pose();

  // Motors turn the wheels; encoders count the rotation; each tyre's own radius makes the rim
  // travel and slip takes some of it off the ground travel (robot_body.hpp, slip_model.hpp).
  const double left_motor_mps = p.left_motor.step(p.left_duty, dt_s);
  const double right_motor_mps = p.right_motor.step(p.right_duty, dt_s);
  const double left_radps = p.left_motor.angular_speed_radps();
  const double right_radps = p.right_motor.angular_speed_radps();
  p.left_encoder.advance(left_radps * dt_s);
  p.right_encoder.advance(right_radps * dt_s);
  const double left_radius_m = options_.robot.left_wheel_radius_m;
  const double right_radius_m = options_.robot.right_wheel_radius_m;
  const double to_rim_left = left_radius_m / options_.motors.fit_wheel_radius_m;
  const double to_rim_right = right_radius_m / options_.motors.fit_wheel_radius_m;
  const WheelSlip slip = p.slip.step(now_us_, dt_s, p.left_motor.drive_accel_mps2() * to_rim_left,
                                     p.right_motor.drive_accel_mps2() * to_rim_right, p.yaw_rate_radps);
  const double left_rim = left_radps * left_radius_m;
  const double right_rim = right_radps * right_radius_m;
  const double left_ground = left_rim * (1.0 - slip.left);
  const double right_ground = right_rim * (1.0 - slip.right);
  p.wheels = {left_motor_mps, right_motor_mps, left_rim, right_rim, left_ground, right_ground};

  const BodyStep step = p.body.step(left_ground, right_ground, dt_s);
  p.yaw_rate_radps = step.yaw_rate_radps;
  p.imu.integrate(step.yaw_rate_radps, step.forward_speed_mps, dt_s);

  if (step.move.contact) {
    ++p.stats.contact_steps;
    if (!p.in_contact) {
      p.in_contact = true;
      ++p.stats.collisions;
      const CollisionEvent event{to_us, p.body.pose(), step.move.wall_normal};
      for (SimObserver* o : observers_) o->on_collision(event);
    }
  } else if (p.in_contact && !p.body.collider().near_wall({p.body.pose().x, p.body.pose().y}, kContactReleaseM)) {
    p.in_contact = false;
  }

  if (p.lidar) {
    p.scans.clear();
    p.lidar->sweep(now_us_, pose0, to_us, p.body.pose(), p.scans);
    for (const LidarScan& scan : p.scans) {
      ++p.stats.lidar_scans;
      for (SimObserver* o : observers_) o->on_lidar(scan);
    }
  }
  now_us_ = to_us;
}

namespace {

// The raw 32-bit counter the firmware reads: the wheel's forward ticks times the wiring
// polarity, modulo 2^32 as the hardware counter wraps.
int32_t raw_counter(int64_t forward_ticks, int32_t polarity) {
  return static_cast<int32_t>(static_cast<uint32_t>(static_cast<uint64_t>(forward_ticks * polarity)));
}

}  // namespace

void Simulation::firmware_tick() {
  Parts& p = *parts_;
  p.arrived.clear();
  commands_.poll(now_us_, p.arrived);
  for (const MotorCommand& c : p.arrived) {
    for (SimObserver* o : observers_) o->on_command(now_us_, c);
  }
  const ImuSample imu = p.imu.read(now_us_);
  const FirmwareInputs inputs{raw_counter(p.left_encoder.ticks(), p.firmware.left_polarity()),
                              raw_counter(p.right_encoder.ticks(), p.firmware.right_polarity()), imu.gyro_z_radps};
  const FirmwareTick tick = p.firmware.tick(now_us_, inputs, p.arrived);
  p.left_duty = tick.left.duty;
  p.right_duty = tick.right.duty;
  p.stats.firmware = p.firmware.counters();

  const EncoderReading enc{now_us_, tick.left_ticks, tick.right_ticks, tick.left_delta, tick.right_delta};
  const ImuReading reading{now_us_,          tick.gyro_z_radps, tick.imu_yaw_rad,
                           imu.accel_x_mps2, imu.accel_y_mps2,  imu.accel_z_mps2};
  for (SimObserver* o : observers_) {
    o->on_odometry(now_us_, tick.odometry);
    o->on_encoders(enc);
    o->on_imu(reading);
    o->on_firmware_tick(tick, p.wheels);
  }
  ++p.firmware_ticks;
  p.next_firmware_us = static_cast<TimestampUs>(p.firmware_ticks) * p.firmware_period_us;
}

}  // namespace botlab::sim
