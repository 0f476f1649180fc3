#pragma once
// `slam --lcm-url`: the SLAM node on a live LCM bus. Subscribes to the node's input channels,
// feeds each message with its receive time to SlamNode, and publishes what the node returns.
// In localization only it writes a line to `status` (stderr by default) each time the filter
// becomes confident or loses confidence (localization_status.hpp).
#include <cstdint>
#include <iostream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "botlab/apps/slam_node/localization_status.hpp"
#include "botlab/apps/slam_node/slam_node.hpp"

namespace botlab {

class LiveSlam {
 public:
  // Subscribes on `lcm` (which must outlive this object).
  LiveSlam(lcm::LCM& lcm, SlamNodeOptions node_options, slam::SlamOptions slam_options,
           std::optional<OccupancyGrid> prior_map, std::ostream* status = &std::cerr);
  ~LiveSlam();
  LiveSlam(const LiveSlam&) = delete;
  LiveSlam& operator=(const LiveSlam&) = delete;

  const SlamNode& node() const { return node_; }
  uint64_t published() const { return published_; }
  // Localization only: the confidence events so far.
  const ConfidenceTracker* confidence() const { return confidence_ ? &*confidence_ : nullptr; }

 private:
  void on_message(const lcm::ReceiveBuffer* buffer, const std::string& channel);

  lcm::LCM& lcm_;
  SlamNode node_;
  std::vector<lcm::Subscription*> subscriptions_;
  uint64_t published_ = 0;
  std::optional<ConfidenceTracker> confidence_;
  std::ostream* status_;
};

}  // namespace botlab
