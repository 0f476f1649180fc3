// One node, three runners: each hands the node exactly its input channels, one message at a time
// with that runner's receive time, and publishes what it returns, in order.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "botlab/nodes/lcm_node_adapter.hpp"
#include "botlab/nodes/log_runner.hpp"
#include "botlab/nodes/message_bus.hpp"
#include "tests/support/test_paths.hpp"

namespace botlab {
namespace {

// Answers each message on its inputs with one message on `reply`: the input's channel, its bytes
// and the receive time, so a test sees what the node was handed.
class EchoNode : public Node {
 public:
  EchoNode(std::vector<std::string> inputs, std::string reply) : inputs_(std::move(inputs)), reply_(std::move(reply)) {}
  std::vector<std::string> input_channels() const override { return inputs_; }
  std::vector<NodeMessage> handle(const std::string& channel, const std::vector<uint8_t>& data,
                                  TimestampUs receive_time_us) override {
    seen.push_back(channel + ":" + std::string(data.begin(), data.end()) + "@" + std::to_string(receive_time_us));
    return {{reply_, std::vector<uint8_t>(channel.begin(), channel.end())}};
  }
  std::vector<NodeMessage> finish() override {
    ++finished;
    return {{reply_, {'e', 'n', 'd'}}};
  }
  std::vector<std::string> seen;
  int finished = 0;

