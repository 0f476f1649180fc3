#pragma once
// An emulated Slamtec RPLidar A1/A2: the device end of the protocol (botlab/drivers/rplidar),
// its rays cast by the simulator's lidar model (sim/lib/lidar_model.hpp) in a World from a pose
// that may change with time. No I/O: requests in, bytes out at the time they would finish
// arriving over a UART at `baud` (10 bits a byte), so a host sees the real device's timing.
//
// The device: answers GET_INFO, GET_HEALTH, GET_SAMPLERATE while idle, and GET_ACC_BOARD_FLAG
// as an A2 (an A1 ignores it); SCAN / FORCE_SCAN stream a node per sample, EXPRESS_SCAN a legacy
// capsule per 32 samples (start angle of its first sample; angle compensation such that the
// protocol's formula gives back each ray's own angle); STOP ends a scan, RESET reboots it
// (silent for reset_time, then a text banner as the real one prints). While scanning, only STOP,
// RESET and SET_MOTOR_PWM are taken, as on the real device.
// The head turns clockwise, as the real one does, so angles rise with time and a revolution
// begins where they wrap (S set on its first node). The standard mode runs
// rays = 1e6 / (scan_rate * standard_sample_us) samples a turn, the express mode
// 1e6 / (scan_rate * express_sample_us); the lidar model's noise and dropout apply.
// Motor: an A2 spins while its PWM (SET_MOTOR_PWM) is above 0 and is stopped at power-on; an A1
// spins unless DTR is asserted (its USB adapter's MOTOCTL). A pseudo-terminal has no modem
// lines, so the A1's DTR is set from outside (set_dtr: the emulator's "dtr" control command).
// No samples are sent while the motor is stopped or stalled.
//
// Faults: garbage bursts, dropped bytes, a stall (no samples for a while), a health status
// (an error stops the scan and refuses new ones, and is either cleared by RESET or not), and a
// power cycle (what an unplug does to the device).
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/common/time.hpp"
#include "botlab/drivers/rplidar/protocol.hpp"
#include "sim/lib/lidar_model.hpp"
#include "sim/lib/world.hpp"

namespace botlab::sim::rplidar {

namespace proto = botlab::rplidar;

enum class DeviceModel { kA1, kA2 };

struct EmulatorOptions {
  DeviceModel model = DeviceModel::kA1;
  int baud = 115200;                    // > 0: wire time of every byte
  double scan_rate_hz = 10.0;           // (0, 50]: head turns per second
  uint16_t standard_sample_us = 500;    // > 0: one sample in SCAN (the A1 datasheet's 2000 Hz)
  uint16_t express_sample_us = 250;     // > 0: one sample in EXPRESS_SCAN (4000 Hz)
  LidarOptions lidar;                   // noise, ranges, dropout (rays and rate are set per mode)
  uint64_t seed = 1;                    // lidar noise and garbage bytes
  TimestampUs reset_time_us = 300'000;  // >= 0: silence after RESET before the banner
  void check() const;                   // throws std::invalid_argument naming the field (also: a mode's bytes per
                                        // second beyond what the baud rate carries)
};

// A ray as it was sent, for comparing what a driver publishes with what was cast.
struct SentRay {
  bool express = false;
  int64_t revolution = 0;  // the lidar model's scan number
  int index = 0;           // within the revolution
  TimestampUs utime = 0;   // when it was measured (the host clock the emulator runs on)
  double theta_rad = 0.0;  // clockwise
  double range_m = 0.0;    // 0 = no return
  double intensity = 0.0;
};

struct EmulatorStats {
  uint64_t requests = 0;
  uint64_t ignored_requests = 0;  // not taken in the current state
  uint64_t bytes_sent = 0;
  uint64_t nodes_sent = 0;
  uint64_t capsules_sent = 0;
  uint64_t garbage_bytes = 0;
  uint64_t dropped_bytes = 0;
  uint64_t stalled_samples = 0;  // not sent because of a stall or a stopped motor
  uint64_t power_cycles = 0;
  uint64_t resets = 0;
};

class EmulatedRplidar {
 public:
  using PoseAt = std::function<Pose2(TimestampUs utime)>;
  // The world must outlive the device. The device powers on at `now`.
  EmulatedRplidar(EmulatorOptions options, const World& world, PoseAt pose_at, TimestampUs now);

  void receive(const uint8_t* data, size_t len, TimestampUs now);
  // Appends every byte whose transmission completes by `now`.
  void advance(TimestampUs now, std::vector<uint8_t>& out);
  // When advance() has something to do next (the next byte or sample) [us].
  TimestampUs next_event_time() const;

  // Faults and side channels.
  void inject_garbage(size_t bytes, TimestampUs now);
  void drop_next_bytes(size_t bytes) { drop_bytes_left_ += bytes; }
  void stall(TimestampUs now, TimestampUs duration_us) { stalled_until_ = now + duration_us; }
  void set_health(proto::DeviceHealth health, bool cleared_by_reset);
  void set_dtr(bool asserted) { dtr_asserted_ = asserted; }
  void power_cycle(TimestampUs now);

  void set_ray_observer(std::function<void(const SentRay&)> observer) { observer_ = std::move(observer); }
  bool scanning() const { return scan_ != Scan::kNone; }
  bool motor_spinning() const;
  uint16_t motor_pwm() const { return pwm_; }
  const EmulatorStats& stats() const { return stats_; }
  const proto::RequestParserStats& request_stats() const { return requests_.stats(); }
  const EmulatorOptions& options() const { return options_; }
  proto::DeviceInfo device_info() const;
  int rays_per_turn(bool express) const;

 private:
  enum class Scan { kNone, kStandard, kExpress };
  void handle(const proto::Request& request, TimestampUs now);
  void answer(uint8_t type, const uint8_t* data, size_t len, TimestampUs now);
  void queue(std::vector<uint8_t> bytes, TimestampUs ready);
  void start_scan(Scan mode, TimestampUs now);
  void sweep_to(TimestampUs now);
  void emit(bool express, int index, const LidarRay& ray);

  struct Chunk {
    TimestampUs done = 0;  // the last byte has arrived
    std::vector<uint8_t> bytes;
  };

  EmulatorOptions options_;
  const World& world_;
  PoseAt pose_at_;
  TimestampUs origin_;  // lidar model time 0 (power-on)
  LidarModel standard_model_;
  LidarModel express_model_;
  TimestampUs swept_to_;  // model time both models have been swept to
  proto::RequestParser requests_;
  Scan scan_ = Scan::kNone;
  bool first_capsule_ = true;
  std::vector<std::pair<int, LidarRay>> capsule_rays_;
  std::deque<Chunk> line_;
  TimestampUs line_free_ = 0;  // when the line has sent everything queued so far
  TimestampUs rebooting_until_ = 0;
  bool banner_due_ = false;
  TimestampUs stalled_until_ = 0;
  bool dtr_asserted_ = false;
  uint16_t pwm_ = 0;
  proto::DeviceHealth health_;
  bool health_cleared_by_reset_ = true;
  size_t drop_bytes_left_ = 0;
  std::mt19937_64 garbage_rng_;
  std::function<void(const SentRay&)> observer_;
  std::vector<LidarScan> scratch_scans_;
  std::vector<std::pair<int, LidarRay>> scratch_rays_;
  EmulatorStats stats_;
};

}  // namespace botlab::sim::rplidar
