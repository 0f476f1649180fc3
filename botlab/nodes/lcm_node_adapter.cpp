#include "botlab/nodes/lcm_node_adapter.hpp"

#include <cerrno>
#include <set>
#include <stdexcept>
#include <string_view>

#include <lcm/lcm-cpp.hpp>

namespace botlab {

std::string exact_channel_pattern(const std::string& channel) {
  std::string out;
  for (const char c : channel) {
    if (std::string_view("\\.^$|()[]{}*+?").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

LcmNodeAdapter::LcmNodeAdapter(lcm::LCM& lcm, Node& node, AfterMessage after_message)
    : lcm_(lcm.getUnderlyingLCM()), node_(node), after_message_(std::move(after_message)) {
  if (!lcm_) throw std::runtime_error("LcmNodeAdapter: the LCM is not open");
  const std::vector<std::string> channels = node_.input_channels();
  std::set<std::string> subscribed;
  for (const std::string& channel : channels) {
    if (!subscribed.insert(channel).second) continue;  // once per channel, however often named
    lcm_subscription_t* s =
        lcm_subscribe(lcm_, exact_channel_pattern(channel).c_str(), &LcmNodeAdapter::on_message, this);
    if (!s) {
      for (lcm_subscription_t* done : subscriptions_) lcm_unsubscribe(lcm_, done);
      throw std::runtime_error("LcmNodeAdapter: cannot subscribe to " + channel);
    }
    subscriptions_.push_back(s);
  }
}

LcmNodeAdapter::~LcmNodeAdapter() {
  for (lcm_subscription_t* s : subscriptions_) lcm_unsubscribe(lcm_, s);
}

bool LcmNodeAdapter::publish(const NodeMessage& m) {
  if (lcm_publish(lcm_, m.channel.c_str(), m.data.data(), static_cast<unsigned int>(m.data.size())) != 0) {
    ++counters_.publish_failures;
    return false;
  }
  ++counters_.published;
  return true;
}

void LcmNodeAdapter::on_message(const lcm_recv_buf_t* buffer, const char* channel, void* self_ptr) {
  auto* self = static_cast<LcmNodeAdapter*>(self_ptr);
  ++self->counters_.received;
  const auto* bytes = static_cast<const uint8_t*>(buffer->data);
  const std::vector<uint8_t> data(bytes, bytes + buffer->data_size);
  const std::string name(channel);
  for (const NodeMessage& m : self->node_.handle(name, data, buffer->recv_utime)) self->publish(m);
  if (self->after_message_) self->after_message_(name);
}

bool spin_lcm(lcm::LCM& lcm, const std::function<bool()>& stop, const std::function<void()>& each_pass,
              std::chrono::milliseconds wait) {
  while (!stop()) {
    // A signal (the SIGTERM or Ctrl-C that stop() then reports) interrupts the wait: not a failure.
    if (lcm.handleTimeout(static_cast<int>(wait.count())) < 0 && errno != EINTR) return false;
    if (each_pass) each_pass();
  }
  return true;
}

}  // namespace botlab
