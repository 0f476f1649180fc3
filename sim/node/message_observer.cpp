#include "sim/node/message_observer.hpp"

#include <lcm/lcm-cpp.hpp>

#include "botlab/messages/channels.hpp"
#include "botlab/messages/conversions.hpp"
#include "sim/node/sim_messages.hpp"

namespace botlab::sim {

PublishFn log_publisher(LogWriter& writer) {
  return [&writer](TimestampUs t, const std::string& channel, const std::vector<uint8_t>& data) {
    writer.write(t, channel, data);
  };
}

PublishFn lcm_publisher(lcm::LCM& lcm) {
  return [&lcm](TimestampUs, const std::string& channel, const std::vector<uint8_t>& data) {
    lcm.publish(channel, data.data(), static_cast<unsigned int>(data.size()));
  };
}

MessageObserver::MessageObserver(PublishFn publish, Commands commands)
    : publish_(std::move(publish)), commands_(commands) {}

template <class Message>
void MessageObserver::publish(TimestampUs delivery_us, const char* channel, const Message& msg) {
  buffer_.resize(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
  publish_(delivery_us, channel, buffer_);
  ++messages_;
}

void MessageObserver::on_encoders(const EncoderReading& r) {
  publish(r.utime, channels::kEncoders, to_encoder_message(r));
}

void MessageObserver::on_imu(const ImuReading& r) { publish(r.utime, channels::kImu, to_imu_message(r)); }

void MessageObserver::on_odometry(TimestampUs utime, const Pose2& pose) {
  publish(utime, channels::kOdometry, to_odometry_message(utime, pose));
}

void MessageObserver::on_lidar(const LidarScan& scan) {
  publish(scan.end_utime, channels::kLidar, to_lidar_message(scan));
}

void MessageObserver::on_true_pose(const StampedPose2& pose) {
  publish(pose.utime, channels::kTruePose, to_pose_message(pose));
}

void MessageObserver::on_command(TimestampUs now_us, const MotorCommand& command) {
  if (commands_ == Commands::kSkip || command.kind != MotorCommand::Kind::kBodyVelocity) return;
  publish(now_us, channels::kMotorCommand, to_motor_command_message(command));
}

}  // namespace botlab::sim
