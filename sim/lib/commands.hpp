#pragma once
// Velocity commands and where they come from. A CommandSource is polled by the simulation at
// every firmware loop tick, as the firmware drains its serial link once per loop; the commands it
// returns are those that have arrived since the previous poll. Sources others add (a path
// follower, an experiment script) implement this interface; a closed-loop source also implements
// SimObserver (outputs.hpp) to see the robot's odometry, lidar and pose.
#include <cstddef>
#include <vector>

#include "botlab/common/time.hpp"

namespace botlab::sim {

// A drive command, as the firmware's drive loop takes them (mbot_drive_command: a kind and two
// values). MBOT_MOTOR_COMMAND is a body velocity; wheel speeds, open-loop duties and the
// calibration run are the firmware's other commands (mbot_protocol topics), for experiments
// (step responses, calibration sweeps).
struct MotorCommand {
  enum class Kind {
    kBodyVelocity,    // a = v [m/s] forward, b = w [rad/s] counter-clockwise
    kWheelSpeeds,     // a = left, b = right wheel speed [m/s]
    kWheelDuties,     // a = left, b = right PWM duty in [-1, 1], open loop
    kCalibrationRun,  // start the firmware's calibration mode (the PWM sweep); a, b unused
  };
  TimestampUs utime = 0;  // arrival time on the simulated clock [us]
  Kind kind = Kind::kBodyVelocity;
  double a = 0.0;
  double b = 0.0;

  static MotorCommand body_velocity(TimestampUs utime, double v_mps, double w_radps) {
    return {utime, Kind::kBodyVelocity, v_mps, w_radps};
  }
  static MotorCommand wheel_speeds(TimestampUs utime, double left_mps, double right_mps) {
    return {utime, Kind::kWheelSpeeds, left_mps, right_mps};
  }
  static MotorCommand wheel_duties(TimestampUs utime, double left, double right) {
    return {utime, Kind::kWheelDuties, left, right};
  }
  static MotorCommand calibration_run(TimestampUs utime) { return {utime, Kind::kCalibrationRun, 0.0, 0.0}; }
};

class CommandSource {
 public:
  virtual ~CommandSource() = default;
  // Appends, in arrival order, the commands that arrived at or before now_us and were not
  // returned by an earlier poll. now_us never decreases between calls.
  virtual void poll(TimestampUs now_us, std::vector<MotorCommand>& arrived) = 0;
};

// A fixed, time-ordered list of commands (a script, or commands read from a log), each delivered
// once its utime has come.
class CommandList : public CommandSource {
 public:
  // Throws std::invalid_argument if the commands are not in non-decreasing time order.
  explicit CommandList(std::vector<MotorCommand> commands);
  void poll(TimestampUs now_us, std::vector<MotorCommand>& arrived) override;

  // Time of the last command, or 0 for an empty list.
  TimestampUs last_time_us() const;

 private:
  std::vector<MotorCommand> commands_;
  std::size_t next_ = 0;
};

}  // namespace botlab::sim
