#pragma once
// The LCM edge of botlab/compat: translates between the current MBot's messages
// (mbot_lcm_msgs) and BotLab's (lcmtypes), one direction or both, on the channels
// botlab/compat/channel_map.hpp lists as translated or renamed (the shared ones are the same
// bytes already and are not touched). Messages are recognised by channel and fingerprint (on
// MBOT_IMU, MBOT_ENCODERS and EXPLORATION_STATUS both sets share the channel). Everything the
// node publishes is remembered by an EchoFilter, so when both directions run on one LCM its own
// output coming back is dropped instead of translated again.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "botlab/compat/echo_filter.hpp"
#include "botlab/compat/translation.hpp"
#include "botlab/nodes/node.hpp"

namespace botlab {

enum class CompatDirection { kToBotlab, kToMbot, kBoth };
// "botlab", "mbot", "both"; throws std::invalid_argument naming the value otherwise.
CompatDirection parse_compat_direction(const std::string& text);
const char* to_string(CompatDirection direction);

struct MbotCompatNodeOptions {
  CompatDirection to = CompatDirection::kBoth;
  compat::CompatOptions translation;
  std::size_t echo_capacity = 4096;  // published copies remembered for the echo filter

  void check() const;  // translation.check(), echo_capacity > 0
};

// What happened on one route (one source channel and type to one destination).
struct CompatRouteStats {
  std::string from_channel, from_type, to_channel, to_type;
  uint64_t translated = 0;   // published (lossy ones included)
  uint64_t lossy = 0;        // published with a note (a value saturated, vy dropped, ...)
  uint64_t refused = 0;      // not published: not faithfully translatable (NaN command, unknown state)
  uint64_t undecodable = 0;  // the fingerprint matched but the bytes did not decode
  std::string last_note;
};

struct CompatNodeCounters {
  uint64_t received = 0;
  uint64_t echoes_dropped = 0;  // our own output coming back
  uint64_t other_types = 0;     // on an input channel with no route for that fingerprint (the
                                // other set's message in one-way mode, or a foreign type)
};

class MbotCompatNode : public Node {
 public:
  explicit MbotCompatNode(MbotCompatNodeOptions options);  // options.check()
  // The routes refer to the node's own options and encoder state: neither copied nor moved.
  MbotCompatNode(const MbotCompatNode&) = delete;
  MbotCompatNode& operator=(const MbotCompatNode&) = delete;

  std::vector<std::string> input_channels() const override;
  std::vector<NodeMessage> handle(const std::string& channel, const std::vector<uint8_t>& data,
                                  TimestampUs receive_time_us) override;

  const std::vector<CompatRouteStats>& routes() const { return stats_; }
  const CompatNodeCounters& counters() const { return counters_; }

  // One route's result for one message: the encoded translation, or why there is none.
  struct Outcome {
    enum class Kind { kTranslated, kRefused, kUndecodable } kind = Kind::kUndecodable;
    std::vector<uint8_t> data;
    std::string note;  // lost or refusal reason, from botlab/compat
  };

 private:
  // One route's translation of one message (received at receive_time_us).
  using Translation = std::function<Outcome(const std::vector<uint8_t>& data, TimestampUs receive_time_us)>;
  struct Route {
    std::string in_channel;
    uint64_t in_fingerprint = 0;
    std::string out_channel;
    Translation run;
  };
  void add_route(const std::string& in_channel, uint64_t in_fingerprint, const std::string& in_type,
                 const std::string& out_channel, const std::string& out_type, Translation run);
  template <class In, class Translate>
  void add_translation(const std::string& in_channel, const std::string& in_type, const std::string& out_channel,
                       const std::string& out_type, Translate translate);
  template <class In>
  void add_copy(const std::string& in_channel, const std::string& in_type, const std::string& out_channel,
                const std::string& out_type);

  MbotCompatNodeOptions options_;
  std::vector<Route> routes_;
  std::vector<CompatRouteStats> stats_;  // parallel to routes_
  compat::EchoFilter echo_;
  compat::DeltaTimeTracker encoder_delta_time_;
  CompatNodeCounters counters_;
};

}  // namespace botlab
