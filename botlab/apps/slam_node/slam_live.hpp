#pragma once
// `slam --lcm-url`: the SLAM node on a live LCM bus, run by the node layer's LcmNodeAdapter (it
// subscribes to the node's input channels, MBOT_IMU among them when the gyro is on as it is by
// default, and publishes what the node returns). In localization only it writes a line to
// `status` (stderr by default) each time the filter becomes confident or loses confidence
// (localization_status.hpp).
#include <cstdint>
#include <iostream>
#include <optional>
#include <ostream>

#include <lcm/lcm-cpp.hpp>

#include "botlab/apps/slam_node/localization_status.hpp"
#include "botlab/nodes/lcm_node_adapter.hpp"
#include "botlab/nodes/slam_node.hpp"

namespace botlab {

class LiveSlam {
 public:
  // Subscribes on `lcm` (which must outlive this object).
  LiveSlam(lcm::LCM& lcm, SlamNodeOptions node_options, slam::SlamOptions slam_options,
           std::optional<OccupancyGrid> prior_map, std::ostream* status = &std::cerr);
  LiveSlam(const LiveSlam&) = delete;
  LiveSlam& operator=(const LiveSlam&) = delete;

  const SlamNode& node() const { return node_; }
  uint64_t published() const { return adapter_.published(); }
  // Localization only: the confidence events so far.
  const ConfidenceTracker* confidence() const { return confidence_ ? &*confidence_ : nullptr; }

 private:
  SlamNode node_;
  std::optional<ConfidenceTracker> confidence_;
  std::ostream* status_;
  LcmNodeAdapter adapter_;  // last: subscribes once the rest is ready
};

}  // namespace botlab
