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
  TimestampUs utime = 0;                  // robot clock [us]: the time the scan is stamped with
  std::vector<float> ranges_m;            // [m]; 0 means no return; NaN/inf may occur
  std::vector<float> angles_rad;          // [rad] in the sensor's convention, as given
  std::vector<TimestampUs> ray_times_us;  // robot clock [us], one per ray
  AngleConvention convention = AngleConvention::kClockwise;

  std::size_t num_rays() const { return ranges_m.size(); }
};

// What makes a scan unusable (array lengths differ, no rays), or nullopt when it is usable: so
// `if (scan_problem(scan))` reads "if the scan has a problem".
std::optional<std::string> scan_problem(const LidarScan& scan);

// How per-ray times are assigned. The 2017 BotLab logs stamp rays 1 us apart although a
// revolution takes 1 / scan rate, so motion during a scan is invisible in the logged times;
// kSpreadOverPeriod replaces them with times spread evenly over the scan period. The simulator
// (and a lidar driver that timestamps its rays) writes each ray's real time; kLogged keeps them.
// kAuto (default) decides each scan when it arrives, from what the log has shown so far, and
// never holds a scan back to decide (a scan processed late is a pose published late):
//  - before the arrival rate is known (ScanPeriodEstimator::decided: the first kMinGaps scans)
//    the logged times are kept (kLoggedRateUnknown): a steady sweep period needs kMinGaps gaps,
//    and waiting for them delayed the first poses by up to kMinGaps gaps (13 s on the csail
//    import, scans 3.3 s apart); spreading starts with the first scan after a steady rate is known;
//  - logged times spanning at least kMinLoggedSpanFraction of the lidar's steady sweep period
//    (and at most 1.5 periods) are kept: the sensor timed its rays;
//  - otherwise, when scans arrive at a steady rate (ScanPeriodEstimator) and each covers a full
//    turn (a rotating lidar: the Sweep, the RPLidar), the rays are spread over the scan's own gap
//    to the previous scan when that gap is within half to one and a half steady periods, else
//    over the steady period: never over a longer gap (a dropped scan does not widen the sweep);
//  - a scan covering less than kMinFullTurnRad (a mirror scanner's 180 degrees, as in the Radish
//    logs, whose sweep takes a few milliseconds of each gap) keeps its logged times;
//  - otherwise (scans arrive irregularly, seconds apart: logs that keep only some scans, such as
//    the Radish "corrected" logs) the logged times are kept: the gap to the previous scan says
//    nothing about how long one sweep took.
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
  // kAuto: a scan whose angles span at least this is a full turn of a rotating lidar [rad].
  static constexpr double kMinFullTurnRad = 5.2;  // about 300 degrees
};

// The lidar's sweep period, from the times its scans arrive at: the median of the last `window`
// gaps between consecutive scans, called steady when at least kMinGaps gaps are known and at
// least kSteadyFraction of them lie within kSteadyTolerance of that median (a lidar streaming
// every revolution: the 2017 logs' 5 Hz and 13 Hz, the simulator's 10 Hz). Irregular arrivals
// (a log that kept only some scans) have no steady period, and neither has a rate slower than
// kMaxSweepPeriodUs: no 2-D lidar turns slower than 1 Hz (the Sweep's slowest setting), so scans
// arriving seconds apart, however regularly, are a log's selection of scans, not one sweep each.
class ScanPeriodEstimator {
 public:
  static constexpr std::size_t kMinGaps = 4;
  static constexpr TimestampUs kMaxSweepPeriodUs = 1'000'000;
  static constexpr double kSteadyFraction = 0.75;
  static constexpr double kSteadyTolerance = 0.25;

  explicit ScanPeriodEstimator(std::size_t window = 16);

  // A scan stamped `utime` arrived (times not later than the previous one are ignored).
  void add_scan(TimestampUs utime);
  // True once kMinGaps gaps are known: steady_period_us() has its answer.
  bool decided() const { return gaps_us_.size() >= kMinGaps; }
  std::optional<TimestampUs> steady_period_us() const;
  // The median of the known gaps (botlab/common/statistics.hpp's median_us; 0 before the first
  // gap) [us].
  TimestampUs median_gap_us() const;

 private:
  std::size_t window_;
  std::vector<TimestampUs> gaps_us_;  // the newest `window_` gaps, oldest first
  std::optional<TimestampUs> last_utime_;
};

// What kAuto did with one scan's ray times.
enum class RayTimingChoice {
  kLogged,             // the logged times span a plausible sweep: kept
  kSpread,             // spread over the steady sweep period
  kLoggedIrregular,    // scans arrive irregularly: no sweep period to spread over, logged times kept
  kLoggedPartialTurn,  // the scan covers less than a full turn: not a rotating lidar, logged times kept
  kLoggedRateUnknown,  // the arrival rate is not known yet (the first scans): logged times kept
};
inline constexpr std::size_t kRayTimingChoices = 5;
const char* ray_timing_choice_name(RayTimingChoice choice);
// The angle the scan's rays sweep [rad]: the sum of the steps between consecutive rays, each
// taken the short way round, so a 180-degree scan whose angles are wrapped into [0, 2 pi)
// (1.57 .. 0, 6.28 .. 4.71, as the Radish imports) sweeps pi, not the 2 pi its min and max span.
double swept_angle_rad(const LidarScan& scan);
// "auto", "logged", "spread".
const char* ray_timing_mode_name(RayTimingOptions::Mode mode);

// kAuto's decision for `scan` given the lidar's steady period (nullopt: irregular arrivals) and the
// scan's gap to the previous one (nullopt for the first), and its application: spreads the times
// when it chooses kSpread.
RayTimingChoice apply_auto_ray_timing(LidarScan& scan, const RayTimingOptions& options,
                                      std::optional<TimestampUs> steady_period_us,
                                      std::optional<TimestampUs> gap_us = std::nullopt);
// The same, given what the arrivals have shown (the estimator with this scan added): kLoggedRateUnknown
// while `arrivals` is not decided, apply_auto_ray_timing's choice after. Decides at once: a caller
// never waits for later scans.
RayTimingChoice apply_auto_ray_timing(LidarScan& scan, const RayTimingOptions& options,
                                      const ScanPeriodEstimator& arrivals, std::optional<TimestampUs> gap_us);

// True when the scan's logged ray times span a plausible part of `period_us` (kAuto's test).
bool logged_ray_times_plausible(const LidarScan& scan, TimestampUs period_us);

// Applies `options` to the scan's ray times; `period_us` is the time between consecutive scans
// (ignored for kLogged; a non-positive period leaves the times as logged). Returns true when the
// times were spread, false when they stay as logged.
bool assign_ray_times(LidarScan& scan, const RayTimingOptions& options, TimestampUs period_us);

}  // namespace botlab::slam
