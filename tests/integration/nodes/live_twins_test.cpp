// Live and offline twins: a node run live by LcmNodeAdapter on an in-process LCM (memq://, as the
// program runs it on the robot's LCM) must publish exactly what the same node published offline
// or on simulated time, given the same messages in the same order. The messages are taken from a
// run's log: its events on the node's input channels are published in order on memq://, and what
// the node publishes is compared, byte for byte, with the log's events on its output channels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "botlab/apps/slam_node/slam_live.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/explore/runner/explore_run.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/lcm_node_adapter.hpp"
#include "botlab/nodes/message_bus.hpp"
#include "botlab/nodes/motion_controller_node.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/robot_path_t.hpp"
#include "sim/lib/rtr_source.hpp"
#include "sim/lib/simulation.hpp"
#include "sim/node/message_observer.hpp"
#include "tests/integration/slam/slam_test_support.hpp"

namespace botlab {
namespace {

using Messages = std::vector<NodeMessage>;

// The messages on `channels`, in order.
Messages on_channels(const std::vector<LogEvent>& events, const std::set<std::string>& channels) {
  Messages out;
  for (const LogEvent& e : events) {
    if (channels.count(e.channel)) out.push_back({e.channel, e.data});
  }
  return out;
}

struct Recorder {
  Messages messages;
  static void on(const lcm_recv_buf_t* b, const char* channel, void* self) {
    const auto* p = static_cast<const uint8_t*>(b->data);
    static_cast<Recorder*>(self)->messages.push_back({channel, std::vector<uint8_t>(p, p + b->data_size)});
  }
};

// Publishes `inputs` one at a time on `lcm`, where a node runs live behind an LcmNodeAdapter,
// handling everything each causes before the next; returns what was published on `outputs`, in
// order.
Messages replay_live(lcm::LCM& lcm, const Messages& inputs, const std::set<std::string>& outputs) {
  Recorder recorder;
  std::vector<lcm_subscription_t*> subscriptions;
  for (const std::string& channel : outputs) {
    subscriptions.push_back(
        lcm_subscribe(lcm.getUnderlyingLCM(), exact_channel_pattern(channel).c_str(), &Recorder::on, &recorder));
  }
  for (const NodeMessage& m : inputs) {
    lcm.publish(m.channel, m.data.data(), static_cast<unsigned int>(m.data.size()));
    while (lcm.handleTimeout(0) > 0) {}
  }
  for (lcm_subscription_t* s : subscriptions) lcm_unsubscribe(lcm.getUnderlyingLCM(), s);
  return recorder.messages;
}

// The same, with `node` run live on a fresh memq:// LCM.
Messages replay_live(Node& node, const Messages& inputs, const std::set<std::string>& outputs) {
  lcm::LCM lcm("memq://");
  EXPECT_TRUE(lcm.good());
  LcmNodeAdapter live(lcm, node);
  return replay_live(lcm, inputs, outputs);
}

std::set<std::string> inputs_of(const Node& node) {
  const std::vector<std::string> c = node.input_channels();
  return {c.begin(), c.end()};
}

// Equal messages, in order; on a difference, where it is.
void expect_same(const Messages& live, const Messages& twin, const std::string& what) {
  ASSERT_EQ(live.size(), twin.size()) << what;
  for (std::size_t i = 0; i < live.size(); ++i) {
    ASSERT_EQ(live[i].channel, twin[i].channel) << what << ", message " << i;
    ASSERT_TRUE(live[i].data == twin[i].data) << what << ", message " << i << " on " << live[i].channel;
  }
}

std::size_t count(const Messages& m, const std::string& channel) {
  return static_cast<std::size_t>(
      std::count_if(m.begin(), m.end(), [&](const NodeMessage& x) { return x.channel == channel; }));
}

// slam --lcm-url on a log's messages publishes what slam --log wrote for that log (the same
// seed), the gyro included: live SLAM subscribes MBOT_IMU as offline SLAM reads it. Offline ends
// with finish(), which processes the scans still waiting for odometry; live never ends, so those
// last few are the only difference allowed.
TEST(LiveTwins, SlamLiveOnALogsMessagesPublishesWhatSlamOfflineWrote) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const std::string log = test::real_log("sweep_drive_square_10mx10m_5cm");
  const std::string out = (test::scratch_dir("twin_slam") / "offline.log").string();
  const std::vector<std::string> common{"--num-particles", "200", "--seed", "4"};
  auto with = [&](std::vector<std::string> args) {
    args.insert(args.end(), common.begin(), common.end());
    return test::parse_slam_args(args);
  };
  const SlamProgramOptions offline = with({"--log", log, "--out", out});
  const OfflineResult result = run_offline(offline.offline, offline.node, offline.slam, std::nullopt);
  const std::set<std::string> outputs{channels::kSlamPose, channels::kSlamMap, channels::kSlamParticles};
  const std::vector<LogEvent> events = read_log_file(log);
  const Messages twin = on_channels(read_log_file(out), outputs);

