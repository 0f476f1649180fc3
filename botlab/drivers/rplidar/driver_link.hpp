#pragma once
// The rplidar_driver's work with no LCM in it: keeps the device open (reopening it with
// exponential backoff after an unplug), checks health and reads the device's identity on every
// connect, starts the motor and the scan, turns the byte stream into whole revolutions, and
// recovers from what goes wrong, counting it all (DriverStats).
//
// Start-up on every connect: STOP, GET_HEALTH, GET_INFO, GET_SAMPLERATE, (GET_ACC_BOARD_FLAG
// when the motor control is auto), motor on, SCAN or EXPRESS_SCAN. An unanswered request is
// asked again (request_attempts in all) and then the device is reopened.
// Health: "warning" is reported and the scan goes on; "error" is reported with its code, the
// device is sent RESET once (the only way the protocol clears its protection stop) and asked
// again after reset_wait; an error again means the device is broken: state kFailed, which the
// program turns into a non-zero exit. A revolution received after a reset earns the reset back.
// Stall: no revolution within stall_timeout of the scan request or of the previous revolution
// (the motor stopped, the device stopped sending, the stream is unusable) is reported, and the
// driver starts over from STOP and the health check, so a device that failed is noticed.
// Motor: kDtr clears DTR to run the motor (the A1's USB adapter), kPwm sends SET_MOTOR_PWM (A2),
// kAuto asks GET_ACC_BOARD_FLAG and uses PWM when the device says it supports it, else DTR.
// A device without modem lines (a pseudo-terminal) is reported once and the scan goes on.
//
// Single-threaded: the owner waits until fd() is readable or next_deadline() passes, then calls
// service(now).
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "botlab/drivers/rplidar/protocol.hpp"
#include "botlab/drivers/rplidar/response_parser.hpp"
#include "botlab/drivers/rplidar/scan_assembler.hpp"
#include "botlab/drivers/rplidar/serial_device.hpp"

namespace botlab::rplidar {

enum class ScanMode { kStandard, kExpress };
enum class MotorControl { kAuto, kDtr, kPwm, kNone };
std::string scan_mode_name(ScanMode mode);
std::string motor_control_name(MotorControl motor);

struct DriverOptions {
  std::string device = "/dev/ttyUSB0";  // a symlink is resolved again at every open
  int baud = 115200;                    // > 0: A1 115200, A2 256000
  ScanMode mode = ScanMode::kStandard;
  MotorControl motor = MotorControl::kAuto;
  uint16_t motor_pwm = kDefaultMotorPwm;             // 1..1023, for kPwm
  int min_quality = 0;                               // 0..63: weaker SCAN returns become "no return"
  float express_quality = 47.0f;                     // intensity of an express return (no quality on the wire)
  std::chrono::milliseconds response_timeout{500};   // > 0: per request
  int request_attempts = 3;                          // >= 1
  std::chrono::milliseconds acc_board_timeout{200};  // > 0: an A1 does not answer at all
  std::chrono::milliseconds stop_settle{20};         // >= 0: after STOP, before the input is flushed
  std::chrono::milliseconds reset_wait{1000};        // >= 0: after RESET, before the next request
  std::chrono::milliseconds stall_timeout{1000};     // > 0
  std::chrono::milliseconds reconnect_initial{100};  // > 0
  std::chrono::milliseconds reconnect_max{2000};     // >= reconnect_initial
  ResponseParserOptions parser;
  void check() const;  // throws std::invalid_argument naming the field
};

struct DriverStats {
  uint64_t rx_bytes = 0;
  uint64_t tx_bytes = 0;
  uint64_t connects = 0;
  uint64_t disconnects = 0;
  uint64_t open_failures = 0;
  uint64_t unanswered_requests = 0;  // timed out (each attempt)
  uint64_t health_warnings = 0;
  uint64_t health_errors = 0;
  uint64_t resets = 0;
  uint64_t stalls = 0;
  uint64_t scan_starts = 0;
  uint64_t revolutions = 0;    // handed to the owner
  ResponseParserStats parser;  // summed over every connection
  AssemblerStats assembler;    // summed over every scan
  uint64_t reconnects() const { return connects > 0 ? connects - 1 : 0; }
};

enum class DriverState {
  kClosed,    // waiting to (re)open the device
  kSettling,  // STOP sent, waiting stop_settle
  kAwaitHealth,
  kResetting,  // RESET sent, waiting reset_wait
  kAwaitInfo,
  kAwaitSampleRate,
  kAwaitAccBoard,
  kAwaitScanStart,  // scan requested, waiting for its first revolution
  kScanning,
  kFailed  // the device reported an error again after a reset: give up
};
std::string driver_state_name(DriverState state);

struct DriverHandlers {
  std::function<void(Revolution&&)> on_revolution;
  std::function<void(const std::string&)> on_event;  // one human-readable line per event
};

// Microseconds since the Unix epoch (LCM's utime) from the system clock.
int64_t wall_clock_utime_us();

class DriverLink {
 public:
  using Clock = std::chrono::steady_clock;

