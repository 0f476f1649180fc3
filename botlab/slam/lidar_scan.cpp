#include "botlab/slam/lidar_scan.hpp"

#include <algorithm>
#include <cmath>

#include "botlab/common/pose2.hpp"
#include "botlab/common/statistics.hpp"

namespace botlab::slam {

std::optional<std::string> scan_problem(const LidarScan& scan) {
  const std::size_t n = scan.ranges_m.size();
  if (n == 0) return std::string("scan has no rays");
  if (scan.angles_rad.size() != n || scan.ray_times_us.size() != n) {
    return "scan arrays differ in length: " + std::to_string(n) + " ranges, " + std::to_string(scan.angles_rad.size()) +
           " angles, " + std::to_string(scan.ray_times_us.size()) + " times";
  }
  return std::nullopt;
}

bool logged_ray_times_plausible(const LidarScan& scan, TimestampUs period_us) {
  if (scan.ray_times_us.empty() || period_us <= 0) return false;
  const auto [lo, hi] = std::minmax_element(scan.ray_times_us.begin(), scan.ray_times_us.end());
  const double span = static_cast<double>(*hi - *lo), period = static_cast<double>(period_us);
  return span >= RayTimingOptions::kMinLoggedSpanFraction * period && span <= 1.5 * period;
}

ScanPeriodEstimator::ScanPeriodEstimator(std::size_t window) : window_(std::max(window, kMinGaps)) {}

void ScanPeriodEstimator::add_scan(TimestampUs utime) {
  if (last_utime_ && utime <= *last_utime_) return;
  if (last_utime_) {
    gaps_us_.push_back(utime - *last_utime_);
    if (gaps_us_.size() > window_) gaps_us_.erase(gaps_us_.begin());
  }
  last_utime_ = utime;
}

TimestampUs ScanPeriodEstimator::median_gap_us() const { return median_us(gaps_us_).value_or(0); }

std::optional<TimestampUs> ScanPeriodEstimator::steady_period_us() const {
  if (!decided()) return std::nullopt;
  const TimestampUs median = median_gap_us();
  if (median <= 0 || median > kMaxSweepPeriodUs) return std::nullopt;
  std::size_t near = 0;
  for (TimestampUs g : gaps_us_) {
    near += std::abs(static_cast<double>(g - median)) <= kSteadyTolerance * static_cast<double>(median);
  }
  if (static_cast<double>(near) < kSteadyFraction * static_cast<double>(gaps_us_.size())) return std::nullopt;
  return median;
}

const char* ray_timing_choice_name(RayTimingChoice choice) {
  switch (choice) {
    case RayTimingChoice::kLogged: return "logged";
    case RayTimingChoice::kSpread: return "spread";
    case RayTimingChoice::kLoggedIrregular: return "logged-irregular";
    case RayTimingChoice::kLoggedPartialTurn: return "logged-partial-turn";
    case RayTimingChoice::kLoggedRateUnknown: return "logged-rate-unknown";
  }
  return "unknown";
}

const char* ray_timing_mode_name(RayTimingOptions::Mode mode) {
  switch (mode) {
    case RayTimingOptions::Mode::kAuto: return "auto";
    case RayTimingOptions::Mode::kLogged: return "logged";
    case RayTimingOptions::Mode::kSpreadOverPeriod: return "spread";
  }
  return "unknown";
}

double swept_angle_rad(const LidarScan& scan) {
  double swept = 0.0;
  for (std::size_t i = 1; i < scan.angles_rad.size(); ++i) {
    const double step = static_cast<double>(scan.angles_rad[i]) - static_cast<double>(scan.angles_rad[i - 1]);
    swept += std::abs(std::remainder(step, 2.0 * kPi));
  }
  return swept;
}

RayTimingChoice apply_auto_ray_timing(LidarScan& scan, const RayTimingOptions& options,
                                      std::optional<TimestampUs> steady_period_us, std::optional<TimestampUs> gap_us) {
  if (!steady_period_us) return RayTimingChoice::kLoggedIrregular;
  if (logged_ray_times_plausible(scan, *steady_period_us)) return RayTimingChoice::kLogged;
  if (swept_angle_rad(scan) < RayTimingOptions::kMinFullTurnRad) return RayTimingChoice::kLoggedPartialTurn;
  const double period = static_cast<double>(*steady_period_us);
  const TimestampUs sweep_us =
      gap_us && static_cast<double>(*gap_us) >= 0.5 * period && static_cast<double>(*gap_us) <= 1.5 * period
          ? *gap_us
          : *steady_period_us;
  RayTimingOptions spread = options;
  spread.mode = RayTimingOptions::Mode::kSpreadOverPeriod;
  assign_ray_times(scan, spread, sweep_us);
  return RayTimingChoice::kSpread;
}

RayTimingChoice apply_auto_ray_timing(LidarScan& scan, const RayTimingOptions& options,
                                      const ScanPeriodEstimator& arrivals, std::optional<TimestampUs> gap_us) {
  if (!arrivals.decided()) return RayTimingChoice::kLoggedRateUnknown;
  return apply_auto_ray_timing(scan, options, arrivals.steady_period_us(), gap_us);
}

bool assign_ray_times(LidarScan& scan, const RayTimingOptions& options, TimestampUs period_us) {
  if (options.mode == RayTimingOptions::Mode::kLogged || period_us <= 0) return false;
  if (options.mode == RayTimingOptions::Mode::kAuto && logged_ray_times_plausible(scan, period_us)) return false;
  const std::size_t n = scan.ray_times_us.size();
  const TimestampUs first_us =
      (options.utime_marks_scan_end ? scan.utime - period_us : scan.utime) + options.time_offset_us;
  const double step_us = n > 1 ? static_cast<double>(period_us) / static_cast<double>(n - 1) : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t order = options.first_ray_first ? i : n - 1 - i;
    scan.ray_times_us[i] = first_us + static_cast<TimestampUs>(step_us * static_cast<double>(order) + 0.5);
  }
  return true;
}

}  // namespace botlab::slam
