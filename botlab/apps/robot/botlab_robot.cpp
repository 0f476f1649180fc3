// `botlab robot [--config robot.toml]`: brings the robot's programs up (mbot_bridge,
// rplidar_driver, slam, motion_controller, optionally exploration and lcm-logger), supervises
// them (restarts with backoff, a limit), prints a status line a second from the robot's LCM, and
// on Ctrl-C / SIGTERM commands the motors to zero and stops everything in reverse order.
// Configuration: botlab/robot/robot_config.hpp, data/robot/robot.toml.
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

#include "botlab/apps/botlab_commands.hpp"
#include "botlab/apps/robot/robot_session.hpp"
#include "botlab/robot/robot_config.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct RobotCli {
  std::string config_path;
  std::string lcm_url;
  std::string log_dir;
  double duration_s = 0.0;
};

void say(const std::string& line) { std::fprintf(stderr, "botlab robot: %s\n", line.c_str()); }

int run_robot(const RobotCli& c) {
  namespace rb = botlab::robot;
  rb::RobotConfig config = c.config_path.empty() ? rb::default_robot_config() : rb::read_robot_config(c.config_path);
  if (!c.lcm_url.empty()) config.lcm_url = c.lcm_url;
  if (!c.log_dir.empty()) config.log_dir = c.log_dir;
  rb::RobotSession session(config, say);
  session.set_status_sink([](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  say("LCM " + config.lcm_url + ", program output in " + config.log_dir + "/ (Ctrl-C stops)");
  session.start();
  bool ok = true;
  while (!g_stop) {
    ok = session.step(50);
    if (!ok) break;
    if (c.duration_s > 0 && session.elapsed_s() >= c.duration_s) break;
    if (session.supervisor().all_finished()) break;
  }
  if (!ok) say("error: " + session.supervisor().failure());
  const std::vector<std::string> order = session.stop();
  std::string stopped;
  for (const auto& name : order) stopped += (stopped.empty() ? "" : ", ") + name;
  say("stopped " + (stopped.empty() ? std::string("nothing (no program was running)") : stopped) + " after " +
      std::to_string(static_cast<int>(session.elapsed_s())) + " s, " +
      std::to_string(session.supervisor().total_restarts()) + " restarts");
  return ok ? 0 : 1;
}

}  // namespace

std::function<int()> botlab::cli::add_robot_command(CLI::App& app) {
  auto c = std::make_shared<RobotCli>();
  CLI::App* cmd = app.add_subcommand(
      "robot",
      "Bring the robot up: start and supervise mbot_bridge, rplidar_driver, slam, motion_controller "
      "(and exploration, lcm-logger when enabled) as the configuration says; a status line a second; "
      "Ctrl-C commands the motors to zero and stops them all. Exit 0 after Ctrl-C, --duration or when "
      "every program finished; 1 when a program failed at start or beyond its restart limit");
  cmd->add_option("--config", c->config_path, "Robot configuration (TOML; data/robot/robot.toml has every key)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--lcm-url", c->lcm_url, "Override the configuration's lcm_url");
  cmd->add_option("--log-dir", c->log_dir, "Override the configuration's log_dir");
  cmd->add_option("--duration", c->duration_s, "Stop after this many seconds (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  return [c, cmd]() -> int {
    if (!cmd->parsed()) return -1;
    try {
      return run_robot(*c);
    } catch (const std::exception& e) {
      std::cerr << "botlab robot: error: " << e.what() << "\n";
      return 1;
    }
  };
}
