#pragma once
// The mbot_bridge node: relays between the firmware link (FirmwareLink, no LCM) and LCM.
//   firmware -> LCM: encoders -> MBOT_ENCODERS (mbot_encoder_t), IMU -> MBOT_IMU (mbot_imu_t),
//                    odometry -> ODOMETRY (odometry_t), status -> MBOT_STATUS
//                    (mbot_firmware_status_t); banner and calibration data are logged.
//   LCM -> firmware: MBOT_MOTOR_COMMAND (mbot_motor_command_t) -> velocity command,
//                    RESET_ODOMETRY (reset_odometry_t), MBOT_TIMESYNC (timestamp_t) -> time sync.
// Message stamps pass through unchanged: the firmware stamps in host time (FirmwareLink).
#include <chrono>
#include <functional>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "botlab/bridge/firmware_link.hpp"
#include "botlab/messages/channels.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/reset_odometry_t.hpp"
#include "lcmtypes/timestamp_t.hpp"

namespace botlab::bridge {

struct BridgeNodeOptions {
  FirmwareLinkOptions link;
  std::string encoders_channel = channels::kEncoders;
  std::string imu_channel = channels::kImu;
  std::string odometry_channel = channels::kOdometry;
  std::string status_channel = channels::kFirmwareStatus;
  std::string motor_command_channel = channels::kMotorCommand;
  std::string reset_odometry_channel = channels::kResetOdometry;
  std::string timesync_channel = channels::kTimesync;
};

class BridgeNode {
 public:
  // log receives one line per link event, boot banner and calibration report; may be empty.
  BridgeNode(lcm::LCM& lcm, BridgeNodeOptions options, std::function<void(const std::string&)> log = {});
  BridgeNode(const BridgeNode&) = delete;
  BridgeNode& operator=(const BridgeNode&) = delete;
  ~BridgeNode();

  // Waits at most max_wait (less when the link has timed work due) for serial or LCM input,
  // then handles what arrived and services the link. False if waiting or LCM failed.
  bool spin_once(std::chrono::milliseconds max_wait);

  const FirmwareLink& link() const { return link_; }

 private:
  FirmwareHandlers handlers();
  void on_motor_command(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::mbot_motor_command_t* msg);
  void on_reset_odometry(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::reset_odometry_t* msg);
  void on_timesync(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::timestamp_t* msg);
  void log(const std::string& line) const;

  lcm::LCM& lcm_;
  BridgeNodeOptions options_;
  std::function<void(const std::string&)> log_;
  FirmwareLink link_;
  int last_imu_ = -1;  // (imu_kind << 8 | imu_load) of the last status, -1 before the first
  lcm::Subscription* motor_command_subscription_ = nullptr;
  lcm::Subscription* reset_odometry_subscription_ = nullptr;
  lcm::Subscription* timesync_subscription_ = nullptr;
};

}  // namespace botlab::bridge
