#pragma once
// The one node interface. A node names the channels it reads, is handed one received message at
// a time with the time it was received, and returns the messages to publish, in order. It never
// reads a clock and never touches LCM: its results follow from the messages (their utimes and
// receive times) alone. The same node then runs three ways:
//   live, each program its own process:  LcmNodeAdapter (lcm_node_adapter.hpp), receive time =
//                                         LCM's recv_utime (the host's wall clock);
//   several nodes on simulated time:      MessageBus::attach (message_bus.hpp; botlab explore,
//                                         tests), receive time = the simulated clock;
//   offline on a log:                     run_log (log_runner.hpp), receive time = the log
//                                         event's timestamp.
#include <cstdint>
#include <string>
#include <vector>

#include "botlab/common/time.hpp"

namespace botlab {

// One message to publish: its channel and the encoded bytes (lcm-gen encoding, fingerprint first).
struct NodeMessage {
  std::string channel;
  std::vector<uint8_t> data;
};

class Node {
 public:
  virtual ~Node() = default;

  // The channels handle() reads (channel names, not patterns); fixed once the node is built.
  virtual std::vector<std::string> input_channels() const = 0;

  // One received message on `channel`, received at `receive_time_us` [us] on the runner's clock.
  // Returns what to publish now, in order. Messages on other channels are ignored.
  virtual std::vector<NodeMessage> handle(const std::string& channel, const std::vector<uint8_t>& data,
                                          TimestampUs receive_time_us) = 0;

  // End of input (the end of a log): what the node still has to say. Live runs never end this way.
  virtual std::vector<NodeMessage> finish() { return {}; }
};

}  // namespace botlab
