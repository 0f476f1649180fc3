#pragma once
// One bring-up of the robot's programs, shared by `botlab robot` and `botlab twin`: the
// supervisor (botlab/robot/process_table.hpp) over the configured programs, an LCM connection on
// the robot's URL that hears every channel for the status line (botlab/robot/robot_status.hpp),
// and the stop sequence: a zero MBOT_MOTOR_COMMAND published first and again before each program
// is stopped (reverse start order, the bridge after everything that commands the motors), so the
// last command the board receives is "stop".
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "botlab/robot/process_table.hpp"
#include "botlab/robot/robot_config.hpp"
#include "botlab/robot/robot_status.hpp"

namespace botlab::robot {

// Where a configured program's executable is: a name with a '/' as given; a bare name beside
// `self_dir` or in the build's program directories under it (../../sim/..., ...) when there,
// else the name itself (looked up on PATH when started).
std::string resolve_program(const std::string& program, const std::string& self_dir);

// The directory of the running executable.
std::string self_directory();

class RobotSession {
 public:
  using Log = std::function<void(const std::string&)>;
  // Raw messages for a caller that wants more than the status (the twin's log and report).
  using Listener = std::function<void(const lcm::ReceiveBuffer&, const std::string& channel, double wall_s)>;

  // Makes config.log_dir, opens LCM on config.lcm_url (throws std::runtime_error if it cannot).
  RobotSession(const RobotConfig& config, Log log, Listener listener = {});
  ~RobotSession();

  // Every program runs this much nicer than this process (the twin: the emulated devices, which
  // on a robot do not share the computer's CPU, come first). Before start().
  void set_program_nice_increment(int increment);
  // Starts the programs, except those named in `hold` (start_held() starts them).
  void start(const std::vector<std::string>& hold = {});
  void start_held();
  // Handles LCM for up to wait_ms, polls the programs, prints the status line when due
  // (status_line(line) if set, else the log). False once the supervisor has failed.
  bool step(int wait_ms);
  // Zero motor command, then every program stopped in reverse order; returns the stop order.
  std::vector<std::string> stop();

  void publish_zero_motor_command();
  lcm::LCM& lcm() { return *lcm_; }
  const Supervisor& supervisor() const { return *supervisor_; }
  const RobotStatus& status() const { return status_; }
  double elapsed_s() const;
  void set_status_sink(Log sink) { status_sink_ = std::move(sink); }

 private:
  void on_raw(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

  RobotConfig config_;
  Log log_;
  Log status_sink_;
  Listener listener_;
  std::unique_ptr<lcm::LCM> lcm_;
  lcm::Subscription* subscription_ = nullptr;
  std::unique_ptr<Supervisor> supervisor_;
  RobotStatus status_;
  double start_s_ = 0.0;
  double next_status_s_ = 0.0;
  bool stopped_ = false;
};

}  // namespace botlab::robot
