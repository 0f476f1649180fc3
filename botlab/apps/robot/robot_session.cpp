#include "botlab/apps/robot/robot_session.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "botlab/messages/channels.hpp"
#include "botlab/messages/lcm_delivery.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"

namespace botlab::robot {

namespace fs = std::filesystem;

namespace {

double wall_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const char* exploration_state_name(int8_t state) {
  switch (state) {
    case lcmtypes::exploration_status_t::STATE_INITIALIZING: return "initializing";
    case lcmtypes::exploration_status_t::STATE_EXPLORING_MAP: return "exploring";
    case lcmtypes::exploration_status_t::STATE_RETURNING_HOME: return "returning home";
    case lcmtypes::exploration_status_t::STATE_COMPLETED_EXPLORATION: return "completed";
    case lcmtypes::exploration_status_t::STATE_FAILED_EXPLORATION: return "failed";
  }
  return "unknown";
}

}  // namespace

std::string self_directory() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string resolve_program(const std::string& program, const std::string& self_dir) {
  if (program.find('/') != std::string::npos) return program;
  const fs::path beside = fs::path(self_dir) / program;
  if (access(beside.c_str(), X_OK) == 0) return beside.string();
  return program;
}

RobotSession::RobotSession(const RobotConfig& config, Log log, Listener listener)
    : config_(config), log_(std::move(log)), listener_(std::move(listener)) {
  config_.check();
  if (!config_.log_dir.empty()) fs::create_directories(config_.log_dir);
  lcm_ = std::make_unique<lcm::LCM>(config_.lcm_url);
  if (!lcm_->good()) throw std::runtime_error("cannot open LCM at '" + config_.lcm_url + "'");
  subscription_ = lcm_->subscribe(".*", &RobotSession::on_raw, this);
  const std::string self = self_directory();
  std::vector<ProgramSpec> specs;
  for (const ProgramConfig& p : config_.programs) {
    if (!p.enabled) continue;
    ProgramSpec s;
    s.name = p.name;
    s.argv = program_command(config_, p);
    s.argv[0] = resolve_program(s.argv[0], self);
    s.output_path = config_.log_dir.empty() ? "" : (fs::path(config_.log_dir) / (p.name + ".log")).string();
    specs.push_back(std::move(s));
  }
  supervisor_ = std::make_unique<Supervisor>(std::move(specs), config_.restart, log_);
}

RobotSession::~RobotSession() {
  if (!stopped_) stop();
}

void RobotSession::set_program_nice_increment(int increment) {
  std::vector<ProgramSpec> specs;
  for (const auto& p : supervisor_->programs()) {
    specs.push_back(p.spec);
    specs.back().nice_increment = increment;
  }
  supervisor_ = std::make_unique<Supervisor>(std::move(specs), config_.restart, log_);
}

void RobotSession::start_held() { supervisor_->start_all(); }

void RobotSession::start(const std::vector<std::string>& hold) {
  start_s_ = wall_now_s();
  next_status_s_ = start_s_ + config_.status_period_s;
  for (const auto& p : supervisor_->programs()) {
    std::string command;
    for (const auto& word : p.spec.argv) command += (command.empty() ? "" : " ") + word;
    log_(p.spec.name + ": " + command + (p.spec.output_path.empty() ? "" : " > " + p.spec.output_path));
  }
  supervisor_->start_all(hold);
}

double RobotSession::elapsed_s() const { return wall_now_s() - start_s_; }

bool RobotSession::step(int wait_ms) {
  // A signal (Ctrl-C) interrupts the wait: not a failure.
  if (lcm_->handleTimeout(wait_ms) < 0 && errno != EINTR) throw std::runtime_error("LCM failed on " + config_.lcm_url);
  supervisor_->poll();
  const double now = wall_now_s();
  if (now >= next_status_s_) {
    ProgramsUp up;
    for (const auto& p : supervisor_->programs()) {
      ++up.configured;
      if (p.state == ProgramState::kRunning) ++up.running;
    }
    up.restarts = supervisor_->total_restarts();
    const std::string line = status_.take_line(now, now - start_s_, up);
    (status_sink_ ? status_sink_ : log_)(line);
    next_status_s_ += config_.status_period_s;
    if (next_status_s_ < now) next_status_s_ = now + config_.status_period_s;
  }
  return !supervisor_->failed();
}

void RobotSession::publish_zero_motor_command() {
  lcmtypes::mbot_motor_command_t stop;
  stop.utime =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count();
  stop.trans_v = 0.0f;
  stop.angular_v = 0.0f;
  lcm_->publish(channels::kMotorCommand, &stop);
}

std::vector<std::string> RobotSession::stop() {
  stopped_ = true;
  publish_zero_motor_command();
  log_("stopping: zero MBOT_MOTOR_COMMAND published");
  const std::vector<std::string> order = supervisor_->stop_all([this](const std::string&) {
    publish_zero_motor_command();
    lcm_->handleTimeout(0);  // let the bridge take it while it still runs
  });
  lcm_->unsubscribe(subscription_);
  const LcmDelivery delivery = finish_lcm_delivery(*lcm_);
  if (delivery.stream && !delivery.delivered) log_("warning: " + delivery.problem);
  return order;
}

void RobotSession::on_raw(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  const double now = wall_now_s();
  status_.on_message(channel, now);
  if (channel == channels::kLidar) {
    lcmtypes::lidar_t m;
    if (m.decode(rbuf->data, 0, rbuf->data_size) > 0) status_.on_lidar(m.utime, m.num_ranges, now);
  } else if (channel == channels::kSlamPose) {
    lcmtypes::pose_xyt_t m;
    if (m.decode(rbuf->data, 0, rbuf->data_size) > 0) status_.on_slam_pose(m.utime, now);
  } else if (channel == channels::kExplorationStatus) {
    lcmtypes::exploration_status_t m;
    if (m.decode(rbuf->data, 0, rbuf->data_size) > 0) status_.on_exploration_state(exploration_state_name(m.state));
  }
  if (listener_) listener_(*rbuf, channel, now);
}

}  // namespace botlab::robot
