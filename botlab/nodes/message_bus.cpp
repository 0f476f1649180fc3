#include "botlab/nodes/message_bus.hpp"

#include <set>

namespace botlab {

void MessageBus::subscribe(const std::string& channel, Handler handler) {
  handlers_.emplace_back(channel, std::move(handler));
}

void MessageBus::attach(Node& node) {
  std::set<std::string> subscribed;
  for (const std::string& channel : node.input_channels()) {
    if (!subscribed.insert(channel).second) continue;
    subscribe(channel, [&node](TimestampUs time_us, const std::string& c, const std::vector<uint8_t>& data) {
      return node.handle(c, data, time_us);
    });
  }
}

void MessageBus::add_sink(Sink sink) { sinks_.push_back(std::move(sink)); }

void MessageBus::publish(TimestampUs time_us, const std::string& channel, std::vector<uint8_t> data) {
  queue_.push_back({time_us, channel, std::move(data)});
  if (dispatching_) return;
  dispatching_ = true;
  struct Reset {  // a throwing handler leaves the bus empty and usable
    MessageBus* bus;
    ~Reset() {
      bus->dispatching_ = false;
      bus->queue_.clear();
    }
  } reset{this};
  while (!queue_.empty()) {
    const Queued m = std::move(queue_.front());
    queue_.pop_front();
    ++delivered_;
    for (const Sink& sink : sinks_) sink(m.time_us, m.channel, m.data);
    for (const auto& [subscribed, handler] : handlers_) {
      if (subscribed != m.channel) continue;
      for (NodeMessage& out : handler(m.time_us, m.channel, m.data)) {
        queue_.push_back({m.time_us, std::move(out.channel), std::move(out.data)});
      }
    }
  }
}

}  // namespace botlab
