// The same programs as separate nodes on one LCM: the simulator (live mode: outputs published,
// MBOT_MOTOR_COMMAND taken from the bus), `slam --lcm-url` (LiveSlam), `exploration --lcm-url`
// (ExplorationNode) and `motion_controller --pose-channel SLAM_POSE` (MotionControllerNode), the
// nodes each behind its own LcmNodeAdapter on memq:// in this one process, talking only through
// LCM messages.
// Never multicast: memq stays inside the process.
#include <gtest/gtest.h>

#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "../../support/test_paths.hpp"
#include "botlab/apps/slam_node/slam_live.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/explore/coverage.hpp"
#include "botlab/explore/runner/explore_run.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/nodes/exploration_node.hpp"
#include "botlab/nodes/lcm_node_adapter.hpp"
#include "botlab/nodes/motion_controller_node.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "sim/lib/simulation.hpp"
#include "sim/node/lcm_command_source.hpp"
#include "sim/node/message_observer.hpp"

namespace botlab {
namespace {

struct StatusLog {
  std::vector<int8_t> states;  // each new state seen on EXPLORATION_STATUS
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::exploration_status_t* s) {
    if (states.empty() || states.back() != s->state) states.push_back(s->state);
  }
};

TEST(ExploreOverLcm, SeparateNodesOnMemqExploreTheSmallMazeAndComeHome) {
  const std::string world_path = (test::source_dir() / "data/worlds/mazes/maze_small_3x3_0p5m.map").string();
  const OccupancyGrid truth = read_map_file(world_path);
  const sim::World world(truth);
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());

  // slam --lcm-url: full SLAM from an empty map placed over the world, per-ray times as logged.
  const explore::ExploreRunOptions defaults = explore::default_run_options();
  slam::SlamOptions slam_options = defaults.slam;
  slam_options.seed = 2;
  slam_options.map = {truth.width(), truth.height(), truth.meters_per_cell(), truth.origin()};
  SlamNodeOptions slam_node;
  slam_node.publish_particles = false;
  LiveSlam slam(lcm, slam_node, slam_options, std::nullopt);
  // exploration --lcm-url
  ExplorationNode exploration(ExplorationNodeOptions{}, explore::ExplorerOptions{});
  LcmNodeAdapter exploration_live(lcm, exploration);
  // motion_controller --pose-channel SLAM_POSE (its default gains suit the 10 Hz pose; a waypoint
  // tolerance under the 0.05 m home tolerance)
  MotionControllerNodeOptions mc;
  mc.pose_channel = channels::kSlamPose;
  mc.rtr.distance_threshold_m = 0.02;
  MotionControllerNode controller(mc);
  LcmNodeAdapter controller_live(lcm, controller);
  // botlab-sim --lcm-url: its outputs on the bus, commands from the bus.
  sim::LcmCommandSource commands(lcm, channels::kMotorCommand);
  sim::MessageObserver publisher(sim::lcm_publisher(lcm), sim::MessageObserver::Commands::kSkip);
  sim::SimOptions sim_options;
  sim_options.seed = 2;
  sim::Simulation simulation(world, sim_options, commands);
  simulation.add_observer(publisher);

  StatusLog status;
  lcm.subscribe(channels::kExplorationStatus, &StatusLog::on_status, &status);
  TimestampUs t = 0;
  const TimestampUs limit = seconds_to_us(300.0);
  while (t < limit && !exploration.explorer().finished()) {
    t += 10000;
    simulation.run_until(t);  // the command source handles the LCM at every firmware tick
  }
  for (int i = 0; i < 100; ++i) simulation.run_until(t += 10000);  // let the robot stop
  while (lcm.handleTimeout(0) > 0) {}

  const explore::Explorer& explorer = exploration.explorer();
  EXPECT_EQ(explorer.state(), explore::ExplorationState::kCompleted) << explorer.status().failure_reason;
  using S = lcmtypes::exploration_status_t;
  EXPECT_EQ(status.states,
            (std::vector<int8_t>{S::STATE_EXPLORING_MAP, S::STATE_RETURNING_HOME, S::STATE_COMPLETED_EXPLORATION}));
  EXPECT_EQ(simulation.stats().collisions, 0u);
  EXPECT_LE(distance(simulation.true_pose(), Pose2{}), 0.05);
  const explore::ReachableSpace reachable = explore::reachable_free_space(truth, {0, 0}, 0.1);
  EXPECT_GE(explore::explored_coverage(reachable, truth, slam.node().core().map()).fraction(), 0.95);
  EXPECT_GT(controller.stats().paths, 1u);
  EXPECT_GT(slam.published(), 100u);
}

}  // namespace
}  // namespace botlab
