#pragma once
// Turns the simulation's outputs into BotLab LCM messages on BotLab's channels (channels.hpp):
// MBOT_ENCODERS, MBOT_IMU, ODOMETRY, LIDAR, TRUE_POSE, and hands each encoded message, with its
// delivery time on the simulated clock, to a publish function: a log file or a live LCM.
// Optionally also MBOT_MOTOR_COMMAND: the body-velocity commands the firmware received, at the
// tick that received them (message utime: the command's own), as BotLab's robot logs hold
// them, so `botlab-sim --cmd-log` replays a simulated log. Skip them on a live LCM the
// commands come from: they are on it already.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "botlab/messages/log_file.hpp"
#include "sim/lib/outputs.hpp"

namespace lcm {
class LCM;
}

namespace botlab::sim {

using PublishFn =
    std::function<void(TimestampUs delivery_us, const std::string& channel, const std::vector<uint8_t>& data)>;

// Writes to a log; the event timestamps are the delivery times (simulated time).
PublishFn log_publisher(LogWriter& writer);
// Publishes live; LCM stamps what it logs with wall time.
PublishFn lcm_publisher(lcm::LCM& lcm);

class MessageObserver : public SimObserver {
 public:
  enum class Commands { kPublish, kSkip };
  explicit MessageObserver(PublishFn publish, Commands commands = Commands::kPublish);

  void on_encoders(const EncoderReading& reading) override;
  void on_imu(const ImuReading& reading) override;
  void on_odometry(TimestampUs utime, const Pose2& pose) override;
  void on_lidar(const LidarScan& scan) override;
  void on_true_pose(const StampedPose2& pose) override;
  void on_command(TimestampUs now_us, const MotorCommand& command) override;

  uint64_t messages() const { return messages_; }

 private:
  template <class Message>
  void publish(TimestampUs delivery_us, const char* channel, const Message& msg);

  PublishFn publish_;
  Commands commands_;
  std::vector<uint8_t> buffer_;
  uint64_t messages_ = 0;
};

}  // namespace botlab::sim
