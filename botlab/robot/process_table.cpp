#include "botlab/robot/process_table.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace botlab::robot {

const char* to_string(ProgramState state) {
  switch (state) {
    case ProgramState::kNotStarted: return "not started";
    case ProgramState::kRunning: return "running";
    case ProgramState::kWaitingToRestart: return "waiting to restart";
    case ProgramState::kFinished: return "finished";
    case ProgramState::kFailed: return "failed";
    case ProgramState::kStopped: return "stopped";
  }
  return "?";
}

namespace {

double steady_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ProgramExit exit_of(int wait_status, double ran_s, bool first_run) {
  ProgramExit e;
  e.signaled = WIFSIGNALED(wait_status);
  e.code = e.signaled ? WTERMSIG(wait_status) : WEXITSTATUS(wait_status);
  e.ran_s = ran_s;
  e.first_run = first_run;
  return e;
}

}  // namespace

Supervisor::Supervisor(std::vector<ProgramSpec> programs, RestartPolicy policy, Log log, Clock clock)
    : policy_(policy), log_(std::move(log)), clock_(clock ? std::move(clock) : Clock(steady_now_s)) {
  policy_.check();
  for (auto& spec : programs) {
    if (spec.argv.empty()) throw std::invalid_argument("program '" + spec.name + "' has no command");
    ProgramStatus s;
    s.spec = std::move(spec);
    programs_.push_back(std::move(s));
  }
  if (!log_) log_ = [](const std::string&) {};
}

Supervisor::~Supervisor() {
  for (auto it = programs_.rbegin(); it != programs_.rend(); ++it) {
    if (it->state == ProgramState::kRunning) stop_one(*it);
  }
}

void Supervisor::start_all(const std::vector<std::string>& hold) {
  for (auto& p : programs_) {
    if (failed()) return;
    if (std::find(hold.begin(), hold.end(), p.spec.name) != hold.end()) continue;
    if (p.state == ProgramState::kNotStarted) start(p);
  }
}

