#include "sim/rplidar/emulated_rplidar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace botlab::sim::rplidar {
namespace {

constexpr double kDegPerRad = 180.0 / kPi;

void require(bool ok, const char* field, const std::string& what) {
  if (!ok) throw std::invalid_argument(std::string("rplidar emulator options: ") + field + " " + what);
}

int turn_rays(double rate_hz, uint16_t sample_us) {
  return std::max(1, static_cast<int>(std::lround(1e6 / (rate_hz * sample_us))));
}

LidarOptions mode_lidar(const EmulatorOptions& o, bool express) {
  LidarOptions l = o.lidar;
  l.enabled = true;
  l.head_turns_clockwise = true;
  l.scan_rate_hz = o.scan_rate_hz;
  l.rays_per_scan = turn_rays(o.scan_rate_hz, express ? o.express_sample_us : o.standard_sample_us);
  return l;
}

uint16_t angle_q6(double theta_rad) {
  const long q = std::lround(theta_rad * kDegPerRad * 64.0);
  return static_cast<uint16_t>(std::clamp<long>(q, 0, proto::kFullTurnQ6));
}

}  // namespace

void EmulatorOptions::check() const {
  require(baud > 0, "baud", "must be > 0");
  require(std::isfinite(scan_rate_hz) && scan_rate_hz > 0 && scan_rate_hz <= 50, "scan_rate_hz", "must be in (0, 50]");
  require(standard_sample_us > 0, "standard_sample_us", "must be > 0");
  require(express_sample_us > 0, "express_sample_us", "must be > 0");
  require(reset_time_us >= 0, "reset_time_us", "must be >= 0");
  require(lidar.max_range_m <= 16.0, "lidar.max_range_m", "must be <= 16 m (the protocol's 14-bit mm)");
  // A UART byte is 10 bits (8N1): a mode's bytes per second times 10 must fit the baud rate.
  const double standard_bytes_per_s = proto::kNodeBytes * 1e6 / standard_sample_us;
  const double express_bytes_per_s = proto::kCapsuleBytes * 1e6 / (proto::kSamplesPerCapsule * express_sample_us);
  require(10.0 * standard_bytes_per_s <= baud, "standard_sample_us",
          "too short for " + std::to_string(baud) + " baud (" + std::to_string(static_cast<int>(standard_bytes_per_s)) +
              " B/s needed, " + std::to_string(baud / 10) + " B/s carried)");
  require(10.0 * express_bytes_per_s <= baud, "express_sample_us",
          "too short for " + std::to_string(baud) + " baud (" + std::to_string(static_cast<int>(express_bytes_per_s)) +
              " B/s needed, " + std::to_string(baud / 10) + " B/s carried)");
  lidar.check();
}

EmulatedRplidar::EmulatedRplidar(EmulatorOptions options, const World& world, PoseAt pose_at, TimestampUs now)
    : options_((options.check(), std::move(options))),
      world_(world),
      pose_at_(std::move(pose_at)),
      origin_(now),
      standard_model_(mode_lidar(options_, false), world, options_.seed),
      express_model_(mode_lidar(options_, true), world, options_.seed),
      swept_to_(0),
      garbage_rng_(options_.seed * 7919 + 17) {
  power_cycle(now);
  stats_.power_cycles = 0;
}

int EmulatedRplidar::rays_per_turn(bool express) const {
  return (express ? express_model_ : standard_model_).rays_per_scan();
}

proto::DeviceInfo EmulatedRplidar::device_info() const {
  proto::DeviceInfo info;
  const bool a2 = options_.model == DeviceModel::kA2;
  info.model = a2 ? 0x28 : 0x18;
  info.firmware_major = 1;
  info.firmware_minor = a2 ? 27 : 29;
  info.hardware = a2 ? 5 : 7;
  std::mt19937_64 rng(options_.seed);
  for (auto& b : info.serial) b = static_cast<uint8_t>(rng());
  return info;
}

