// The robot configuration: the shipped sample reads, every key lands where it should, and bad
// files are errors naming the key and its line.
#include <gtest/gtest.h>

#include <string>

#include "botlab/common/input_error.hpp"
#include "botlab/robot/robot_config.hpp"

namespace rb = botlab::robot;

namespace {

// The error's "FILE:LINE: message", or "" when the text parses.
std::string error_of(const std::string& text) {
  try {
    rb::parse_robot_config(text, "robot.toml");
  } catch (const botlab::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RobotConfig, SampleFileReadsAndStartsTheFourProgramsInOrder) {
  const rb::RobotConfig c = rb::read_robot_config(std::string(BOTLAB_SOURCE_DIR) + "/data/robot/robot.toml");
  EXPECT_EQ(c.lcm_url, "udpm://239.255.76.67:7667?ttl=0");
  std::vector<std::string> enabled;
  for (const auto& p : c.programs) {
    if (p.enabled) enabled.push_back(p.name);
  }
  EXPECT_EQ(enabled, (std::vector<std::string>{"bridge", "lidar", "slam", "motion_controller"}));
  EXPECT_EQ(c.program("bridge").device, "/dev/mbot_lcm");
  EXPECT_EQ(c.program("lidar").baud, 115200);
  EXPECT_EQ(rb::program_command(c, c.program("slam")),
            (std::vector<std::string>{"slam", "--lcm-url", c.lcm_url, "--num-particles", "300"}));
}

TEST(RobotConfig, KeysLandInTheirFieldsAndOptionsBecomeWords) {
  const rb::RobotConfig c = rb::parse_robot_config(R"(
lcm_url = "tcpq://127.0.0.1:7700"
log_dir = "/tmp/x"
[supervisor]
max_restarts = 2
restart_delay_s = 0.5
stop_timeout_s = 1
[lidar]
device = "/dev/ttyUSB0"
baud = 256000
mode = "express"
options = { min-quality = 5, quiet = true, verbose = false, start = [1, 2.5, -3], gyro = "false" }
[exploration]
enabled = true
[logger]
enabled = true
file = "run.lcmlog"
)",
                                                   "robot.toml");
  EXPECT_EQ(c.restart.max_restarts, 2);
  EXPECT_DOUBLE_EQ(c.restart.restart_delay_s, 0.5);
  EXPECT_DOUBLE_EQ(c.restart.stop_timeout_s, 1.0);
  EXPECT_TRUE(c.program("exploration").enabled);
  // toml++ tables iterate in key order.
  EXPECT_EQ(rb::program_command(c, c.program("lidar")),
            (std::vector<std::string>{"rplidar_driver", "--lcm-url", "tcpq://127.0.0.1:7700", "--device",
                                      "/dev/ttyUSB0", "--baud", "256000", "--mode", "express", "--gyro", "false",
                                      "--min-quality", "5", "--quiet", "--start", "1", "2.5", "-3", "--no-verbose"}));
  EXPECT_EQ(rb::program_command(c, c.program("logger")),
            (std::vector<std::string>{"lcm-logger", "--lcm-url=tcpq://127.0.0.1:7700", "/tmp/x/run.lcmlog"}));
}

TEST(RobotConfig, NoFileMeansTheDefaults) {
  const rb::RobotConfig c = rb::parse_robot_config("", "empty.toml");
  EXPECT_TRUE(c.program("bridge").enabled);
  EXPECT_FALSE(c.program("exploration").enabled);
  EXPECT_FALSE(c.program("logger").enabled);
  EXPECT_EQ(c.program("bridge").baud, 921600);
}

TEST(RobotConfig, UnknownKeysAreErrorsNamingTheKeyAndLine) {
  EXPECT_EQ(error_of("lcm_url = \"memq://\"\nlcm_uri = \"x\"\n").substr(0, 45),
            "robot.toml:2: unknown key 'lcm_uri' (expected");
  const std::string in_section = error_of("[bridge]\ndevice = \"/dev/x\"\n\nbuad = 9600\n");
  EXPECT_NE(in_section.find("robot.toml:4: unknown key 'buad' in [bridge]"), std::string::npos) << in_section;
  EXPECT_NE(in_section.find("baud"), std::string::npos) << "the known keys are listed: " << in_section;
  // A device key where there is no device, a section that does not exist.
  EXPECT_NE(error_of("[slam]\ndevice = \"/dev/x\"\n").find("robot.toml:2: unknown key 'device' in [slam]"),
            std::string::npos);
  EXPECT_NE(error_of("[planner]\nenabled = true\n").find("robot.toml:1: unknown key 'planner'"), std::string::npos);
}

TEST(RobotConfig, WrongTypesAndRangesAreErrorsNamingTheField) {
  EXPECT_NE(error_of("[bridge]\nbaud = \"fast\"\n").find("robot.toml:2: bridge.baud: expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of("[supervisor]\nmax_restarts = -1\n")
                .find("robot.toml:2: supervisor.max_restarts: expected an integer in [0, 1000]"),
            std::string::npos);
  EXPECT_NE(error_of("[slam]\nenabled = 1\n").find("robot.toml:2: slam.enabled: expected true or false"),
            std::string::npos);
  EXPECT_NE(error_of("\n\n[slam]\noptions = { a = { b = 1 } }\n").find("robot.toml:4: slam.options.a: expected"),
            std::string::npos);
  EXPECT_NE(error_of("[slam]\noptions = { \"--seed\" = 1 }\n").find("without the leading --"), std::string::npos);
  EXPECT_NE(error_of("bridge = 3\n").find("robot.toml:1: bridge: expected a table"), std::string::npos);
  EXPECT_NE(error_of("[lidar]\nmode = \"turbo\"\n").find("lidar.mode must be standard or express"), std::string::npos);
  EXPECT_NE(error_of("[supervisor]\nrestart_delay_s = 4\nrestart_delay_max_s = 2\n").find("restart_delay_max_s"),
            std::string::npos);
}

TEST(RobotConfig, TomlSyntaxErrorsNameTheLine) {
  const std::string e = error_of("lcm_url = \"x\"\n[bridge\n");
  EXPECT_EQ(e.substr(0, 13), "robot.toml:2:") << e;
}

TEST(RobotConfig, MissingFileIsAnError) {
  EXPECT_THROW(rb::read_robot_config("/nonexistent/robot.toml"), botlab::InputError);
}