void Supervisor::start(ProgramStatus& p) {
  std::vector<char*> argv;
  for (auto& word : p.spec.argv) argv.push_back(word.data());
  argv.push_back(nullptr);
  const std::string output = p.spec.output_path.empty() ? std::string("/dev/null") : p.spec.output_path;
  int exec_pipe[2];
  if (pipe2(exec_pipe, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    close(exec_pipe[0]);
    close(exec_pipe[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    if (p.spec.nice_increment > 0) (void)!nice(p.spec.nice_increment);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int in = open("/dev/null", O_RDONLY);
    const int out = open(output.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (in < 0 || out < 0 || dup2(in, 0) < 0 || dup2(out, 1) < 0 || dup2(out, 2) < 0) {
      const int e = errno;
      (void)!write(exec_pipe[1], &e, sizeof e);
      _exit(127);
    }
    execvp(argv[0], argv.data());
    const int e = errno;
    (void)!write(exec_pipe[1], &e, sizeof e);
    _exit(127);
  }
  close(exec_pipe[1]);
  setpgid(pid, pid);  // also from here, so that it holds before any stop
  int child_errno = 0;
  ssize_t n;
  do {
    n = read(exec_pipe[0], &child_errno, sizeof child_errno);
  } while (n < 0 && errno == EINTR);
  close(exec_pipe[0]);
  p.pid = pid;
  p.state = ProgramState::kRunning;
  p.started_at_s = clock_();
  ++p.starts;
  if (n == static_cast<ssize_t>(sizeof child_errno)) {
    log_(p.spec.name + ": cannot run " + p.spec.argv[0] + " (output " + output + "): " + std::strerror(child_errno));
  } else {
    log_(p.spec.name + ": started (pid " + std::to_string(pid) +
         (p.starts > 1 ? ", run " + std::to_string(p.starts) : "") + ")");
  }
}

void Supervisor::poll() {
  for (auto& p : programs_) {
    if (p.state != ProgramState::kRunning) continue;
    int status = 0;
    const pid_t r = waitpid(p.pid, &status, WNOHANG);
    if (r == p.pid) on_exit(p, status);
  }
  if (failed()) return;
  const double now = clock_();
  for (auto& p : programs_) {
    if (p.state == ProgramState::kWaitingToRestart && now >= p.restart_at_s) start(p);
  }
}

void Supervisor::on_exit(ProgramStatus& p, int wait_status) {
  const double now = clock_();
  const ProgramExit e = exit_of(wait_status, now - p.started_at_s, p.starts == 1);
  p.pid = -1;
  p.last_exit = describe(e);
  const RestartDecision d = decide_restart(policy_, e, p.failures_in_a_row);
  p.failures_in_a_row = d.failures;
  const std::string last = last_output_line(p.spec.output_path);
  const std::string said = last.empty() ? "" : " (last output: \"" + last + "\")";
  switch (d.kind) {
    case RestartDecision::Kind::kFinished:
      p.state = ProgramState::kFinished;
      log_(p.spec.name + ": finished (exit 0)");
      break;
    case RestartDecision::Kind::kRestart:
      p.state = ProgramState::kWaitingToRestart;
      p.restart_at_s = now + d.delay_s;
      log_(p.spec.name + ": " + d.reason + said);
      break;
    case RestartDecision::Kind::kFatal:
      p.state = ProgramState::kFailed;
      if (failure_.empty()) failure_ = p.spec.name + " " + d.reason + said;
      log_(p.spec.name + ": " + d.reason + said);
      break;
  }
}

bool Supervisor::all_finished() const {
  return std::all_of(programs_.begin(), programs_.end(),
                     [](const ProgramStatus& p) { return p.state == ProgramState::kFinished; });
}

std::vector<std::string> Supervisor::stop_all(const std::function<void(const std::string&)>& before_stop) {
  std::vector<std::string> order;
  for (auto it = programs_.rbegin(); it != programs_.rend(); ++it) {
    ProgramStatus& p = *it;
    if (p.state == ProgramState::kWaitingToRestart) p.state = ProgramState::kStopped;
    if (p.state != ProgramState::kRunning) continue;
    if (before_stop) before_stop(p.spec.name);
    stop_one(p);
    order.push_back(p.spec.name);
  }
  return order;
}

void Supervisor::stop_one(ProgramStatus& p) {
  // The whole process group: a program's own children go with it.
  kill(-p.pid, SIGTERM);
  const double deadline = clock_() + policy_.stop_timeout_s;
  int status = 0;
  pid_t r = 0;
  while ((r = waitpid(p.pid, &status, WNOHANG)) == 0 && clock_() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (r == 0) {
    log_(p.spec.name + ": did not stop within " + std::to_string(policy_.stop_timeout_s) + " s; SIGKILL");
    kill(-p.pid, SIGKILL);
    waitpid(p.pid, &status, 0);
  }
  const ProgramExit e = exit_of(status, clock_() - p.started_at_s, p.starts == 1);
  p.last_exit = describe(e);
  p.state = ProgramState::kStopped;
  p.pid = -1;
  log_(p.spec.name + ": stopped (" + p.last_exit + ")");
}

const ProgramStatus& Supervisor::program(const std::string& name) const {
  for (const auto& p : programs_) {
    if (p.spec.name == name) return p;
  }
  throw std::out_of_range("no program '" + name + "'");
}

int Supervisor::total_restarts() const {
  int n = 0;
  for (const auto& p : programs_) n += std::max(0, p.starts - 1);
  return n;
}

std::string Supervisor::last_output_line(const std::string& path) {
  if (path.empty()) return "";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
  in.seekg(from);
  std::string tail(static_cast<size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == '\r' || tail.back() == ' ')) tail.pop_back();
  const size_t nl = tail.find_last_of('\n');
  return nl == std::string::npos ? (from == 0 ? tail : "") : tail.substr(nl + 1);
}

}  // namespace botlab::robot
