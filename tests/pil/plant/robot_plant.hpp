#pragma once
// The simulated MBot as the PIL harness's plant: the simulator's own models (sim/lib: WheelMotor,
// SlipModel, RobotBody, WheelEncoder, ImuModel) with the options and seeding botlab-sim uses, in
// an empty world, stepped by the caller with the duties the emulated firmware puts on the motor
// pins. No firmware inside: the firmware is the emulated binary.
//
// One step does what Simulation::physics_step (sim/lib/simulation.cpp) does for the robot, in
// the same order: motors -> wheel angular speeds -> encoders count the rotation -> tyre radii and
// slip give ground speeds -> the body moves along the arc -> the IMU integrates the true turn
// rate. Keep the two in step when the simulator's physics changes.
#include <cstdint>
#include <memory>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/common/time.hpp"
#include "quadrature_pins.hpp"
#include "sim/lib/imu_model.hpp"
#include "sim/lib/simulation.hpp"
#include "sim/lib/world.hpp"

namespace botlab::pil {

struct WheelState {
  double motor_mps = 0.0;     // angular speed x the fits' radius: what the encoders measure
  double ground_mps = 0.0;    // after tyre radius and slip: what moves the body
  int64_t forward_ticks = 0;  // encoder count, + forward (polarity not applied)
};

struct PlantTruth {
  TimestampUs t_us = 0;  // plant time since start
  Pose2 pose;            // true pose, starting at (0, 0, 0) (or the start pose in a world)
  double path_m = 0.0;   // distance the robot's centre travelled, sum of |ds|
  WheelState left;
  WheelState right;
};

class RobotPlant {
 public:
  // Uses seed, robot, motors, slip, encoders and imu of the options (botlab-sim's defaults
  // unless changed); throws std::invalid_argument for bad options.
  explicit RobotPlant(const sim::SimOptions& options);
  // The same robot in `world` (its walls stop the body, as in botlab-sim), starting at
  // options.start_pose in the world's frame; truth poses are then in that frame.
  RobotPlant(const sim::SimOptions& options, sim::World world);
  ~RobotPlant();
  RobotPlant(const RobotPlant&) = delete;
  RobotPlant& operator=(const RobotPlant&) = delete;

  // Advances dt_us > 0 with the duties on the motor pins held: m0/m1 the signed duty of M0/M1
  // (PWM high fraction, + while DIR is high; board_wiring.hpp maps it to the wheels). Returns the
  // encoder pin edges of the step in time order, offsets from the step's start.
  const std::vector<EncoderEdge>& step(TimestampUs dt_us, double m0_duty, double m1_duty);

  // The IMU sample at the current plant time (the mean rate since the previous sample), as the
  // simulator's ImuModel reads it; starts the next averaging interval.
  sim::ImuSample read_imu();

  PlantTruth truth() const;
  TimestampUs now_us() const;
  double ticks_per_rad() const;

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
};

}  // namespace botlab::pil
