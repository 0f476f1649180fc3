// The LCM path in one process: botlab-sim's live command source and message publisher on a
// memq:// LCM with botlab::MotionControllerNode behind the node layer's LcmNodeAdapter, as `botlab-sim --lcm-url` and
// `motion_controller` run on a laptop. A robot_path_t on CONTROLLER_PATH is followed using the
// simulated ODOMETRY; the node's MBOT_MOTOR_COMMAND drives the simulated firmware.
//
// Integration only (label integration;sim): Debian's LCM 1.3.1 C++ typed subscriptions (the
// node's) trip -fsanitize=undefined's vptr check when dispatched over memq://, so the
// sanitizer build, which runs the unit tier, does not run this.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "botlab/messages/channels.hpp"
#include "botlab/nodes/lcm_node_adapter.hpp"
#include "botlab/nodes/motion_controller_node.hpp"
#include "lcmtypes/robot_path_t.hpp"
#include "sim/lib/noise_presets.hpp"
#include "sim/lib/rtr_source.hpp"
#include "sim/lib/simulation.hpp"
#include "sim/lib/world.hpp"
#include "sim/node/lcm_command_source.hpp"
#include "sim/node/message_observer.hpp"

namespace botlab::sim {
namespace {

class Last : public SimObserver {
 public:
  void on_odometry(TimestampUs, const Pose2& p) override { odometry = p; }
  Pose2 odometry;
};

TEST(LcmInOneProcess, MotionControllerNodeDrivesTheSimulatorAlongAPublishedPath) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  LcmCommandSource commands(lcm, channels::kMotorCommand);
  MotionControllerNode controller(MotionControllerNodeOptions{});  // ODOMETRY poses
  LcmNodeAdapter live(lcm, controller);
  int confirmations = 0;
  lcm_subscription_t* confirm = lcm_subscribe(
      lcm.getUnderlyingLCM(), channels::kMessageConfirm,
      [](const lcm_recv_buf_t*, const char*, void* n) { ++*static_cast<int*>(n); }, &confirmations);

  const World world = World::from_map_file(std::string(BOTLAB_SOURCE_DIR) + "/data/worlds/room_boxes_5mx4m_5cm.map");
  SimOptions o;
  o.seed = 9;
  o.lidar.enabled = false;
  Simulation sim(world, o, commands);
  // The commands come from this LCM: do not publish them back onto it.
  MessageObserver out(lcm_publisher(lcm), MessageObserver::Commands::kSkip);
  sim.add_observer(out);
  Last last;
  sim.add_observer(last);

  lcmtypes::robot_path_t path{};
  path.utime = 1;
  for (const Pose2& w : square_waypoints(1.0, 1)) {
    lcmtypes::pose_xyt_t p{};
    p.x = static_cast<float>(w.x);
    p.y = static_cast<float>(w.y);
    p.theta = static_cast<float>(w.theta);
    path.path.push_back(p);
  }
  path.path_length = static_cast<int32_t>(path.path.size());
  lcm.publish(channels::kControllerPath, &path);

  // Every firmware tick the command source handles what is waiting on the LCM: the path (once),
  // the previous tick's ODOMETRY (to which the node answers with a command) and that command.
  bool reached_corner = false;
  for (TimestampUs t = 0; t < 60000000; t += 100000) {
    sim.run_until(t);
    reached_corner = reached_corner || distance(last.odometry, {1.0, 1.0, 0.0}) < 0.06;
  }
  EXPECT_EQ(controller.stats().paths, 1u);
  EXPECT_EQ(confirmations, 1);
  EXPECT_GT(controller.stats().commands, 5000u);
  EXPECT_EQ(controller.phase(), RtrPhase::kDone);
  EXPECT_TRUE(reached_corner);
  EXPECT_LT(std::hypot(last.odometry.x, last.odometry.y), 0.06);  // back at the start
  EXPECT_EQ(sim.stats().firmware.watchdog_stops, 0u);
  EXPECT_EQ(commands.undecodable(), 0u);
  lcm_unsubscribe(lcm.getUnderlyingLCM(), confirm);
}

}  // namespace
}  // namespace botlab::sim
