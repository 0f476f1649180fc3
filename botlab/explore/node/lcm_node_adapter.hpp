#pragma once
// A message-in, messages-out node (ExplorationNode, PathFollowerNode: `input_channels()` and
// `handle(channel, bytes) -> std::vector<NodeMessage>`) on a live LCM: subscribes to the node's
// input channels, hands each message to it, publishes what it returns. Nothing here reads a
// clock: the nodes run on the messages' utimes, so they behave the same on a robot, on memq://
// in one process, and on simulated time.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "botlab/explore/node/exploration_node.hpp"

namespace botlab {

template <class Node>
class LcmNodeAdapter {
 public:
  // Subscribes on `lcm`, which must outlive this object; `args` construct the node.
  template <class... Args>
  explicit LcmNodeAdapter(lcm::LCM& lcm, Args&&... args) : lcm_(lcm), node_(std::forward<Args>(args)...) {
    for (const std::string& channel : node_.input_channels()) {
      subscriptions_.push_back(lcm_.subscribe(channel, &LcmNodeAdapter::on_message, this));
    }
  }
  ~LcmNodeAdapter() {
    for (lcm::Subscription* s : subscriptions_) lcm_.unsubscribe(s);
  }
  LcmNodeAdapter(const LcmNodeAdapter&) = delete;
  LcmNodeAdapter& operator=(const LcmNodeAdapter&) = delete;

  const Node& node() const { return node_; }
  uint64_t published() const { return published_; }

 private:
  void on_message(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const auto* bytes = static_cast<const uint8_t*>(buffer->data);
    const std::vector<uint8_t> data(bytes, bytes + buffer->data_size);
    for (const NodeMessage& m : node_.handle(channel, data)) {
      lcm_.publish(m.channel, m.data.data(), static_cast<unsigned int>(m.data.size()));
      ++published_;
    }
  }

  lcm::LCM& lcm_;
  Node node_;
  std::vector<lcm::Subscription*> subscriptions_;
  uint64_t published_ = 0;
};

}  // namespace botlab