bool EmulatedRplidar::motor_spinning() const { return options_.model == DeviceModel::kA2 ? pwm_ > 0 : !dtr_asserted_; }

void EmulatedRplidar::power_cycle(TimestampUs now) {
  sweep_to(now);
  ++stats_.power_cycles;
  scan_ = Scan::kNone;
  capsule_rays_.clear();
  line_.clear();
  line_free_ = now;
  requests_.clear();
  rebooting_until_ = 0;
  banner_due_ = false;
  pwm_ = 0;
  dtr_asserted_ = false;
  stalled_until_ = 0;
  drop_bytes_left_ = 0;
  if (health_.status == proto::HealthStatus::kError && health_cleared_by_reset_) health_ = {};
}

void EmulatedRplidar::set_health(proto::DeviceHealth health, bool cleared_by_reset) {
  health_ = health;
  health_cleared_by_reset_ = cleared_by_reset;
  if (health.status == proto::HealthStatus::kError) {
    scan_ = Scan::kNone;  // protection stop
    capsule_rays_.clear();
  }
}

void EmulatedRplidar::queue(std::vector<uint8_t> bytes, TimestampUs ready) {
  const double wire_us = 10.0e6 * static_cast<double>(bytes.size()) / options_.baud;
  const TimestampUs start = std::max(ready, line_free_);
  line_free_ = start + static_cast<TimestampUs>(std::llround(wire_us));
  line_.push_back({line_free_, std::move(bytes)});
}

void EmulatedRplidar::answer(uint8_t type, const uint8_t* data, size_t len, TimestampUs now) {
  const auto d = proto::encode_descriptor(*proto::standard_descriptor(type));
  std::vector<uint8_t> bytes(d.begin(), d.end());
  bytes.insert(bytes.end(), data, data + len);
  queue(std::move(bytes), now);
}

void EmulatedRplidar::receive(const uint8_t* data, size_t len, TimestampUs now) {
  sweep_to(now);
  std::vector<proto::Request> requests;
  requests_.feed(data, len, requests);
  for (const auto& r : requests) handle(r, now);
}

void EmulatedRplidar::handle(const proto::Request& r, TimestampUs now) {
  ++stats_.requests;
  namespace cmd = proto::command;
  if (now < rebooting_until_) {
    ++stats_.ignored_requests;
    return;
  }
  if (r.command == cmd::kSetMotorPwm && r.payload.size() == 2) {
    if (options_.model == DeviceModel::kA2) {
      pwm_ = static_cast<uint16_t>(std::min<int>(r.payload[0] | (r.payload[1] << 8), proto::kMaxMotorPwm));
    } else {
      ++stats_.ignored_requests;
    }
    return;
  }
  if (r.command == cmd::kStop) {
    scan_ = Scan::kNone;
    return;
  }
  if (r.command == cmd::kReset) {
    ++stats_.resets;
    scan_ = Scan::kNone;
    line_.clear();
    line_free_ = now;
    rebooting_until_ = now + options_.reset_time_us;
    banner_due_ = true;
    if (options_.model == DeviceModel::kA2) pwm_ = 0;
    if (health_.status == proto::HealthStatus::kError && health_cleared_by_reset_) health_ = {};
    return;
  }
  if (scan_ != Scan::kNone) {  // a scanning device takes only the requests above
    ++stats_.ignored_requests;
    return;
  }
  switch (r.command) {
    case cmd::kGetInfo: {
      const auto b = proto::encode_device_info(device_info());
      answer(proto::data_type::kDeviceInfo, b.data(), b.size(), now);
      return;
    }
    case cmd::kGetHealth: {
      const auto b = proto::encode_health(health_);
      answer(proto::data_type::kHealth, b.data(), b.size(), now);
      return;
    }
    case cmd::kGetSampleRate: {
      const auto b = proto::encode_sample_rate({options_.standard_sample_us, options_.express_sample_us});
      answer(proto::data_type::kSampleRate, b.data(), b.size(), now);
      return;
    }
    case cmd::kGetAccBoardFlag: {
      if (options_.model != DeviceModel::kA2) break;
      const auto b = proto::encode_acc_board_flags({1});
      answer(proto::data_type::kAccBoardFlag, b.data(), b.size(), now);
      return;
    }
    case cmd::kScan:
    case cmd::kForceScan: start_scan(Scan::kStandard, now); return;
    case cmd::kExpressScan: start_scan(Scan::kExpress, now); return;
    default: break;
  }
  ++stats_.ignored_requests;
}

