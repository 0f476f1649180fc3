#pragma once
// The runner of nodes on simulated time: an in-process message bus that wires nodes (node.hpp)
// as LCM would, but synchronously and in a fixed order, so a run is a function of its inputs
// (`botlab explore`, tests). The caller owns the clock: each message is published with its time
// on the simulated clock, and that is the receive time the nodes are handed.
// A published message goes to every sink (the run log, recorders), then to the handlers
// subscribed to its channel in subscription order (a node attached first hears it first); the
// messages a handler returns are published in turn, after the ones already queued (first in,
// first out), all at the same time.
#include <cstddef>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "botlab/common/time.hpp"
#include "botlab/nodes/node.hpp"

namespace botlab {

class MessageBus {
 public:
  using Handler = std::function<std::vector<NodeMessage>(TimestampUs time_us, const std::string& channel,
                                                         const std::vector<uint8_t>& data)>;
  using Sink = std::function<void(TimestampUs time_us, const std::string& channel, const std::vector<uint8_t>& data)>;

  void subscribe(const std::string& channel, Handler handler);
  // Subscribes `node` (which must outlive the bus) to each of its input channels, once each.
  void attach(Node& node);
  void add_sink(Sink sink);
  // Delivers the message and everything it causes before returning (re-entrant calls queue).
  void publish(TimestampUs time_us, const std::string& channel, std::vector<uint8_t> data);

  std::size_t delivered() const { return delivered_; }

 private:
  struct Queued {
    TimestampUs time_us;
    std::string channel;
    std::vector<uint8_t> data;
  };
  std::vector<std::pair<std::string, Handler>> handlers_;
  std::vector<Sink> sinks_;
  std::deque<Queued> queue_;
  bool dispatching_ = false;
  std::size_t delivered_ = 0;
};

}  // namespace botlab
