#include "botlab/bridge/bridge_node.hpp"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <limits>

#include "botlab/messages/message_units.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_firmware_status_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/odometry_t.hpp"

namespace botlab::bridge {
namespace {

// mbot_encoder_t's deltas are int16 (BotLab's type); a larger delta is saturated, not wrapped.
lcmtypes::mbot_encoder_t to_lcm(const mbot_msg_encoders_t& m) {
  lcmtypes::mbot_encoder_t out;
  out.utime = m.utime_us;
  out.leftticks = m.left_ticks;
  out.rightticks = m.right_ticks;
  out.left_delta = saturate_int16(m.left_delta_ticks);
  out.right_delta = saturate_int16(m.right_delta_ticks);
  return out;
}

// The wire carries rad/s; mbot_imu_t carries deg/s, as BotLab's robots and logs do.
lcmtypes::mbot_imu_t to_lcm(const mbot_msg_imu_t& m) {
  lcmtypes::mbot_imu_t out;
  out.utime = m.utime_us;
  for (int i = 0; i < 3; ++i) {
    out.gyro[i] = static_cast<float>(m.gyro_radps[i] * kDegreesPerRadian);
    out.accel[i] = m.accel_mps2[i];
    out.mag[i] = m.mag_ut[i];
    out.tb_angles[i] = m.tb_angles_rad[i];
  }
  out.temp = m.temp_c;
  return out;
}

lcmtypes::odometry_t to_lcm(const mbot_msg_odometry_t& m) {
  lcmtypes::odometry_t out;
  out.utime = m.utime_us;
  out.x = m.x_m;
  out.y = m.y_m;
  out.theta = m.theta_rad;
  return out;
}

lcmtypes::mbot_firmware_status_t to_lcm(const mbot_msg_status_t& m) {
  lcmtypes::mbot_firmware_status_t out;
  out.utime = m.utime_us;
  out.uptime_us = static_cast<int64_t>(std::min<uint64_t>(m.uptime_us, INT64_MAX));
  out.loop_period_us = m.loop_period_us;
  out.loop_period_max_us = m.loop_period_max_us;
  out.exec_time_max_us = m.exec_time_max_us;
  out.exec_time_max_cycles = m.exec_time_max_cycles;
  out.loop_overruns = m.loop_overruns;
  out.rx_skipped_bytes = m.rx.skipped_bytes;
  out.rx_bad_length_checksum = m.rx.bad_length_checksum;
  out.rx_oversize = m.rx.oversize;
  out.rx_bad_payload_checksum = m.rx.bad_payload_checksum;
  out.rx_unknown_topic = m.rx.unknown_topic;
  out.rx_decode_failures = m.rx.decode_failures;
  out.command_timeouts = m.command_timeouts;
  out.imu_errors = m.imu_errors;
  out.fw_version_major = m.fw_version_major;
  out.fw_version_minor = m.fw_version_minor;
  out.fw_version_patch = m.fw_version_patch;
  out.protocol_version = m.protocol_version;
  out.calib_source = static_cast<int8_t>(m.calib_source);
  out.calib_valid = m.calib_valid;
  out.time_synced = m.time_synced;
  out.imu_kind = static_cast<int8_t>(m.imu_kind);
  out.imu_load = static_cast<int8_t>(m.imu_load);
  return out;
}

std::string version(unsigned major, unsigned minor, unsigned patch) {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
}

std::string describe(const mbot_msg_calib_data_t& c) {
  static const char* const kWrite[] = {"", ", write accepted", ", write REJECTED", ", write in use but NOT STORED"};
  const auto fit = [](const char* name, const mbot_msg_fit_t& f, bool valid) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " %s %.4f*duty%+.4f m/s%s", name, static_cast<double>(f.slope),
                  static_cast<double>(f.intercept_mps), valid ? "" : " (invalid)");
    return std::string(buf);
  };
  return std::string("calibration (") + (c.source == MBOT_CALIB_SOURCE_STORED ? "stored" : "defaults") +
         kWrite[c.write_result] + "):" + fit("left fwd", c.left.forward, c.valid_mask & MBOT_CALIB_VALID_LEFT_FORWARD) +
         fit("left bwd", c.left.backward, c.valid_mask & MBOT_CALIB_VALID_LEFT_BACKWARD) +
         fit("right fwd", c.right.forward, c.valid_mask & MBOT_CALIB_VALID_RIGHT_FORWARD) +
         fit("right bwd", c.right.backward, c.valid_mask & MBOT_CALIB_VALID_RIGHT_BACKWARD);
}

}  // namespace