void EmulatedRplidar::start_scan(Scan mode, TimestampUs now) {
  if (health_.status == proto::HealthStatus::kError) {
    ++stats_.ignored_requests;  // protection stop: no scan until RESET
    return;
  }
  const uint8_t type = mode == Scan::kExpress ? proto::data_type::kCapsule : proto::data_type::kMeasurement;
  const auto d = proto::encode_descriptor(*proto::standard_descriptor(type));
  queue(std::vector<uint8_t>(d.begin(), d.end()), now);
  scan_ = mode;
  first_capsule_ = true;
  capsule_rays_.clear();
}

void EmulatedRplidar::inject_garbage(size_t n, TimestampUs now) {
  std::vector<uint8_t> bytes(n);
  for (auto& b : bytes) b = static_cast<uint8_t>(garbage_rng_());
  stats_.garbage_bytes += n;
  queue(std::move(bytes), now);
}

void EmulatedRplidar::emit(bool express, int index, const LidarRay& ray) {
  const TimestampUs utime = origin_ + ray.utime;
  if (!express) {
    proto::MeasurementNode n;
    n.start = index == 0;
    n.quality = static_cast<uint8_t>(std::clamp<long>(std::lround(ray.intensity), 0, 63));
    n.angle_q6 = angle_q6(ray.theta_rad);
    n.distance_q2 = static_cast<uint16_t>(std::clamp<long>(std::lround(ray.range_m * 4000.0), 0, 65535));
    const auto b = proto::encode_node(n);
    queue(std::vector<uint8_t>(b.begin(), b.end()), utime);
    ++stats_.nodes_sent;
  } else {
    const int per_turn = rays_per_turn(true);
    if (!capsule_rays_.empty() && (capsule_rays_.back().first + 1) % per_turn != index) {
      capsule_rays_.clear();  // not consecutive (a stall): the host must start its decoding over
      first_capsule_ = true;
    }
    capsule_rays_.emplace_back(index, ray);
    if (capsule_rays_.size() < static_cast<size_t>(proto::kSamplesPerCapsule)) return;
    proto::Capsule c;
    c.start = first_capsule_;
    first_capsule_ = false;
    c.start_angle_q6 = static_cast<uint16_t>(angle_q6(capsule_rays_.front().second.theta_rad) % proto::kFullTurnQ6);
    // The next capsule's first ray lies on the model's grid of angles.
    const int next_index = (capsule_rays_.back().first + 1) % per_turn;
    const uint16_t next_q6 =
        static_cast<uint16_t>(angle_q6(2.0 * kPi * (next_index + 0.5) / per_turn) % proto::kFullTurnQ6);
    const double step_deg = proto::angle_diff_q6(c.start_angle_q6, next_q6) / 64.0 / proto::kSamplesPerCapsule;
    for (int k = 0; k < proto::kSamplesPerCapsule; ++k) {
      const LidarRay& r = capsule_rays_[static_cast<size_t>(k)].second;
      const double interpolated = c.start_angle_q6 / 64.0 + step_deg * k;
      double residual = interpolated - r.theta_rad * kDegPerRad;
      residual -= 360.0 * std::round(residual / 360.0);
      proto::Cabin& cab = c.cabins[static_cast<size_t>(k / 2)];
      cab.dtheta_q3[static_cast<size_t>(k % 2)] =
          static_cast<int8_t>(std::clamp<long>(std::lround(residual * 8.0), -32, 31));
      cab.distance_mm[static_cast<size_t>(k % 2)] =
          static_cast<uint16_t>(std::clamp<long>(std::lround(r.range_m * 1000.0), 0, 16383));
    }
    const auto b = proto::encode_capsule(c);
    queue(std::vector<uint8_t>(b.begin(), b.end()), utime);
    ++stats_.capsules_sent;
    capsule_rays_.clear();
  }
}