 private:
  std::vector<std::string> inputs_;
  std::string reply_;
};

std::vector<uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }
std::string text(const std::vector<uint8_t>& b) { return {b.begin(), b.end()}; }

TEST(MessageBus, AttachedNodesHearTheirChannelsOnceEachInAttachmentOrderWithTheBusTime) {
  MessageBus bus;
  EchoNode first({"A", "B", "A"}, "FIRST_OUT");  // A named twice: subscribed once
  EchoNode second({"A", "FIRST_OUT"}, "SECOND_OUT");
  bus.attach(first);
  bus.attach(second);
  std::vector<std::string> log;
  bus.add_sink([&](TimestampUs t, const std::string& channel, const std::vector<uint8_t>& data) {
    log.push_back(channel + "=" + text(data) + "@" + std::to_string(t));
  });
  bus.publish(7, "A", bytes("x"));
  bus.publish(9, "C", bytes("y"));  // nobody reads C
  EXPECT_EQ(first.seen, (std::vector<std::string>{"A:x@7"}));
  EXPECT_EQ(second.seen, (std::vector<std::string>{"A:x@7", "FIRST_OUT:A@7"}));
  // A, then the replies in the order the handlers ran, then what the replies caused.
  EXPECT_EQ(log,
            (std::vector<std::string>{"A=x@7", "FIRST_OUT=A@7", "SECOND_OUT=A@7", "SECOND_OUT=FIRST_OUT@7", "C=y@9"}));
  EXPECT_EQ(first.finished, 0);  // a live or simulated run never ends the node
}

TEST(RunLog, HandsTheNodeItsChannelsWithTheLogTimesThenFinishesAndReportsDamage) {
  const auto dir = test::scratch_dir("node_layer_run_log");
  const std::string path = (dir / "in.log").string();
  {
    LogWriter writer(path);
    writer.write(100, "A", bytes("a1"));
    writer.write(150, "OTHER", bytes("o"));
    writer.write(200, "A", bytes("a2"));
    writer.flush();
  }
  {  // garbage after the last event: reported, nothing else lost
    std::ofstream out(path, std::ios::binary | std::ios::app);
    out << "this is not an event";
  }
  EchoNode node({"A"}, "OUT");
  std::vector<std::string> events, outputs, problems;
  LogRunHooks hooks;
  hooks.event = [&](const LogEvent& e) { events.push_back(e.channel); };
  hooks.outputs = [&](TimestampUs t, const std::vector<NodeMessage>& out) {
    for (const NodeMessage& m : out) outputs.push_back(m.channel + "=" + text(m.data) + "@" + std::to_string(t));
  };
  hooks.problem = [&](const LogProblem& p) { problems.push_back(describe(p)); };
  const LogRunResult r = run_log(path, node, hooks);
  EXPECT_EQ(node.seen, (std::vector<std::string>{"A:a1@100", "A:a2@200"}));
  EXPECT_EQ(events, (std::vector<std::string>{"A", "OTHER", "A"}));
  EXPECT_EQ(outputs, (std::vector<std::string>{"OUT=A@100", "OUT=A@200", "OUT=end@200"}));
  EXPECT_EQ(node.finished, 1);
  EXPECT_EQ(r.events, 3u);
  EXPECT_EQ(r.handled, 2u);
  EXPECT_EQ(r.last_timestamp_us, 200);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(problems.size(), 1u);
  EXPECT_THROW(run_log((dir / "missing.log").string(), node), std::exception);
}

TEST(LcmNodeAdapter, ExactChannelPatternsEscapeWhatRegularExpressionsWouldRead) {
  EXPECT_EQ(exact_channel_pattern("SLAM_POSE"), "SLAM_POSE");
  EXPECT_EQ(exact_channel_pattern("a.b*c"), "a\\.b\\*c");
  EXPECT_EQ(exact_channel_pattern("(x)[1]{2}|y+z?^$\\"), "\\(x\\)\\[1\\]\\{2\\}\\|y\\+z\\?\\^\\$\\\\");
}

struct Recorded {
  std::vector<std::string> messages;  // CHANNEL=bytes
  static void on(const lcm_recv_buf_t* b, const char* channel, void* self) {
    const auto* p = static_cast<const char*>(b->data);
    static_cast<Recorded*>(self)->messages.push_back(std::string(channel) + "=" + std::string(p, p + b->data_size));
  }
};

void drain(lcm::LCM& lcm) {
  while (lcm.handleTimeout(0) > 0) {}
}

TEST(LcmNodeAdapter, RunsANodeLiveOnMemqOnItsExactChannelsAndPublishesItsReplies) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  EchoNode node({"IN.1", "IN.1"}, "OUT");
  std::vector<std::string> after;
  Recorded out;
  lcm_subscription_t* s = lcm_subscribe(lcm.getUnderlyingLCM(), "OUT", &Recorded::on, &out);
  {
    LcmNodeAdapter live(lcm, node, [&](const std::string& channel) { after.push_back(channel); });
    const std::string payload = "p";
    lcm.publish("IN.1", payload.data(), 1);
    lcm.publish("INX1", payload.data(), 1);  // '.' is a character here, not "any character"
    drain(lcm);
    ASSERT_EQ(node.seen.size(), 1u);  // once, though named twice
    EXPECT_EQ(node.seen[0].rfind("IN.1:p@", 0), 0u) << node.seen[0];
    EXPECT_GT(std::stoll(node.seen[0].substr(7)), 0);  // LCM's receive time (wall clock)
    EXPECT_EQ(out.messages, (std::vector<std::string>{"OUT=IN.1"}));
    EXPECT_EQ(after, (std::vector<std::string>{"IN.1"}));
    EXPECT_TRUE(live.publish({"OUT", bytes("clicked")}));
    drain(lcm);
    EXPECT_EQ(out.messages.back(), "OUT=clicked");
    EXPECT_EQ(live.counters().received, 1u);
    EXPECT_EQ(live.counters().published, 2u);
    EXPECT_EQ(live.counters().publish_failures, 0u);
  }
  // Gone with the adapter: its subscriptions.
  lcm.publish("IN.1", "q", 1);
  drain(lcm);
  EXPECT_EQ(node.seen.size(), 1u);
  lcm_unsubscribe(lcm.getUnderlyingLCM(), s);
}

TEST(SpinLcm, HandlesUntilStoppedAndRunsEachPass) {
  lcm::LCM lcm("memq://");
  EchoNode node({"IN"}, "OUT");
  LcmNodeAdapter live(lcm, node);
  lcm.publish("IN", "a", 1);
  lcm.publish("IN", "b", 1);
  int passes = 0;
  EXPECT_TRUE(spin_lcm(
      lcm, [&] { return node.seen.size() >= 2 || passes > 100; }, [&] { ++passes; }, std::chrono::milliseconds(10)));
  EXPECT_EQ(node.seen.size(), 2u);
  EXPECT_GE(passes, 2);
}

}  // namespace
}  // namespace botlab