  SlamProgramOptions live_options = with({"--lcm-url", "memq://"});
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  LiveSlam live(lcm, live_options.node, live_options.slam, std::nullopt);
  const std::set<std::string> inputs = inputs_of(live.node());
  EXPECT_EQ(inputs, (std::set<std::string>{channels::kLidar, channels::kOdometry, channels::kImu}));
  const Messages published = replay_live(lcm, on_channels(events, inputs), outputs);

  const uint64_t imu_messages = on_channels(events, {channels::kImu}).size();
  ASSERT_GT(imu_messages, 100u);
  EXPECT_EQ(live.node().gyro_odometry().counters().gyro_samples, imu_messages);
  EXPECT_EQ(to_json(result.report).at("odometry").at("gyro").at("samples").get<uint64_t>(), imu_messages);
  EXPECT_GT(live.node().gyro_odometry().counters().intervals_gyro, 100u);

  ASSERT_GT(count(twin, channels::kSlamPose), 100u);
  ASSERT_LE(published.size(), twin.size());
  EXPECT_LE(count(twin, channels::kSlamPose) - count(published, channels::kSlamPose), 3u);  // finish()
  expect_same(published, Messages(twin.begin(), twin.begin() + static_cast<std::ptrdiff_t>(published.size())),
              "slam live vs slam --log");
}

// botlab explore's nodes on simulated time (MessageBus) against the same nodes live: each node,
// handed over memq:// the run log's messages on its input channels, publishes exactly what it
// published in the run.
TEST(LiveTwins, BotlabExploreNodesLivePublishWhatTheyPublishedOnSimulatedTime) {
  explore::ExploreRunOptions o = explore::default_run_options();
  o.world_path = (test::source_dir() / "data/worlds/mazes/maze_small_3x3_0p5m.map").string();
  o.seed = 3;
  o.max_sim_time_s = 300;
  o.log_particles = false;
  o.out_dir = test::scratch_dir("twin_explore").string();
  const explore::ExploreReport report = explore::run_exploration(o);
  ASSERT_EQ(report.final_state, explore::ExplorationState::kCompleted) << report.failure_reason;
  const std::vector<LogEvent> events = read_log_file(o.out_dir + "/run.log");
  const explore::ExploreRunNodeOptions n = explore::run_node_options(o, read_map_file(o.world_path));

  SlamNode slam(n.slam_node, n.slam);  // slam --lcm-url
  const std::set<std::string> slam_out{channels::kSlamPose, channels::kSlamMap};
  const Messages slam_twin = on_channels(events, slam_out);
  EXPECT_GT(count(slam_twin, channels::kSlamPose), 100u);
  expect_same(replay_live(slam, on_channels(events, inputs_of(slam)), slam_out), slam_twin, "SLAM");

  ExplorationNode exploration(n.exploration, n.explorer);  // exploration --lcm-url
  const std::set<std::string> exploration_out{channels::kControllerPath, channels::kExplorationStatus};
  const Messages exploration_twin = on_channels(events, exploration_out);
  EXPECT_GT(count(exploration_twin, channels::kControllerPath), 2u);
  expect_same(replay_live(exploration, on_channels(events, inputs_of(exploration)), exploration_out), exploration_twin,
              "exploration");
  EXPECT_EQ(exploration.explorer().state(), explore::ExplorationState::kCompleted);

  PathFollowerNode follower(n.follower);  // the runner's motion control
  const std::set<std::string> follower_out{channels::kMotorCommand, channels::kMessageConfirm};
  const Messages follower_twin = on_channels(events, follower_out);
  EXPECT_GT(count(follower_twin, channels::kMotorCommand), 1000u);
  expect_same(replay_live(follower, on_channels(events, inputs_of(follower)), follower_out), follower_twin,
              "path follower");
}

// Motor commands on the bus, handed to the simulated firmware at its next poll (as the runner of
// botlab explore does).
class BusCommands : public sim::CommandSource {
 public:
  void poll(TimestampUs now_us, std::vector<sim::MotorCommand>& arrived) override {
    std::size_t used = 0;
    while (used < pending.size() && pending[used].utime <= now_us) arrived.push_back(pending[used++]);
    pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(used));
  }
  std::vector<sim::MotorCommand> pending;
};