void EmulatedRplidar::sweep_to(TimestampUs now) {
  constexpr TimestampUs kMaxStepUs = 5000;  // poses interpolated over at most 5 ms
  TimestampUs target = now - origin_;
  while (swept_to_ < target) {
    const TimestampUs t0 = swept_to_;
    const TimestampUs t1 = std::min(target, t0 + kMaxStepUs);
    const Pose2 pose0 = pose_at_(origin_ + t0);
    const Pose2 pose1 = pose_at_(origin_ + t1);
    for (bool express : {false, true}) {
      LidarModel& model = express ? express_model_ : standard_model_;
      scratch_rays_.clear();
      scratch_scans_.clear();
      model.sweep(t0, pose0, t1, pose1, scratch_scans_, &scratch_rays_);
      const bool active = scan_ == (express ? Scan::kExpress : Scan::kStandard);
      if (!active) continue;
      for (const auto& [index, ray] : scratch_rays_) {
        const TimestampUs utime = origin_ + ray.utime;
        if (!motor_spinning() || utime < stalled_until_ || utime < rebooting_until_) {
          ++stats_.stalled_samples;
          continue;
        }
        emit(express, index, ray);
        if (observer_) {
          SentRay s;
          s.express = express;
          s.revolution = static_cast<int64_t>(ray.utime * options_.scan_rate_hz / 1e6 + 1e-9);
          s.index = index;
          s.utime = utime;
          s.theta_rad = ray.theta_rad;
          s.range_m = ray.range_m;
          s.intensity = ray.intensity;
          observer_(s);
        }
      }
    }
    swept_to_ = t1;
  }
}

void EmulatedRplidar::advance(TimestampUs now, std::vector<uint8_t>& out) {
  sweep_to(now);
  if (banner_due_ && now >= rebooting_until_) {
    banner_due_ = false;
    const auto info = device_info();
    const std::string banner = "RP LIDAR System.\r\nFirmware Ver " + std::to_string(info.firmware_major) + "." +
                               std::to_string(info.firmware_minor) + " - rc0, HW Ver " + std::to_string(info.hardware) +
                               "\r\nModel: " + std::to_string(info.model) + "\r\n";
    line_free_ = std::max(line_free_, rebooting_until_);
    queue(std::vector<uint8_t>(banner.begin(), banner.end()), rebooting_until_);
  }
  while (!line_.empty() && line_.front().done <= now) {
    for (uint8_t b : line_.front().bytes) {
      if (drop_bytes_left_ > 0) {
        --drop_bytes_left_;
        ++stats_.dropped_bytes;
        continue;
      }
      out.push_back(b);
      ++stats_.bytes_sent;
    }
    line_.pop_front();
  }
}

TimestampUs EmulatedRplidar::next_event_time() const {
  TimestampUs t = std::numeric_limits<TimestampUs>::max();
  if (!line_.empty()) t = line_.front().done;
  if (banner_due_) t = std::min(t, rebooting_until_);
  if (scan_ == Scan::kStandard) t = std::min(t, origin_ + standard_model_.next_ray_time_us());
  if (scan_ == Scan::kExpress) t = std::min(t, origin_ + express_model_.next_ray_time_us());
  return t;
}

}  // namespace botlab::sim::rplidar