  DriverLink(DriverOptions options, DriverHandlers handlers,
             std::function<int64_t()> utime_now_us = wall_clock_utime_us);

  DriverState state() const { return state_; }
  bool failed() const { return state_ == DriverState::kFailed; }
  const std::string& failure() const { return failure_; }
  bool connected() const { return port_.is_open(); }
  int fd() const { return port_.fd(); }
  Clock::time_point next_deadline() const { return deadline_; }

  // Everything due at `now`: an open attempt, reading and handling what arrived, timeouts.
  void service(Clock::time_point now);
  // Stops the scan and the motor (STOP, then PWM 0 or DTR set) and closes the device.
  void shutdown();

  const DriverStats& stats() const;
  const std::optional<DeviceInfo>& device_info() const { return info_; }
  const std::optional<SampleRate>& sample_rate() const { return sample_rate_; }
  const DriverOptions& options() const { return options_; }

 private:
  void try_open(Clock::time_point now);
  void lose_connection(const std::string& why, Clock::time_point now);
  bool send(const std::vector<uint8_t>& bytes, Clock::time_point now);
  void ask(const std::vector<uint8_t>& request, uint8_t answer_type, DriverState waiting,
           std::chrono::milliseconds timeout, Clock::time_point now);
  void begin_startup(Clock::time_point now);
  void request_health(Clock::time_point now);
  void on_timeout(Clock::time_point now);
  void handle(const Response& response, TimestampUs received_us, Clock::time_point now);
  void on_health(const DeviceHealth& health, Clock::time_point now);
  void after_sample_rate(Clock::time_point now);
  void start_scan(Clock::time_point now);
  void motor_on();
  void motor_off();
  void read_available(Clock::time_point now);
  void event(const std::string& line) const;
  void absorb_parser();
  void absorb_assembler();

  DriverOptions options_;
  DriverHandlers handlers_;
  std::function<int64_t()> utime_now_us_;
  SerialDevice port_;
  ResponseParser parser_;
  std::optional<ScanAssembler> assembler_;
  DriverState state_ = DriverState::kClosed;
  std::string failure_;
  Clock::time_point deadline_{};
  std::chrono::milliseconds backoff_{0};
  bool open_failure_reported_ = false;
  // The request in flight, for repeats.
  std::vector<uint8_t> pending_request_;
  uint8_t pending_type_ = 0;
  std::chrono::milliseconds pending_timeout_{0};
  int attempts_ = 0;
  bool reset_used_ = false;
  bool dtr_warning_given_ = false;
  std::optional<bool> pwm_motor_;  // decided per connection (kAuto)
  std::optional<DeviceInfo> info_;
  std::optional<SampleRate> sample_rate_;
  mutable DriverStats stats_;
  ResponseParserStats parser_seen_{};
  AssemblerStats assembler_totals_{};  // of finished scans
  std::vector<Response> responses_;
  std::vector<Revolution> revolutions_;
};

}  // namespace botlab::rplidar
