#include "botlab/drivers/rplidar/scan_assembler.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace botlab::rplidar {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

SampleClock::SampleClock(double sample_period_us, TimestampUs window_us)
    : period_us_(sample_period_us), window_us_(window_us) {}

void SampleClock::reset() { window_.clear(); }

void SampleClock::observe(int64_t last_sample, TimestampUs received_us, double wire_us) {
  const double offset = static_cast<double>(received_us) - wire_us - static_cast<double>(last_sample) * period_us_;
  while (!window_.empty() && window_.back().second >= offset) window_.pop_back();
  window_.emplace_back(received_us, offset);
  while (window_.front().first < received_us - window_us_) window_.pop_front();
}

TimestampUs SampleClock::time_of(int64_t index) const {
  if (window_.empty()) return 0;
  return static_cast<TimestampUs>(std::llround(window_.front().second + static_cast<double>(index) * period_us_));
}

void AssemblerOptions::check() const {
  const auto require = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("rplidar assembler options: ") + field + " " + what);
  };
  require(std::isfinite(sample_period_us) && sample_period_us > 0 && sample_period_us < 1e6, "sample_period_us",
          "must be in (0, 1e6)");
  require(baud > 0, "baud", "must be > 0");
  require(clock_window_us > 0, "clock_window_us", "must be > 0");
  require(min_quality >= 0 && min_quality <= 63, "min_quality", "must be in 0..63");
  require(std::isfinite(express_quality), "express_quality", "must be finite");
}

ScanAssembler::ScanAssembler(AssemblerOptions options)
    : options_((options.check(), options)),
      wire_us_per_byte_(10.0e6 / options.baud),
      clock_(options.sample_period_us, options.clock_window_us) {}

void ScanAssembler::restart() {
  drop_current();
  frozen_origins_us_.clear();
  last_ = {};
  step_deg_ = 0.0;
  in_revolution_ = false;
  have_prev_raw_angle_ = false;
  if (pending_capsule_) ++stats_.undecodable_capsules;
  pending_capsule_.reset();
  clock_.reset();
  next_sample_ = 0;
}

void ScanAssembler::note_gap() {
  if (clock_.started()) {
    ++stats_.clock_restarts;
    frozen_origins_us_[epoch_] = clock_.origin_us();
  }
  ++epoch_;
  clock_.reset();
  next_sample_ = 0;
  last_.valid = false;
}

void ScanAssembler::assign_times(Revolution& rev) {
  TimestampUs previous = 0;
  for (size_t i = 0; i < rev.rays.size(); ++i) {
    const int e = current_epochs_[i];
    const auto frozen = frozen_origins_us_.find(e);
    const double origin = frozen != frozen_origins_us_.end() ? frozen->second : clock_.origin_us();
    const int64_t sample = rev.rays[i].utime;
    TimestampUs t = static_cast<TimestampUs>(std::llround(origin + static_cast<double>(sample) * clock_.period_us()));
    if (i > 0 && t <= previous) t = previous + 1;
    rev.rays[i].utime = t;
    previous = t;
  }
  rev.utime = rev.rays.empty() ? 0 : rev.rays.front().utime;
}

void ScanAssembler::add_sample(double angle_deg, float range_m, float intensity, int64_t sample, bool new_revolution,
                               std::vector<Revolution>& done) {
  if (new_revolution) {
    if (in_revolution_ && !current_.rays.empty()) {
      ++stats_.revolutions;
      stats_.rays += current_.rays.size();
      assign_times(current_);
      done.push_back(std::move(current_));
    } else if (!current_.rays.empty()) {
      ++stats_.partial_revolutions;
    }
    current_ = Revolution{};
    current_epochs_.clear();
    // Epochs before the current one are no longer needed.
    frozen_origins_us_.erase(frozen_origins_us_.begin(), frozen_origins_us_.lower_bound(epoch_));
    in_revolution_ = true;
  }
  current_.rays.push_back({angle_deg * kPi / 180.0, range_m, intensity, sample});
  current_epochs_.push_back(epoch_);
}

bool ScanAssembler::bridge_gap(double angle_deg, TimestampUs received_us, int64_t& next_sample) {
  // Read in one go with the packet before the gap (a host that fell behind): the time between
  // them says nothing, and whole turns may be missing.
  if (!last_.valid || step_deg_ <= 0 || received_us <= last_.received_us) return false;
  const double forward = std::fmod(angle_deg - last_.angle_deg + 720.0, 360.0);
  if (forward >= 180.0) return false;
  const int64_t jump = std::max<int64_t>(1, std::llround(forward / step_deg_));
  const double turn_us = 360.0 / step_deg_ * options_.sample_period_us;
  const double unexplained_us =
      static_cast<double>(received_us - last_.received_us) - static_cast<double>(jump) * options_.sample_period_us;
  if (unexplained_us > 0.75 * turn_us) return false;  // whole turns may have been lost
  next_sample = last_.sample + jump;
  ++stats_.gaps_bridged;
  return true;
}

