#pragma once
// One lidar revolution as the algorithms see it: ranges, the sensor's own angles and per-ray
// times, with the sensor's angle convention explicit. No messaging types here; the node layer
// converts lidar_t into a LidarScan.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/time.hpp"

namespace botlab::slam {

// Which way the sensor's angles turn. BotLab's lidars (Sweep, RPLidar) report angles measured
// clockwise seen from above, so a ray at sensor angle a points at robot-frame angle -a; a
// counter-clockwise sensor's ray points at +a.
enum class AngleConvention { kClockwise, kCounterClockwise };

// Robot-frame angle [rad, counter-clockwise from the robot's +x] of a ray at sensor angle
// `sensor_angle_rad`.
inline double robot_frame_angle(AngleConvention convention, double sensor_angle_rad) {
  return convention == AngleConvention::kClockwise ? -sensor_angle_rad : sensor_angle_rad;
}

struct LidarScan {
  TimestampUs utime = 0;                 // robot clock [us]: the time the scan is stamped with
  std::vector<float> ranges_m;           // [m]; 0 means no return; NaN/inf may occur
  std::vector<float> angles_rad;         // [rad] in the sensor's convention, as given
  std::vector<TimestampUs> ray_times_us; // robot clock [us], one per ray
  AngleConvention convention = AngleConvention::kClockwise;

  std::size_t num_rays() const { return ranges_m.size(); }
};

// Why a scan cannot be used (array lengths differ, no rays), or nullopt when it can.
std::optional<std::string> check_scan(const LidarScan& scan);

// How per-ray times are assigned. The 2017 BotLab logs stamp rays 1 us apart although a
// revolution takes 1 / scan rate, so motion during a scan is invisible in the logged times;
// kSpreadOverPeriod replaces them with times spread evenly over the scan period. The simulator
// (and a lidar driver that timestamps its rays) writes each ray's real time; kLogged keeps them.
// kAuto (default) keeps the logged times of a scan whose rays span at least
// kMinLoggedSpanFraction of the scan period (and at most 1.5 periods: anything longer is not
// one revolution), and spreads the others, scan by scan.
struct RayTimingOptions {
  enum class Mode { kAuto, kLogged, kSpreadOverPeriod };
  Mode mode = Mode::kAuto;
  // Spread timing: true when the scan's utime marks the end of the revolution (rays span
  // [utime - period, utime]), false when it marks the start (rays span [utime, utime + period]).
  bool utime_marks_scan_end = true;
  // Spread timing: true when the first array element was measured first.
  bool first_ray_first = true;
  // Spread timing: added to every ray time [us].
  TimestampUs time_offset_us = 0;
  // kAuto: the least plausible span of logged ray times, as a fraction of the scan period (the
  // 2017 logs: 208 us of a 200 ms period, 0.001; the simulator: 99.7 of 100 ms). A constant, so
  // that positional initialisers of this struct stay valid.
  static constexpr double kMinLoggedSpanFraction = 0.25;
};

// True when the scan's logged ray times span a plausible part of `period_us` (kAuto's test).
bool logged_ray_times_plausible(const LidarScan& scan, TimestampUs period_us);

// Applies `options` to the scan's ray times; `period_us` is the time between consecutive scans
// (ignored for kLogged; a non-positive period leaves the times as logged). Returns true when the
// times were spread, false when they stay as logged.
bool assign_ray_times(LidarScan& scan, const RayTimingOptions& options, TimestampUs period_us);

}  // namespace botlab::slam
