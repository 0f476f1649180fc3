#pragma once
// Runs any Node (node.hpp) on a live LCM: subscribes to the node's input channels, hands each
// message to the node with its receive time (LCM's recv_utime: the wall clock of this host), and
// publishes what the node returns on the same LCM, in order, before the next message is handled.
// Subscriptions go through LCM's C API: LCM 1.3.1's C++ subscriptions trip
// -fsanitize=undefined's vptr check when dispatched over memq://.
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <lcm/lcm.h>

#include "botlab/nodes/node.hpp"

namespace lcm {
class LCM;
}

namespace botlab {

struct LcmNodeCounters {
  uint64_t received = 0;
  uint64_t published = 0;
  uint64_t publish_failures = 0;  // lcm_publish returned an error (the message is lost)
};

class LcmNodeAdapter {
 public:
  // Called after the node handled a message and its outputs were published.
  using AfterMessage = std::function<void(const std::string& channel)>;

  // Subscribes on `lcm`; `lcm` and `node` must outlive the adapter. Throws std::runtime_error if
  // a subscription fails.
  LcmNodeAdapter(lcm::LCM& lcm, Node& node, AfterMessage after_message = {});
  ~LcmNodeAdapter();
  LcmNodeAdapter(const LcmNodeAdapter&) = delete;
  LcmNodeAdapter& operator=(const LcmNodeAdapter&) = delete;

  // Publishes a message that is no reply to one (a goal the user clicked, say) on the same LCM.
  bool publish(const NodeMessage& message);

  const LcmNodeCounters& counters() const { return counters_; }
  uint64_t published() const { return counters_.published; }

 private:
  static void on_message(const lcm_recv_buf_t* buffer, const char* channel, void* self);

  lcm_t* lcm_;
  Node& node_;
  AfterMessage after_message_;
  std::vector<lcm_subscription_t*> subscriptions_;
  LcmNodeCounters counters_;
};

// An LCM subscription pattern that matches exactly this channel name (LCM subscribes to regular
// expressions; channel names may contain characters that mean something there).
std::string exact_channel_pattern(const std::string& channel);

// The live loop every program shares: handles LCM messages as they come, waiting at most `wait`
// at a time, until stop() says so. After every wait (a message or a timeout) each_pass() runs.
// Returns false when LCM failed, true when stopped.
bool spin_lcm(lcm::LCM& lcm, const std::function<bool()>& stop, const std::function<void()>& each_pass = {},
              std::chrono::milliseconds wait = std::chrono::milliseconds(200));

}  // namespace botlab