void ScanAssembler::note_progress(double angle_deg, int64_t sample, TimestampUs received_us, bool contiguous,
                                  int samples_between) {
  if (contiguous && last_.valid) {
    const double forward = std::fmod(angle_deg - last_.angle_deg + 720.0, 360.0);
    const double step = forward / samples_between;
    if (forward > 0 && forward < 90.0) step_deg_ = step_deg_ > 0 ? 0.9 * step_deg_ + 0.1 * step : step;
  }
  last_ = {true, angle_deg, sample, received_us};
}

void ScanAssembler::drop_current() {
  if (!current_.rays.empty()) ++stats_.partial_revolutions;
  current_ = Revolution{};
  current_epochs_.clear();
}

void ScanAssembler::add_node(const NodePacket& packet, TimestampUs received_us, std::vector<Revolution>& done) {
  const double angle_deg = packet.node.angle_q6 / 64.0;
  // The start node itself may be among the lost bytes: across a gap, an angle that fell by more
  // than half a turn also begins a revolution.
  const bool wrapped_across_gap = !packet.contiguous && have_prev_raw_angle_ && angle_deg + 180.0 < prev_raw_angle_deg_;
  if (!packet.contiguous) {
    current_.gaps = true;
    if (!bridge_gap(angle_deg, received_us, next_sample_)) note_gap();
  }
  have_prev_raw_angle_ = true;
  prev_raw_angle_deg_ = angle_deg;
  const int64_t index = next_sample_++;
  note_progress(angle_deg, index, received_us, packet.contiguous, 1);
  clock_.observe(index, received_us, wire_us_per_byte_ * kNodeBytes);
  const MeasurementNode& n = packet.node;
  float range_m = static_cast<float>(n.distance_q2 / 4000.0);
  if (n.quality < options_.min_quality && range_m > 0) {
    ++stats_.low_quality_rays;
    range_m = 0.0f;
  }
  add_sample(angle_deg, range_m, static_cast<float>(n.quality), index, n.start || wrapped_across_gap, done);
}

void ScanAssembler::add_capsule(const CapsulePacket& packet, TimestampUs received_us, std::vector<Revolution>& done) {
  const Capsule& c = packet.capsule;
  const double angle_deg = c.start_angle_q6 / 64.0;
  if (!packet.contiguous || c.start) {
    // The capsule in hand cannot be decoded with this one; a restart also ends the revolution
    // and the sample count (the device could not go on: it may have stopped for a while).
    if (pending_capsule_) ++stats_.undecodable_capsules;
    pending_capsule_.reset();
    if (c.start) {
      drop_current();
      in_revolution_ = false;
      have_prev_raw_angle_ = false;  // across a mere gap the angle still shows a wrap
      last_.valid = false;
      note_gap();
    } else {
      current_.gaps = true;
      if (!bridge_gap(angle_deg, received_us, next_sample_)) note_gap();
    }
  }
  const int64_t first = next_sample_;
  next_sample_ += kSamplesPerCapsule;
  note_progress(angle_deg, first, received_us, packet.contiguous && !c.start, kSamplesPerCapsule);
  clock_.observe(first + kSamplesPerCapsule - 1, received_us, wire_us_per_byte_ * kCapsuleBytes);
  if (pending_capsule_) {
    const auto samples = capsule_samples(*pending_capsule_, c.start_angle_q6);
    for (int k = 0; k < kSamplesPerCapsule; ++k) {
      const ExpressSample& s = samples[static_cast<size_t>(k)];
      const bool wrapped = have_prev_raw_angle_ && s.raw_angle_deg < prev_raw_angle_deg_;
      have_prev_raw_angle_ = true;
      prev_raw_angle_deg_ = s.raw_angle_deg;
      const float range_m = static_cast<float>(s.distance_mm / 1000.0);
      add_sample(s.angle_deg, range_m, range_m > 0 ? options_.express_quality : 0.0f, pending_first_sample_ + k,
                 wrapped, done);
    }
  }
  pending_capsule_ = c;
  pending_first_sample_ = first;
}

}  // namespace botlab::rplidar
