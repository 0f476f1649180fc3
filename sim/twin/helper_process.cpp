#include "sim/twin/helper_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace botlab::sim::twin {

namespace {
double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

HelperProcess::HelperProcess(std::string name, const std::vector<std::string>& argv, const std::string& stderr_path)
    : name_(std::move(name)) {
  if (argv.empty()) throw std::invalid_argument(name_ + ": no command");
  int to_child[2];
  int from_child[2];
  if (pipe2(to_child, O_CLOEXEC) != 0 || pipe2(from_child, O_CLOEXEC) != 0) {
    throw std::runtime_error(name_ + ": pipe: " + std::strerror(errno));
  }
  std::vector<std::string> words = argv;
  std::vector<char*> args;
  for (auto& w : words) args.push_back(w.data());
  args.push_back(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error(name_ + ": fork: " + std::strerror(errno));
  if (pid_ == 0) {
    setpgid(0, 0);  // Ctrl-C reaches the twin only, which stops its helpers in order
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (err < 0 || dup2(to_child[0], 0) < 0 || dup2(from_child[1], 1) < 0 || dup2(err, 2) < 0) _exit(127);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(to_child[0]);
  close(from_child[1]);
  in_fd_ = to_child[1];
  out_fd_ = from_child[0];
  fcntl(out_fd_, F_SETFL, fcntl(out_fd_, F_GETFL) | O_NONBLOCK);
}

HelperProcess::~HelperProcess() {
  if (!exited_) stop(1.0);
  if (in_fd_ >= 0) close(in_fd_);
  if (out_fd_ >= 0) close(out_fd_);
}

void HelperProcess::drain(int wait_ms) {
  if (out_fd_ < 0) return;
  pollfd p{out_fd_, POLLIN, 0};
  if (poll(&p, 1, wait_ms) <= 0) return;
  char buf[65536];
  for (;;) {
    const ssize_t n = read(out_fd_, buf, sizeof buf);
    if (n > 0) {
      partial_.append(buf, static_cast<size_t>(n));
      continue;
    }
    if (n == 0) {  // end of output
      close(out_fd_);
      out_fd_ = -1;
    }
    break;
  }
  size_t start = 0;
  for (size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1) {
    lines_.push_back(partial_.substr(start, nl - start));
  }
  partial_.erase(0, start);
}

std::vector<std::string> HelperProcess::read_lines(int wait_ms) {
  if (lines_.empty())
    drain(wait_ms);
  else
    drain(0);
  std::vector<std::string> out;
  out.swap(lines_);
  return out;
}

std::optional<std::string> HelperProcess::wait_for(const std::string& prefix, double timeout_s) {
  const double until = now_s() + timeout_s;
  size_t checked = 0;
  while (now_s() < until) {
    for (; checked < lines_.size(); ++checked) {
      if (lines_[checked].rfind(prefix, 0) == 0) {
        std::string rest = lines_[checked].substr(prefix.size());
        lines_.erase(lines_.begin() + static_cast<std::ptrdiff_t>(checked));
        return rest;
      }
    }
    if (out_fd_ < 0 || !running()) return std::nullopt;
    drain(50);
  }
  return std::nullopt;
}

bool HelperProcess::running() {
  if (exited_) return false;
  const pid_t r = waitpid(pid_, &wait_status_, WNOHANG);
  if (r == pid_) exited_ = true;
  return !exited_;
}

std::string HelperProcess::exit_description() const {
  if (!exited_) return "running";
  if (WIFSIGNALED(wait_status_)) return "killed by signal " + std::to_string(WTERMSIG(wait_status_));
  return "exit " + std::to_string(WEXITSTATUS(wait_status_));
}

std::vector<std::string> HelperProcess::stop(double timeout_s) {
  if (in_fd_ >= 0) {
    close(in_fd_);
    in_fd_ = -1;
  }
  std::vector<std::string> said;
  const double until = now_s() + timeout_s;
  while (running() && now_s() < until) {
    drain(20);
    for (auto& l : lines_) said.push_back(std::move(l));
    lines_.clear();
  }
  if (running()) {
    kill(-pid_, SIGTERM);
    const double kill_at = now_s() + 1.0;
    while (running() && now_s() < kill_at) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (running()) {
      kill(-pid_, SIGKILL);
      waitpid(pid_, &wait_status_, 0);
      exited_ = true;
    }
  }
  drain(0);
  for (auto& l : lines_) said.push_back(std::move(l));
  lines_.clear();
  return said;
}

}  // namespace botlab::sim::twin
