#pragma once
// The simulation loop: the world, the true robot (motors, slip, body, collisions), its sensors
// (encoders, IMU, lidar) and the firmware's drive loop, on one simulated clock.
//
// Time is integer microseconds from 0. The loop advances from event to event: physics steps of
// at most 1 / physics_rate_hz, cut so that every firmware tick and every TRUE_POSE sample falls
// exactly on a step boundary. At each boundary, in this order: the lidar rays taken during the
// step and any scan they complete, the firmware tick (it polls the command source, reads the
// sensors, publishes odometry, encoders and IMU, and sets the duties held until its next tick),
// then TRUE_POSE. A run is a pure function of the world, the options (seed included) and the
// commands: the same inputs give the same outputs, bit for bit, however run_until is chunked.
#include <memory>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/common/time.hpp"
#include "sim/lib/commands.hpp"
#include "sim/lib/encoder_model.hpp"
#include "sim/lib/firmware_sil.hpp"
#include "sim/lib/imu_model.hpp"
#include "sim/lib/lidar_model.hpp"
#include "sim/lib/motor_model.hpp"
#include "sim/lib/outputs.hpp"
#include "sim/lib/robot_body.hpp"
#include "sim/lib/slip_model.hpp"
#include "sim/lib/world.hpp"

namespace botlab::sim {

// A contact ends when the footprint is this far clear of every wall [m].
inline constexpr double kContactReleaseM = 0.001;

struct SimOptions {
  uint64_t seed = 1;
  Pose2 start_pose;                  // true pose at time 0, in the world frame
  double physics_rate_hz = 1000.0;   // largest physics step 1 / rate, >= the firmware rate
  double true_pose_rate_hz = 100.0;  // TRUE_POSE (OptiTrack in BotLab logs, ~100 Hz), > 0
  RobotOptions robot;
  MotorOptions motors;
  SlipOptions slip;
  EncoderOptions encoders;
  ImuOptions imu;
  LidarOptions lidar;
  FirmwareOptions firmware;

  void check() const;  // throws std::invalid_argument naming the first field out of range
};

struct SimStats {
  // A contact starts when the footprint presses into a wall and ends when it has moved more than
  // kContactReleaseM clear of every wall, so a robot jittering against a wall makes one
  // collision, not many.
  uint64_t collisions = 0;     // contacts started
  uint64_t contact_steps = 0;  // physics steps in which the footprint pressed into a wall
  uint64_t lidar_scans = 0;
  FirmwareCounters firmware;
};

class Simulation {
 public:
  // Throws std::invalid_argument for bad options, and for a start pose that is not finite, lies
  // outside the world's grid, or puts the footprint into a wall (the message names the cell).
  // The command source must outlive the simulation; observers are added with add_observer.
  Simulation(const World& world, const SimOptions& options, CommandSource& commands);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // The observer must outlive the simulation (or the runs it watches).
  void add_observer(SimObserver& observer);

  // Runs until now_us() >= end_us. Time 0's events happen on the first call.
  void run_until(TimestampUs end_us);

  TimestampUs now_us() const { return now_us_; }
  const Pose2& true_pose() const;
  const SimStats& stats() const;
  const SimOptions& options() const { return options_; }
  // The firmware in the loop (its counters, its calibration sweep).
  const FirmwareSil& firmware() const;

 private:
  struct Parts;
  void start();
  void physics_step(TimestampUs to_us);
  void firmware_tick();
  TimestampUs next_event_us() const;

  const World& world_;
  SimOptions options_;
  CommandSource& commands_;
  std::unique_ptr<Parts> parts_;
  std::vector<SimObserver*> observers_;
  TimestampUs now_us_ = 0;
  bool started_ = false;
};

}  // namespace botlab::sim
