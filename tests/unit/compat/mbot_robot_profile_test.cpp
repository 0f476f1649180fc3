// data/robot/mbot.toml, `botlab robot` on a stock current MBot: mbot_compat first, our SLAM
// told the lidar is counter-clockwise, the stock robot's own services left to it; and the
// compat program accepts the options the configuration gives it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../../support/run_command.hpp"
#include "botlab/robot/robot_config.hpp"

namespace rb = botlab::robot;

namespace {

std::vector<std::string> enabled_in_order(const rb::RobotConfig& c) {
  std::vector<std::string> names;
  for (const auto& p : c.programs) {
    if (p.enabled) names.push_back(p.name);
  }
  return names;
}

TEST(MbotRobotProfile, CompatFirstThenOurSlamAndControllerOnTheStockRobotsLcm) {
  const rb::RobotConfig c = rb::read_robot_config(std::string(BOTLAB_SOURCE_DIR) + "/data/robot/mbot.toml");
  EXPECT_EQ(enabled_in_order(c), (std::vector<std::string>{"compat", "slam", "motion_controller"}));
  EXPECT_EQ(rb::program_command(c, c.program("compat")),
            (std::vector<std::string>{"mbot_compat", "--lcm-url", c.lcm_url, "--encoder-polarity", "1", "1", "1",
                                      "--left-slot", "0", "--right-slot", "1", "--to", "both"}));
  const auto slam = rb::program_command(c, c.program("slam"));
  bool counterclockwise = false;
  for (std::size_t i = 0; i + 1 < slam.size(); ++i) {
    counterclockwise = counterclockwise || (slam[i] == "--lidar-convention" && slam[i + 1] == "counterclockwise");
  }
  EXPECT_TRUE(counterclockwise);
}

TEST(MbotRobotProfile, TheSampleConfigurationLeavesCompatOff) {
  const rb::RobotConfig c = rb::read_robot_config(std::string(BOTLAB_SOURCE_DIR) + "/data/robot/robot.toml");
  EXPECT_FALSE(c.program("compat").enabled);
  EXPECT_FALSE(rb::default_robot_config().program("compat").enabled);
}

TEST(MbotRobotProfile, MbotCompatAcceptsTheConfiguredOptions) {
  const rb::RobotConfig c = rb::read_robot_config(std::string(BOTLAB_SOURCE_DIR) + "/data/robot/mbot.toml");
  std::vector<std::string> argv = rb::program_command(c, c.program("compat"));
  std::string args;
  for (std::size_t i = 1; i < argv.size(); ++i) args += " '" + argv[i] + "'";
  const auto r = botlab::test::run_command(BOTLAB_COMPAT_EXE, args + " --list");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("MBOT_VEL_CMD"), std::string::npos) << r.output;
}

}  // namespace
