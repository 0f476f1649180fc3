#pragma once
// The rplidar_driver node: the DriverLink's revolutions published as lidar_t on LCM, one per
// revolution, in BotLab's convention: thetas are the RPLidar's own clockwise angles [rad] in
// measurement order (ascending, as in the 2017 RPLidar log), ranges [m] with 0 for no return,
// times the per-ray sample times [us], intensities the node quality, utime the first ray's time.
#include <chrono>
#include <functional>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "botlab/drivers/rplidar/driver_link.hpp"
#include "botlab/drivers/rplidar/driver_stats.hpp"
#include "botlab/messages/channels.hpp"
#include "lcmtypes/lidar_t.hpp"

namespace botlab::rplidar {

lcmtypes::lidar_t to_lidar_message(const Revolution& revolution);

struct LidarNodeOptions {
  DriverOptions driver;
  std::string channel = channels::kLidar;
};

class LidarNode {
 public:
  // log gets one line per driver event; may be empty.
  LidarNode(lcm::LCM& lcm, LidarNodeOptions options, std::function<void(const std::string&)> log = {},
            std::function<int64_t()> utime_now_us = wall_clock_utime_us);

  // Waits at most max_wait (less when the driver has timed work due) for the device, then
  // services the driver and publishes what it completed.
  void spin_once(std::chrono::milliseconds max_wait);

  const DriverLink& driver() const { return driver_; }
  DriverLink& driver() { return driver_; }
  // Publish latency since the last take (and resets it).
  LatencyStats take_latency();
  uint64_t published() const { return published_; }

 private:
  void publish(Revolution&& revolution);

  lcm::LCM& lcm_;
  LidarNodeOptions options_;
  std::function<int64_t()> utime_now_us_;
  DriverLink driver_;
  LatencyStats latency_;
  uint64_t published_ = 0;
};

}  // namespace botlab::rplidar
