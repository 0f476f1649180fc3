// `botlab robot` as a user runs it, with stand-ins for the robot's programs
// (fake_program.sh): every configured program starts, one that dies is restarted, Ctrl-C
// (SIGINT) stops them in reverse order after a zero MBOT_MOTOR_COMMAND, published again before
// each stop (LCM on file://, read back from the log); bad configurations fail naming the key.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "botlab/messages/log_file.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;

extern char** environ;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int count_lines_starting(const std::string& text, const std::string& prefix) {
  int n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += line.rfind(prefix, 0) == 0;
  return n;
}

class BotlabRobotCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("botlab_robot_cli_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A configuration whose four programs are the stand-in, recording into dir_/record.
  std::string config(const std::string& slam_behaviour) const {
    const std::string fake = std::string(BOTLAB_SOURCE_DIR) + "/tests/integration/robot/fake_program.sh";
    std::ostringstream c;
    c << "lcm_url = \"file://" << (dir_ / "lcm.log").string() << "?mode=w\"\n"
      << "log_dir = \"" << (dir_ / "logs").string() << "\"\n"
      << "[supervisor]\nstatus_period_s = 0.2\nrestart_delay_s = 0.1\nstartup_grace_s = 0.2\nstop_timeout_s = 2\n";
    for (const std::string name : {"bridge", "lidar", "slam", "motion_controller"}) {
      c << "[" << name << "]\nprogram = \"" << fake << "\"\noptions = { name = \"" << name << "\", record = \""
        << (dir_ / "record").string() << "\"" << (name == "slam" ? ", behave = \"" + slam_behaviour + "\"" : "")
        << " }\n";
    }
    return c.str();
  }

  fs::path dir_;
};

}  // namespace

TEST_F(BotlabRobotCli, StartsRestartsAndStopsInReverseOrderAfterZeroingTheMotors) {
  const fs::path config_path = dir_ / "robot.toml";
  std::ofstream(config_path) << config("crash-once:" + (dir_ / "slam_crashed").string());
  const std::string out = (dir_ / "botlab_robot.out").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<std::string> words{BOTLAB_EXE, "robot", "--config", config_path.string()};
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, BOTLAB_EXE, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);

  // Four starts, slam's crash and its restart: five "start" lines.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (count_lines_starting(read_file(dir_ / "record"), "start") < 5 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // a few status lines
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const std::string printed = read_file(out);
  ASSERT_TRUE(WIFEXITED(status)) << printed;
  EXPECT_EQ(WEXITSTATUS(status), 0) << printed;

  // Started in order (the supervisor's lines; the programs' own start lines race each other),
  // slam twice, and stopped one after the other in reverse order.
  size_t at = 0;
  for (const std::string name : {"bridge", "lidar", "slam", "motion_controller"}) {
    const size_t next = printed.find(name + ": started (pid", at);
    ASSERT_NE(next, std::string::npos) << name << " not started after the one before it: " << printed;
    at = next;
  }
  const std::string record = read_file(dir_ / "record");
  EXPECT_EQ(count_lines_starting(record, "start slam"), 2) << record;
  EXPECT_EQ(count_lines_starting(record, "start"), 5) << record;
  EXPECT_EQ(record.substr(record.find("stop")), "stop motion_controller\nstop slam\nstop lidar\nstop bridge\n")
      << printed;
  EXPECT_NE(printed.find("slam: exit 1; restart 1 of 5 in 0.1 s (last output: \"slam: lost its device\")"),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("botlab robot "), std::string::npos) << "status lines: " << printed;
  EXPECT_NE(printed.find("4/4 up, 1 restarts"), std::string::npos) << printed;
  EXPECT_NE(printed.find("stopped motion_controller, slam, lidar, bridge"), std::string::npos) << printed;

  // The zero command first, then before each of the four stops.
  botlab::LogReader log((dir_ / "lcm.log").string());
  int zeros = 0;
  int others = 0;
  while (auto e = log.next()) {
    if (e->channel != "MBOT_MOTOR_COMMAND") continue;
    lcmtypes::mbot_motor_command_t m{};
    ASSERT_GT(m.decode(e->data.data(), 0, static_cast<int>(e->data.size())), 0);
    (m.trans_v == 0.0f && m.angular_v == 0.0f ? zeros : others)++;
  }
  EXPECT_EQ(zeros, 5);
  EXPECT_EQ(others, 0);
}

TEST_F(BotlabRobotCli, AProgramFailingAtStartStopsTheBringUpWithItsMessage) {
  const fs::path config_path = dir_ / "robot.toml";
  std::string text = config("run");
  text += "[exploration]\nenabled = true\nprogram = \"" + (dir_ / "no_such_program").string() + "\"\n";
  std::ofstream(config_path) << text;
  const auto r = botlab::test::run_command(BOTLAB_EXE, "robot --config " + config_path.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("exploration failed at start (exit 127"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("No such file or directory"), std::string::npos) << r.output;
  // The others were started and are stopped again.
  EXPECT_EQ(count_lines_starting(read_file(dir_ / "record"), "stop"), 4) << r.output;
}

TEST_F(BotlabRobotCli, UnknownKeysAreErrorsNamingKeyAndLine) {
  const fs::path config_path = dir_ / "robot.toml";
  std::ofstream(config_path) << "lcm_url = \"memq://\"\n[lidar]\ndevice = \"/dev/ttyUSB0\"\nbaudrate = 256000\n";
  const auto r = botlab::test::run_command(BOTLAB_EXE, "robot --config " + config_path.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(config_path.string() + ":4: unknown key 'baudrate' in [lidar]"), std::string::npos)
      << r.output;
}