BridgeNode::BridgeNode(lcm::LCM& lcm, BridgeNodeOptions options, std::function<void(const std::string&)> log)
    : lcm_(lcm), options_(std::move(options)), log_(std::move(log)), link_(options_.link, handlers()) {
  motor_command_subscription_ = lcm_.subscribe(options_.motor_command_channel, &BridgeNode::on_motor_command, this);
  reset_odometry_subscription_ = lcm_.subscribe(options_.reset_odometry_channel, &BridgeNode::on_reset_odometry, this);
  timesync_subscription_ = lcm_.subscribe(options_.timesync_channel, &BridgeNode::on_timesync, this);
}

BridgeNode::~BridgeNode() {
  lcm_.unsubscribe(motor_command_subscription_);
  lcm_.unsubscribe(reset_odometry_subscription_);
  lcm_.unsubscribe(timesync_subscription_);
}

void BridgeNode::log(const std::string& line) const {
  if (log_) log_(line);
}

FirmwareHandlers BridgeNode::handlers() {
  FirmwareHandlers h;
  h.on_encoders = [this](const mbot_msg_encoders_t& m) {
    const auto out = to_lcm(m);
    lcm_.publish(options_.encoders_channel, &out);
  };
  h.on_imu = [this](const mbot_msg_imu_t& m) {
    const auto out = to_lcm(m);
    lcm_.publish(options_.imu_channel, &out);
  };
  h.on_odometry = [this](const mbot_msg_odometry_t& m) {
    const auto out = to_lcm(m);
    lcm_.publish(options_.odometry_channel, &out);
  };
  h.on_status = [this](const mbot_msg_status_t& m) {
    const auto out = to_lcm(m);
    lcm_.publish(options_.status_channel, &out);
    const int imu = (m.imu_kind << 8) | m.imu_load;
    if (imu != last_imu_) {  // said once per firmware boot (and whenever it changes)
      last_imu_ = imu;
      if (m.imu_kind == MBOT_IMU_KIND_NONE) {
        log("firmware IMU: none found (odometry without the gyro)");
      } else if (m.imu_load == MBOT_IMU_LOAD_OK) {
        log(std::string("firmware IMU: ") + mbot_imu_kind_str(m.imu_kind) + " in use");
      } else {
        log(std::string("firmware IMU: ") + mbot_imu_kind_str(m.imu_kind) + " NOT LOADED (" +
            mbot_imu_load_str(m.imu_load) + "; odometry without the gyro)");
      }
    }
  };
  h.on_banner = [this](const mbot_msg_boot_banner_t& b) {
    std::string line = std::string("firmware booted: ") + b.text + " (firmware " +
                       version(b.fw_version_major, b.fw_version_minor, b.fw_version_patch) + ", protocol " +
                       std::to_string(b.protocol_version) + ")";
    if (b.protocol_version != MBOT_PROTOCOL_VERSION) {
      line += "; WARNING: this bridge speaks protocol " + std::to_string(MBOT_PROTOCOL_VERSION);
    }
    log(line);
  };
  h.on_calib_data = [this](const mbot_msg_calib_data_t& c) { log(describe(c)); };
  h.on_event = [this](const std::string& line) { log(line); };
  return h;
}

void BridgeNode::on_motor_command(const lcm::ReceiveBuffer*, const std::string&,
                                  const lcmtypes::mbot_motor_command_t* msg) {
  link_.send(mbot_msg_velocity_cmd_t{msg->utime, msg->trans_v, msg->angular_v});
}

void BridgeNode::on_reset_odometry(const lcm::ReceiveBuffer*, const std::string&,
                                   const lcmtypes::reset_odometry_t* msg) {
  link_.send(mbot_msg_reset_odometry_t{msg->x, msg->y, msg->theta});
}

void BridgeNode::on_timesync(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::timestamp_t* msg) {
  link_.send(mbot_msg_timesync_t{msg->utime});
}

bool BridgeNode::spin_once(std::chrono::milliseconds max_wait) {
  using Clock = FirmwareLink::Clock;
  const auto now = Clock::now();
  auto wait = max_wait;
  const auto deadline = link_.next_deadline();
  if (deadline < now + wait) {
    wait = std::chrono::ceil<std::chrono::milliseconds>(std::max(deadline - now, Clock::duration(0)));
  }
  pollfd fds[2] = {{lcm_.getFileno(), POLLIN, 0}, {link_.fd(), POLLIN, 0}};
  if (link_.wants_write()) fds[1].events |= POLLOUT;
  const nfds_t count = link_.fd() >= 0 ? 2 : 1;
  if (poll(fds, count, static_cast<int>(wait.count())) < 0 && errno != EINTR) return false;
  link_.service(Clock::now());
  if (fds[0].revents & POLLIN) {
    // Everything LCM has queued, so commands never pile up behind one message per wait.
    int handled;
    while ((handled = lcm_.handleTimeout(0)) > 0) {}
    if (handled < 0) return false;
  }
  // Commands queued just now go out without waiting for the next wake-up.
  if (link_.wants_write()) link_.service(Clock::now());
  return true;
}

}  // namespace botlab::bridge
