#pragma once
// A helper program of the twin (the board, the LCM hub) as a child process that talks in lines:
// its stdout is read here line by line (non-blocking), its stderr is appended to a file, and
// closing its stdin asks it to stop. The twin's own robot programs are supervised by
// botlab/robot/process_table.hpp instead; a helper that dies ends the twin run.
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace botlab::sim::twin {

class HelperProcess {
 public:
  // Throws std::runtime_error when it cannot be started.
  HelperProcess(std::string name, const std::vector<std::string>& argv, const std::string& stderr_path);
  ~HelperProcess();
  HelperProcess(const HelperProcess&) = delete;
  HelperProcess& operator=(const HelperProcess&) = delete;

  // Complete lines that arrived since the last call (no newline), at most waiting wait_ms for
  // the first. Empty at end of output.
  std::vector<std::string> read_lines(int wait_ms);
  // Waits up to timeout_s for a line starting with `prefix` (lines before it are kept for
  // read_lines()); returns the rest of that line, nullopt on timeout or exit.
  std::optional<std::string> wait_for(const std::string& prefix, double timeout_s);
  bool running();  // false once it has exited (reaped)
  std::string exit_description() const;
  int stdout_fd() const { return out_fd_; }
  const std::string& name() const { return name_; }

  // Closes its stdin, reads its remaining output until it exits (at most timeout_s), then
  // SIGTERM and SIGKILL. Returns what it printed meanwhile.
  std::vector<std::string> stop(double timeout_s);

 private:
  void drain(int wait_ms);

  std::string name_;
  pid_t pid_ = -1;
  int in_fd_ = -1;
  int out_fd_ = -1;
  std::string partial_;
  std::vector<std::string> lines_;
  bool exited_ = false;
  int wait_status_ = 0;
};

}  // namespace botlab::sim::twin
