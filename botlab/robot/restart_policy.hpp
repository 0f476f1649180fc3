#pragma once
// When a supervised program that ended is started again. Pure: an exit and the program's history
// in, a decision out (the supervisor in process_table.hpp acts on it).
//
// Rules, in order:
//   1. Exit status 0 is a program that finished its job (exploration done, a timed run): it is
//      not restarted.
//   2. A program that fails (non-zero status or a signal) within startup_grace_s of its first
//      start was given a wrong option or device: restarting cannot help, so it is fatal (the
//      supervisor stops the others and reports the program's last output line).
//   3. A run that lasted stable_after_s or longer clears the program's count of failures.
//   4. Otherwise the failure is counted; beyond max_restarts failures in a row it is fatal, else
//      the program is started again after restart_delay_s x 2^(failures - 1), at most
//      restart_delay_max_s (exponential backoff, so a device that keeps failing is not hammered).
#include <string>

namespace botlab::robot {

struct RestartPolicy {
  int max_restarts = 5;               // >= 0: restarts in a row before giving up
  double restart_delay_s = 1.0;       // > 0: wait before the first restart
  double restart_delay_max_s = 16.0;  // >= restart_delay_s
  double stable_after_s = 30.0;       // > 0: a run this long clears the failure count
  double startup_grace_s = 2.0;       // >= 0: a first run failing sooner is fatal (0: never)
  double stop_timeout_s = 3.0;        // > 0: SIGTERM, then SIGKILL after this long
  void check() const;                 // throws std::invalid_argument naming the field
};

struct ProgramExit {
  bool signaled = false;
  int code = 0;  // exit status, or the signal number when signaled
  double ran_s = 0.0;
  bool first_run = true;
  bool failed() const { return signaled || code != 0; }
};

// "exit 3", "killed by SIGSEGV".
std::string describe(const ProgramExit& exit);

struct RestartDecision {
  enum class Kind { kFinished, kRestart, kFatal };
  Kind kind = Kind::kFinished;
  double delay_s = 0.0;  // kRestart
  int failures = 0;      // the program's failures in a row after this exit
  std::string reason;    // kFatal: why; kRestart: "restart 2 of 5 in 2.0 s"
};

// failures_before: the program's failures in a row before this exit.
RestartDecision decide_restart(const RestartPolicy& policy, const ProgramExit& exit, int failures_before);

}  // namespace botlab::robot
