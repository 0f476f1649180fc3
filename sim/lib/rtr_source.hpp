#pragma once
// Closed-loop driving in the simulator: the host's rotate-translate-rotate controller
// (botlab::RtrController, botlab/control) as a command source. It sees the robot's pose at the
// odometry rate (100 Hz, each firmware tick) and answers with a body-velocity command that the
// firmware receives at its next tick, 10 ms later, as a host on the serial link would.
//
// The pose it uses is either the firmware's ODOMETRY (what motion_controller uses on the robot
// without SLAM: dead reckoning, so the robot follows the path in the odometry frame and its
// true path drifts) or TRUE_POSE moved into the frame the robot started in (a perfect
// localisation, for comparison). Waypoints are in that start frame: (0, 0, 0) is where and how
// the robot starts. Once the path is done it sends zero commands, so the watchdog never fires.
#include <cstdint>
#include <optional>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/control/rtr_controller.hpp"
#include "sim/lib/commands.hpp"
#include "sim/lib/outputs.hpp"

namespace botlab::sim {

enum class RtrPoseSource { kOdometry, kTruePose };

struct RtrSourceOptions {
  RtrPoseSource pose_source = RtrPoseSource::kOdometry;
  Pose2 start_pose;       // the true start pose (SimOptions::start_pose), for kTruePose
  RtrOptions controller;  // gains, thresholds, velocity limits (defaults: BotLab's)
};

// The corners of a counter-clockwise square of side_m, `laps` times, starting and ending at
// the origin: (s, 0, pi/2), (s, s, pi), (0, s, -pi/2), (0, 0, 0) per lap. Throws
// std::invalid_argument unless side_m > 0 and laps > 0.
std::vector<Pose2> square_waypoints(double side_m, int laps);

class RtrCommandSource : public CommandSource, public SimObserver {
 public:
  // Throws std::invalid_argument for bad controller options or an empty or non-finite path.
  RtrCommandSource(std::vector<Pose2> waypoints, const RtrSourceOptions& options);

  void poll(TimestampUs now_us, std::vector<MotorCommand>& arrived) override;
  void on_odometry(TimestampUs utime, const Pose2& pose) override;
  void on_true_pose(const StampedPose2& pose) override;

  // Follows `waypoints` (start frame) from the next pose on instead of the path so far (the
  // controller starts it as set_path does). Throws std::invalid_argument as the constructor.
  void replace_path(std::vector<Pose2> waypoints);

  const RtrController& controller() const { return controller_; }
  bool done() const { return controller_.done(); }
  // When the controller first reported the path done, if it has.
  std::optional<TimestampUs> done_at_us() const { return done_at_us_; }
  uint64_t commands_sent() const { return commands_sent_; }

 private:
  void on_pose(TimestampUs utime, const Pose2& pose);

  std::vector<Pose2> waypoints_;
  RtrSourceOptions options_;
  RtrController controller_;
  std::optional<TimestampUs> last_pose_us_;
  bool path_replaced_ = false;
  std::vector<MotorCommand> pending_;
  std::optional<TimestampUs> done_at_us_;
  uint64_t commands_sent_ = 0;
};

}  // namespace botlab::sim
