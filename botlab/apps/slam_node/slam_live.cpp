#include "botlab/apps/slam_node/slam_live.hpp"

#include <set>

namespace botlab {

LiveSlam::LiveSlam(lcm::LCM& lcm, SlamNodeOptions node_options, slam::SlamOptions slam_options,
                   std::optional<OccupancyGrid> prior_map, std::ostream* status)
    : lcm_(lcm), node_(std::move(node_options), std::move(slam_options), std::move(prior_map)), status_(status) {
  if (node_.core().options().mode == slam::SlamMode::kLocalizationOnly) confidence_.emplace(node_.core().options().confidence);
  const SlamChannels& ch = node_.options().channels;
  std::set<std::string> inputs{ch.lidar};
  inputs.insert(node_.core().options().mode == slam::SlamMode::kMappingOnly ? ch.reference : ch.odometry);
  for (const std::string& channel : inputs) {
    subscriptions_.push_back(lcm_.subscribe(channel, &LiveSlam::on_message, this));
  }
}

LiveSlam::~LiveSlam() {
  for (lcm::Subscription* s : subscriptions_) lcm_.unsubscribe(s);
}

void LiveSlam::on_message(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
  const auto* bytes = static_cast<const uint8_t*>(buffer->data);
  const std::vector<uint8_t> data(bytes, bytes + buffer->data_size);
  for (const OutgoingMessage& m : node_.handle(channel, data, buffer->recv_utime)) {
    lcm_.publish(m.channel, m.data.data(), static_cast<unsigned int>(m.data.size()));
    ++published_;
  }
  if (confidence_) confidence_->observe(node_.last_outcomes(), status_);
}

}  // namespace botlab
