#pragma once
// Test support for the compat integration tests: a child program with its output in a file.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace botlab::test {

namespace fs = std::filesystem;

// A child process with its output in a file; killed (SIGTERM, then SIGKILL) when dropped.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const fs::path& output, bool stdin_pipe = false) : output_(output) {
    int in[2] = {-1, -1};
    if (stdin_pipe && pipe(in) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      if (stdin_pipe) {
        dup2(in[0], 0);
        close(in[1]);
      }
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execvp(args[0], args.data());
      _exit(127);
    }
    if (stdin_pipe) {
      close(in[0]);
      stdin_ = in[1];
    }
  }
  ~Child() { stop(SIGTERM); }
  bool started() const { return pid_ > 0; }
  std::string output() const {
    std::ifstream f(output_);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
  // Waits up to timeout_s for a line matching `pattern` in the output; its first group.
  std::optional<std::string> wait_for(const std::regex& pattern, double timeout_s) const {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < until) {
      std::smatch m;
      const std::string text = output();
      if (std::regex_search(text, m, pattern)) return m.size() > 1 ? m[1].str() : m[0].str();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return std::nullopt;
  }
  // Sends `signal` and waits up to 5 s for the exit, then kills. Returns the exit status.
  int stop(int signal) {
    if (pid_ <= 0) return -1;
    if (stdin_ >= 0) close(stdin_);
    stdin_ = -1;
    kill(pid_, signal);
    int status = 0;
    for (int i = 0; i < 100; ++i) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return status;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  fs::path output_;
  pid_t pid_ = -1;
  int stdin_ = -1;
};

}  // namespace botlab::test
