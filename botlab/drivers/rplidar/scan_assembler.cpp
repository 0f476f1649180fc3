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
  const double offset = static_cast<double>(received_us) - wire_us -
                        static_cast<double>(last_sample) * period_us_;
  while (!window_.empty() && window_.back().second >= offset) window_.pop_back();
  window_.emplace_back(received_us, offset);
  while (window_.front().first < received_us - window_us_) window_.pop_front();
}

TimestampUs SampleClock::time_of(int64_t index) const {
  if (window_.empty()) return 0;
  return static_cast<TimestampUs>(
      std::llround(window_.front().second + static_cast<double>(index) * period_us_));
}

void AssemblerOptions::check() const {
  const auto require = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("rplidar assembler options: ") + field + " " + what);
  };
  require(std::isfinite(sample_period_us) && sample_period_us > 0 && sample_period_us < 1e6,
          "sample_period_us", "must be in (0, 1e6)");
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
  if (!current_.rays.empty()) ++stats_.partial_revolutions;
  current_ = Revolution{};
  in_revolution_ = false;
  have_prev_raw_angle_ = false;
  if (pending_capsule_) ++stats_.undecodable_capsules;
  pending_capsule_.reset();
  clock_.reset();
  next_sample_ = 0;
}

void ScanAssembler::note_gap() {
  if (clock_.started()) ++stats_.clock_restarts;
  clock_.reset();
  next_sample_ = 0;
  current_.gaps = true;
}

void ScanAssembler::add_sample(double angle_deg, float range_m, float intensity,
                               TimestampUs utime, bool new_revolution,
                               std::vector<Revolution>& done) {
  if (new_revolution) {
    if (in_revolution_ && !current_.rays.empty()) {
      ++stats_.revolutions;
      stats_.rays += current_.rays.size();
      done.push_back(std::move(current_));
    } else if (!current_.rays.empty()) {
      ++stats_.partial_revolutions;
    }
    current_ = Revolution{};
    in_revolution_ = true;
  }
  if (current_.rays.empty()) current_.utime = utime;
  current_.rays.push_back({angle_deg * kPi / 180.0, range_m, intensity, utime});
  latest_sample_utime_ = utime;
}

void ScanAssembler::add_node(const NodePacket& packet, TimestampUs received_us,
                             std::vector<Revolution>& done) {
  // The start node itself may be among the lost bytes: across a gap, an angle that fell by more
  // than half a turn also begins a revolution.
  const bool wrapped_across_gap =
      !packet.contiguous && have_prev_raw_angle_ && packet.node.angle_q6 / 64.0 + 180.0 < prev_raw_angle_deg_;
  if (!packet.contiguous) note_gap();
  have_prev_raw_angle_ = true;
  prev_raw_angle_deg_ = packet.node.angle_q6 / 64.0;
  const int64_t index = next_sample_++;
  clock_.observe(index, received_us, wire_us_per_byte_ * kNodeBytes);
  const MeasurementNode& n = packet.node;
  float range_m = static_cast<float>(n.distance_q2 / 4000.0);
  if (n.quality < options_.min_quality && range_m > 0) {
    ++stats_.low_quality_rays;
    range_m = 0.0f;
  }
  add_sample(n.angle_q6 / 64.0, range_m, static_cast<float>(n.quality), clock_.time_of(index),
             n.start || wrapped_across_gap, done);
}

void ScanAssembler::add_capsule(const CapsulePacket& packet, TimestampUs received_us,
                                std::vector<Revolution>& done) {
  const Capsule& c = packet.capsule;
  if (!packet.contiguous || c.start) {
    // The capsule in hand cannot be decoded with this one; a restart also ends the revolution.
    if (pending_capsule_) ++stats_.undecodable_capsules;
    pending_capsule_.reset();
    if (!packet.contiguous) note_gap();
    if (c.start && !current_.rays.empty()) {
      ++stats_.partial_revolutions;
      current_ = Revolution{};
    }
    if (c.start) {
      in_revolution_ = false;
      have_prev_raw_angle_ = false;  // across a mere gap the angle still shows a wrap
    }
  }
  const int64_t first = next_sample_;
  next_sample_ += kSamplesPerCapsule;
  clock_.observe(first + kSamplesPerCapsule - 1, received_us, wire_us_per_byte_ * kCapsuleBytes);
  if (pending_capsule_) {
    const auto samples = capsule_samples(*pending_capsule_, c.start_angle_q6);
    for (int k = 0; k < kSamplesPerCapsule; ++k) {
      const ExpressSample& s = samples[static_cast<size_t>(k)];
      const bool wrapped = have_prev_raw_angle_ && s.raw_angle_deg < prev_raw_angle_deg_;
      have_prev_raw_angle_ = true;
      prev_raw_angle_deg_ = s.raw_angle_deg;
      const float range_m = static_cast<float>(s.distance_mm / 1000.0);
      add_sample(s.angle_deg, range_m, range_m > 0 ? options_.express_quality : 0.0f,
                 clock_.time_of(pending_first_sample_ + k), wrapped, done);
    }
  }
  pending_capsule_ = c;
  pending_first_sample_ = first;
}

}  // namespace botlab::rplidar
