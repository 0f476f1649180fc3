#pragma once
// The supervisor's process table: starts the robot's programs in order, reaps those that end,
// restarts them by the RestartPolicy, and stops them all in reverse order. No LCM: the caller
// reacts to events (before_stop: command the motors to zero while the bridge still runs).
//
// Each child runs in its own process group, so a Ctrl-C at the terminal reaches only the
// supervisor, which then stops the children in its own order; each child also gets SIGTERM if
// the supervisor dies (PR_SET_PDEATHSIG). Its stdin is /dev/null and its stdout and stderr are
// appended to its output file. A program that cannot be executed at all (no such file) fails
// with exit status 127 at once, which the policy treats as a failure at start.
//
// Single-threaded: call poll() regularly (every ~50 ms); it never blocks.
#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

#include "botlab/robot/restart_policy.hpp"

namespace botlab::robot {

struct ProgramSpec {
  std::string name;
  std::vector<std::string> argv;  // argv[0]: a path, or a name looked up on PATH
  std::string output_path;        // stdout and stderr are appended here ("" : /dev/null)
  int nice_increment = 0;         // >= 0: the child runs this much nicer than the supervisor
};

enum class ProgramState { kNotStarted, kRunning, kWaitingToRestart, kFinished, kFailed, kStopped };
const char* to_string(ProgramState state);

struct ProgramStatus {
  ProgramSpec spec;
  ProgramState state = ProgramState::kNotStarted;
  pid_t pid = -1;
  int starts = 0;  // times started
  int failures_in_a_row = 0;
  double started_at_s = 0.0;  // of the current or last run (supervisor clock)
  double restart_at_s = 0.0;  // kWaitingToRestart
  std::string last_exit;      // describe() of the last exit, "" before any
};

class Supervisor {
 public:
  using Clock = std::function<double()>;  // seconds, monotonic
  using Log = std::function<void(const std::string&)>;

  // clock: defaults to the steady clock.
  Supervisor(std::vector<ProgramSpec> programs, RestartPolicy policy, Log log, Clock clock = {});
  ~Supervisor();  // stops whatever still runs (SIGTERM, then SIGKILL)
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Starts every program not started yet, in order, except those `hold` names (started by a
  // later call without them).
  void start_all(const std::vector<std::string>& hold = {});
  // Reaps ended children, decides on each (restart, finished, fatal), starts due restarts.
  // After a fatal decision failed() is true and nothing more is started.
  void poll();
  bool failed() const { return !failure_.empty(); }
  const std::string& failure() const { return failure_; }
  bool all_finished() const;  // every program ended by itself with status 0

  // Stops every program in reverse start order: for each one still running, before_stop(name)
  // is called, then SIGTERM, then SIGKILL after the policy's stop_timeout_s. Returns the names
  // in the order they were stopped.
  std::vector<std::string> stop_all(const std::function<void(const std::string&)>& before_stop = {});

  const std::vector<ProgramStatus>& programs() const { return programs_; }
  const ProgramStatus& program(const std::string& name) const;  // throws std::out_of_range
  int total_restarts() const;

  // The last non-empty line of a program's output file ("" if none), for messages.
  static std::string last_output_line(const std::string& path);

 private:
  void start(ProgramStatus& p);
  void on_exit(ProgramStatus& p, int wait_status);
  void stop_one(ProgramStatus& p);

  std::vector<ProgramStatus> programs_;
  RestartPolicy policy_;
  Log log_;
  Clock clock_;
  std::string failure_;
};

}  // namespace botlab::robot
