#pragma once
// Built-in open-loop command scripts, delivered at a fixed rate (like a motion controller's
// publishing loop) and ending with a stop command. Each returns a time-ordered command list.
#include <vector>

#include "botlab/common/time.hpp"
#include "sim/lib/commands.hpp"

namespace botlab::sim {

struct SquareScriptOptions {
  double side_m = 1.0;              // > 0
  double speed_mps = 0.25;          // > 0
  double turn_rate_radps = 0.7854;  // pi / 4, > 0: each 90 degree turn takes 2 s
  int laps = 1;                     // > 0
  bool counter_clockwise = true;    // turn left at the corners
  double rate_hz = 20.0;            // command publishing rate, > 0
};

// Drives `laps` squares: forward side_m at speed_mps, turn 90 degrees at turn_rate_radps, four
// times per lap; then one stop command. Open loop in velocity: the firmware's wheel control
// and the motor lag bend it, as they would on the robot.
std::vector<MotorCommand> square_script(const SquareScriptOptions& options);

// The same command at rate_hz from time 0 to duration_s, then one stop command.
std::vector<MotorCommand> constant_script(double trans_v_mps, double angular_v_radps, double duration_s,
                                          double rate_hz);

}  // namespace botlab::sim