// motion_controller --pose-channel ODOMETRY on simulated time (the simulator and the node on one
// MessageBus) drives a square; the node live, handed the run's messages, publishes the same.
TEST(LiveTwins, MotionControllerLivePublishesWhatItPublishedOnSimulatedTime) {
  const sim::World world =
      sim::World::from_map_file((test::source_dir() / "data/worlds/room_boxes_5mx4m_5cm.map").string());
  sim::SimOptions so;
  so.seed = 9;
  so.lidar.enabled = false;
  BusCommands commands;
  sim::Simulation simulation(world, so, commands);
  MessageBus bus;
  MotionControllerNode on_sim_time(MotionControllerNodeOptions{});
  bus.attach(on_sim_time);
  std::vector<LogEvent> run;
  bus.add_sink([&](TimestampUs t, const std::string& channel, const std::vector<uint8_t>& data) {
    LogEvent e;
    e.timestamp_us = t;
    e.channel = channel;
    e.data = data;
    run.push_back(std::move(e));
  });
  bus.subscribe(channels::kMotorCommand, [&](TimestampUs t, const std::string&, const std::vector<uint8_t>& data) {
    if (const auto m = decode_message<lcmtypes::mbot_motor_command_t>(data)) {
      commands.pending.push_back(sim::MotorCommand::body_velocity(t, m->trans_v, m->angular_v));
    }
    return Messages{};
  });
  sim::MessageObserver observer([&](TimestampUs t, const std::string& channel,
                                    const std::vector<uint8_t>& data) { bus.publish(t, channel, data); },
                                sim::MessageObserver::Commands::kSkip);
  simulation.add_observer(observer);
  lcmtypes::robot_path_t path{};
  path.utime = 1;
  for (const Pose2& w : sim::square_waypoints(1.0, 1)) {
    lcmtypes::pose_xyt_t p{};
    p.x = static_cast<float>(w.x);
    p.y = static_cast<float>(w.y);
    p.theta = static_cast<float>(w.theta);
    path.path.push_back(p);
  }
  path.path_length = static_cast<int32_t>(path.path.size());
  bus.publish(0, channels::kControllerPath, encode_message(path));
  for (TimestampUs t = 0; t <= seconds_to_us(40.0) && on_sim_time.phase() != RtrPhase::kDone; t += 100000) {
    simulation.run_until(t);
  }
  ASSERT_EQ(on_sim_time.phase(), RtrPhase::kDone);
  const Messages odometry = on_channels(run, {channels::kOdometry});
  ASSERT_FALSE(odometry.empty());
  const auto last = decode_message<lcmtypes::pose_xyt_t>(odometry.back().data);
  ASSERT_TRUE(last);
  EXPECT_LT(std::hypot(last->x, last->y), 0.06);  // back at the start, by its odometry

  MotionControllerNode live(MotionControllerNodeOptions{});
  const std::set<std::string> outputs{channels::kMotorCommand, channels::kMessageConfirm};
  const Messages twin = on_channels(run, outputs);
  EXPECT_GT(count(twin, channels::kMotorCommand), 1000u);
  EXPECT_EQ(count(twin, channels::kMessageConfirm), 1u);
  expect_same(replay_live(live, on_channels(run, inputs_of(live)), outputs), twin, "motion controller");
  EXPECT_EQ(live.stats().commands, on_sim_time.stats().commands);
}

}  // namespace
}  // namespace botlab
