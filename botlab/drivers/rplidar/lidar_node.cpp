#include "botlab/drivers/rplidar/lidar_node.hpp"

#include <poll.h>

#include <algorithm>

namespace botlab::rplidar {

lcmtypes::lidar_t to_lidar_message(const Revolution& rev) {
  lcmtypes::lidar_t msg;
  msg.utime = rev.utime;
  msg.num_ranges = static_cast<int32_t>(rev.rays.size());
  msg.ranges.reserve(rev.rays.size());
  msg.thetas.reserve(rev.rays.size());
  msg.times.reserve(rev.rays.size());
  msg.intensities.reserve(rev.rays.size());
  for (const ScanRay& ray : rev.rays) {
    msg.ranges.push_back(ray.range_m);
    msg.thetas.push_back(static_cast<float>(ray.angle_rad));
    msg.times.push_back(ray.utime);
    msg.intensities.push_back(ray.intensity);
  }
  return msg;
}

LidarNode::LidarNode(lcm::LCM& lcm, LidarNodeOptions options, std::function<void(const std::string&)> log,
                     std::function<int64_t()> utime_now_us)
    : lcm_(lcm),
      options_(std::move(options)),
      utime_now_us_(utime_now_us),
      driver_(options_.driver, DriverHandlers{[this](Revolution&& rev) { publish(std::move(rev)); }, std::move(log)},
              utime_now_us) {}

void LidarNode::publish(Revolution&& rev) {
  const lcmtypes::lidar_t msg = to_lidar_message(rev);
  lcm_.publish(options_.channel, &msg);
  ++published_;
  if (!rev.rays.empty()) {
    latency_.add(static_cast<double>(utime_now_us_() - rev.rays.back().utime));
  }
}

LatencyStats LidarNode::take_latency() {
  const LatencyStats out = latency_;
  latency_ = LatencyStats{};
  return out;
}

void LidarNode::spin_once(std::chrono::milliseconds max_wait) {
  using Clock = DriverLink::Clock;
  const auto now = Clock::now();
  auto wait = max_wait;
  const auto deadline = driver_.next_deadline();
  if (deadline <= now) {
    wait = std::chrono::milliseconds(0);
  } else if (deadline - now < wait) {
    wait = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now) + std::chrono::milliseconds(1);
  }
  if (driver_.fd() >= 0) {
    pollfd p{driver_.fd(), POLLIN, 0};
    poll(&p, 1, static_cast<int>(wait.count()));
  } else if (wait.count() > 0) {
    poll(nullptr, 0, static_cast<int>(wait.count()));
  }
  driver_.service(Clock::now());
}

}  // namespace botlab::rplidar
