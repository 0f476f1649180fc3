#include "botlab/apps/slam_node/slam_live.hpp"

namespace botlab {

LiveSlam::LiveSlam(lcm::LCM& lcm, SlamNodeOptions node_options, slam::SlamOptions slam_options,
                   std::optional<OccupancyGrid> prior_map, std::ostream* status)
    : node_(std::move(node_options), std::move(slam_options), std::move(prior_map)),
      confidence_(node_.core().options().mode == slam::SlamMode::kLocalizationOnly
                      ? std::optional<ConfidenceTracker>(node_.core().options().confidence)
                      : std::nullopt),
      status_(status),
      adapter_(lcm, node_, [this](const std::string&) {
        if (confidence_) confidence_->observe(node_.last_outcomes(), status_);
      }) {}

}  // namespace botlab
