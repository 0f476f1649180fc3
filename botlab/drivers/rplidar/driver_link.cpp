#include "botlab/drivers/rplidar/driver_link.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <stdexcept>

namespace botlab::rplidar {
namespace {

std::string hex16(uint16_t v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%04X", v);
  return buf;
}

std::string ms_text(std::chrono::milliseconds ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", static_cast<double>(ms.count()) / 1000.0);
  return buf;
}

void add(AssemblerStats& a, const AssemblerStats& b) {
  a.revolutions += b.revolutions;
  a.rays += b.rays;
  a.partial_revolutions += b.partial_revolutions;
  a.undecodable_capsules += b.undecodable_capsules;
  a.low_quality_rays += b.low_quality_rays;
  a.clock_restarts += b.clock_restarts;
}

}  // namespace

std::string scan_mode_name(ScanMode mode) { return mode == ScanMode::kExpress ? "express" : "standard"; }

std::string motor_control_name(MotorControl motor) {
  switch (motor) {
    case MotorControl::kAuto: return "auto";
    case MotorControl::kDtr: return "dtr";
    case MotorControl::kPwm: return "pwm";
    case MotorControl::kNone: return "none";
  }
  return "?";
}

std::string driver_state_name(DriverState state) {
  switch (state) {
    case DriverState::kClosed: return "closed";
    case DriverState::kSettling: return "stopping";
    case DriverState::kAwaitHealth: return "health check";
    case DriverState::kResetting: return "resetting";
    case DriverState::kAwaitInfo: return "device info";
    case DriverState::kAwaitSampleRate: return "sample rate";
    case DriverState::kAwaitAccBoard: return "motor control query";
    case DriverState::kAwaitScanStart: return "starting scan";
    case DriverState::kScanning: return "scanning";
    case DriverState::kFailed: return "failed";
  }
  return "?";
}

int64_t wall_clock_utime_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void DriverOptions::check() const {
  const auto require = [](bool ok, const char* field, const std::string& what) {
    if (!ok) throw std::invalid_argument(std::string("rplidar driver options: ") + field + " " + what);
  };
  require(!device.empty(), "device", "must name a device");
  require(baud > 0 && baud <= 4000000, "baud", "must be in 1..4000000");
  require(motor_pwm >= 1 && motor_pwm <= kMaxMotorPwm, "motor_pwm", "must be in 1..1023");
  require(min_quality >= 0 && min_quality <= 63, "min_quality", "must be in 0..63");
  require(response_timeout.count() > 0, "response_timeout", "must be > 0");
  require(request_attempts >= 1, "request_attempts", "must be >= 1");
  require(acc_board_timeout.count() > 0, "acc_board_timeout", "must be > 0");
  require(stop_settle.count() >= 0, "stop_settle", "must be >= 0");
  require(reset_wait.count() >= 0, "reset_wait", "must be >= 0");
  require(stall_timeout.count() > 0, "stall_timeout", "must be > 0");
  require(reconnect_initial.count() > 0, "reconnect_initial", "must be > 0");
  require(reconnect_max >= reconnect_initial, "reconnect_max", "must be >= reconnect_initial");
  parser.check();
}

DriverLink::DriverLink(DriverOptions options, DriverHandlers handlers, std::function<int64_t()> utime_now_us)
    : options_((options.check(), std::move(options))),
      handlers_(std::move(handlers)),
      utime_now_us_(std::move(utime_now_us)),
      parser_(options_.parser),
      backoff_(options_.reconnect_initial) {}

void DriverLink::event(const std::string& line) const {
  if (handlers_.on_event) handlers_.on_event(line);
}

const DriverStats& DriverLink::stats() const {
  stats_.parser = parser_.stats();
  stats_.assembler = assembler_totals_;
  if (assembler_) add(stats_.assembler, assembler_->stats());
  return stats_;
}

void DriverLink::service(Clock::time_point now) {
  if (state_ == DriverState::kFailed) return;
  if (state_ == DriverState::kClosed) {
    if (now >= deadline_) try_open(now);
    return;
  }
  read_available(now);
  if (state_ == DriverState::kClosed || state_ == DriverState::kFailed) return;
  if (now >= deadline_) on_timeout(now);
}

void DriverLink::try_open(Clock::time_point now) {
  std::string error;
  if (!port_.open(options_.device, options_.baud, &error)) {
    ++stats_.open_failures;
    deadline_ = now + backoff_;
    backoff_ = std::min(backoff_ * 2, options_.reconnect_max);
    if (!open_failure_reported_) {
      event("cannot open " + options_.device + " (" + error + "); retrying, at most every " +
            ms_text(options_.reconnect_max));
      open_failure_reported_ = true;
    }
    return;
  }
  backoff_ = options_.reconnect_initial;
  open_failure_reported_ = false;
  ++stats_.connects;
  pwm_motor_.reset();
  event("connected to " + options_.device + " at " + std::to_string(options_.baud) + " baud" +
        (stats_.connects > 1 ? " (reconnect " + std::to_string(stats_.reconnects()) + ")" : ""));
  begin_startup(now);
}

void DriverLink::lose_connection(const std::string& why, Clock::time_point now) {
  port_.close();
  parser_.reset();
  if (assembler_) {
    assembler_->restart();
    add(assembler_totals_, assembler_->stats());
    assembler_.reset();
  }
  ++stats_.disconnects;
  state_ = DriverState::kClosed;
  deadline_ = now + backoff_;
  event("lost " + options_.device + " (" + why + "); reopening");
}

bool DriverLink::send(const std::vector<uint8_t>& bytes, Clock::time_point now) {
  const IoResult r = port_.write_all(bytes.data(), bytes.size());
  if (r.status == IoStatus::kClosed) {
    lose_connection(r.error, now);
    return false;
  }
  stats_.tx_bytes += r.bytes;
  return true;
}

void DriverLink::ask(const std::vector<uint8_t>& request, uint8_t answer_type, DriverState waiting,
                     std::chrono::milliseconds timeout, Clock::time_point now) {
  pending_request_ = request;
  pending_type_ = answer_type;
  pending_timeout_ = timeout;
  attempts_ = 1;
  parser_.expect(answer_type);
  if (!send(request, now)) return;
  state_ = waiting;
  deadline_ = now + timeout;
}

void DriverLink::begin_startup(Clock::time_point now) {
  parser_.reset();
  if (assembler_) {
    assembler_->restart();
    add(assembler_totals_, assembler_->stats());
    assembler_.reset();
  }
  if (!send(encode_request({command::kStop, {}}), now)) return;
  state_ = DriverState::kSettling;
  deadline_ = now + options_.stop_settle;
}

void DriverLink::request_health(Clock::time_point now) {
  port_.flush_input();
  ask(encode_request({command::kGetHealth, {}}), data_type::kHealth, DriverState::kAwaitHealth,
      options_.response_timeout, now);
}

void DriverLink::on_timeout(Clock::time_point now) {
  switch (state_) {
    case DriverState::kSettling:
    case DriverState::kResetting: request_health(now); return;
    case DriverState::kAwaitAccBoard:
      // An A1 does not know the request: no answer means no PWM motor control.
      ++stats_.unanswered_requests;
      pwm_motor_ = false;
      event("no answer to GET_ACC_BOARD_FLAG: motor by DTR (A1)");
      start_scan(now);
      return;
    case DriverState::kAwaitHealth:
    case DriverState::kAwaitInfo:
    case DriverState::kAwaitSampleRate:
      ++stats_.unanswered_requests;
      if (attempts_ < options_.request_attempts) {
        ++attempts_;
        parser_.expect(pending_type_);
        if (send(pending_request_, now)) deadline_ = now + pending_timeout_;
        return;
      }
      lose_connection("no answer to " + driver_state_name(state_) + " after " +
                          std::to_string(options_.request_attempts) + " attempts",
                      now);
      return;
    case DriverState::kAwaitScanStart:
    case DriverState::kScanning: {
      ++stats_.stalls;
      const auto since = state_ == DriverState::kAwaitScanStart ? "since the scan request" : "since the last one";
      event("no revolution for " + ms_text(options_.stall_timeout) + " " + since +
            " (motor stalled or stream unusable); restarting the scan");
      begin_startup(now);
      return;
    }
    case DriverState::kClosed:
    case DriverState::kFailed: return;
  }
}

void DriverLink::read_available(Clock::time_point now) {
  constexpr size_t kMaxBytesPerService = 64 * 1024;
  std::array<uint8_t, 4096> buf;
  size_t total = 0;
  while (total < kMaxBytesPerService && port_.is_open()) {
    const IoResult r = port_.read_some(buf.data(), buf.size());
    if (r.status == IoStatus::kClosed) {
      lose_connection(r.error, now);
      return;
    }
    if (r.status == IoStatus::kWouldBlock || r.bytes == 0) return;
    const TimestampUs received_us = utime_now_us_();
    total += r.bytes;
    stats_.rx_bytes += r.bytes;
    responses_.clear();
    parser_.feed(buf.data(), r.bytes, responses_);
    for (const Response& response : responses_) {
      handle(response, received_us, now);
      if (state_ == DriverState::kClosed || state_ == DriverState::kFailed) return;
    }
  }
}

void DriverLink::handle(const Response& response, TimestampUs received_us, Clock::time_point now) {
  if (const auto* health = std::get_if<DeviceHealth>(&response)) {
    if (state_ == DriverState::kAwaitHealth) on_health(*health, now);
    return;
  }
  if (const auto* info = std::get_if<DeviceInfo>(&response)) {
    if (state_ != DriverState::kAwaitInfo) return;
    info_ = *info;
    char line[160];
    std::snprintf(line, sizeof line, "device: model 0x%02X, firmware %u.%02u, hardware %u, serial %s", info->model,
                  info->firmware_major, info->firmware_minor, info->hardware, info->serial_hex().c_str());
    event(line);
    ask(encode_request({command::kGetSampleRate, {}}), data_type::kSampleRate, DriverState::kAwaitSampleRate,
        options_.response_timeout, now);
    return;
  }
  if (const auto* rate = std::get_if<SampleRate>(&response)) {
    if (state_ != DriverState::kAwaitSampleRate) return;
    sample_rate_ = *rate;
    event("sample time: standard " + std::to_string(rate->standard_us) + " us, express " +
          std::to_string(rate->express_us) + " us");
    after_sample_rate(now);
    return;
  }
  if (const auto* flags = std::get_if<AccBoardFlags>(&response)) {
    if (state_ != DriverState::kAwaitAccBoard) return;
    pwm_motor_ = flags->motor_pwm_supported();
    event(std::string("accessory board: ") +
          (*pwm_motor_ ? "motor PWM control (A2): SET_MOTOR_PWM" : "no motor PWM control: DTR"));
    start_scan(now);
    return;
  }
  if (state_ != DriverState::kAwaitScanStart && state_ != DriverState::kScanning) return;
  if (std::holds_alternative<Descriptor>(response)) return;
  revolutions_.clear();
  if (const auto* node = std::get_if<NodePacket>(&response)) {
    assembler_->add_node(*node, received_us, revolutions_);
  } else if (const auto* capsule = std::get_if<CapsulePacket>(&response)) {
    assembler_->add_capsule(*capsule, received_us, revolutions_);
  }
  for (Revolution& rev : revolutions_) {
    if (state_ == DriverState::kAwaitScanStart) event("scanning (" + scan_mode_name(options_.mode) + ")");
    state_ = DriverState::kScanning;
    reset_used_ = false;  // a working scan earns the reset back
    deadline_ = now + options_.stall_timeout;
    ++stats_.revolutions;
    if (handlers_.on_revolution) handlers_.on_revolution(std::move(rev));
  }
}

void DriverLink::on_health(const DeviceHealth& health, Clock::time_point now) {
  if (health.status == HealthStatus::kGood) {
    // fall through to the device info
  } else if (health.status == HealthStatus::kWarning) {
    ++stats_.health_warnings;
    event("health warning, code " + hex16(health.error_code) + "; scanning anyway");
  } else {
    ++stats_.health_errors;
    if (reset_used_) {
      failure_ =
          "device health error, code " + hex16(health.error_code) + ", again after a reset: the lidar needs attention";
      event(failure_);
      motor_off();
      port_.close();
      state_ = DriverState::kFailed;
      deadline_ = Clock::time_point::max();
      return;
    }
    event("health " + health_name(health.status) + ", code " + hex16(health.error_code) + "; sending RESET");
    reset_used_ = true;
    ++stats_.resets;
    parser_.reset();
    if (!send(encode_request({command::kReset, {}}), now)) return;
    state_ = DriverState::kResetting;
    deadline_ = now + options_.reset_wait;
    return;
  }
  ask(encode_request({command::kGetInfo, {}}), data_type::kDeviceInfo, DriverState::kAwaitInfo,
      options_.response_timeout, now);
}

void DriverLink::after_sample_rate(Clock::time_point now) {
  if (options_.motor == MotorControl::kAuto && !pwm_motor_) {
    ask(get_acc_board_flag_request(), data_type::kAccBoardFlag, DriverState::kAwaitAccBoard, options_.acc_board_timeout,
        now);
    return;
  }
  start_scan(now);
}

void DriverLink::motor_on() {
  const bool pwm =
      options_.motor == MotorControl::kPwm || (options_.motor == MotorControl::kAuto && pwm_motor_.value_or(false));
  const bool dtr =
      options_.motor == MotorControl::kDtr || (options_.motor == MotorControl::kAuto && !pwm_motor_.value_or(false));
  if (pwm) {
    const auto request = set_motor_pwm_request(options_.motor_pwm);
    const IoResult r = port_.write_all(request.data(), request.size());
    if (r.status == IoStatus::kOk) stats_.tx_bytes += r.bytes;
  }
  if (dtr) {
    std::string error;
    // The A1's adapter runs the motor while DTR is clear.
    if (!port_.set_dtr(false, &error) && !dtr_warning_given_) {
      event("cannot drive the motor by DTR (" + error + "); scanning anyway");
      dtr_warning_given_ = true;
    }
  }
}

void DriverLink::motor_off() {
  if (!port_.is_open()) return;
  const bool pwm =
      options_.motor == MotorControl::kPwm || (options_.motor == MotorControl::kAuto && pwm_motor_.value_or(false));
  if (pwm) {
    const auto request = set_motor_pwm_request(0);
    port_.write_all(request.data(), request.size());
  }
  if (options_.motor == MotorControl::kDtr || (options_.motor == MotorControl::kAuto && !pwm_motor_.value_or(false))) {
    std::string error;
    port_.set_dtr(true, &error);
  }
}

void DriverLink::start_scan(Clock::time_point now) {
  motor_on();
  AssemblerOptions a;
  const uint16_t period = options_.mode == ScanMode::kExpress ? sample_rate_->express_us : sample_rate_->standard_us;
  if (period == 0) {
    lose_connection("the device reports a sample time of 0 us", now);
    return;
  }
  a.sample_period_us = period;
  a.baud = options_.baud;
  a.min_quality = options_.min_quality;
  a.express_quality = options_.express_quality;
  if (assembler_) add(assembler_totals_, assembler_->stats());
  assembler_.emplace(a);
  const bool express = options_.mode == ScanMode::kExpress;
  parser_.expect(express ? data_type::kCapsule : data_type::kMeasurement);
  if (!send(express ? express_scan_request() : encode_request({command::kScan, {}}), now)) return;
  ++stats_.scan_starts;
  state_ = DriverState::kAwaitScanStart;
  deadline_ = now + options_.stall_timeout;
}

void DriverLink::shutdown() {
  if (port_.is_open()) {
    const auto stop = encode_request({command::kStop, {}});
    port_.write_all(stop.data(), stop.size());
    motor_off();
    port_.close();
  }
  if (state_ != DriverState::kFailed) state_ = DriverState::kClosed;
}

}  // namespace botlab::rplidar
