#pragma once
// When was each ground-truth pose measured, on the robot clock? Estimated from the data by
// comparing the truth's heading rate with a motion source already on the robot clock (the
// odometry, whose heading rate is accurate over fractions of a second while its position drifts).
//
// Why (measured on the 2017 logs, see botlab/slam/README.md): TRUE_POSE utimes are the laptop's
// arrival times. OptiTrack frames arrive in bursts every ~0.1 s (stamped ~2 ms apart although
// measured ~10 ms apart), sometimes stall for up to 0.76 s and then catch up (150 samples/s), and
// some frames are lost; the lag behind the robot clock wanders between 0.2 and 1 s within one
// log. Two models, both fitted by least squares on heading rates (rate = heading change over
// rate_window_s, compared on a grid of grid_step_s):
//  - constant lag: the truth measured at robot time t arrives at t + lag; lag by grid search
//    (the cross-correlation of the two heading-rate signals, as a least-squares fit);
//  - re-timing by frame index: the truth is measured at a nearly constant frame rate, so
//    sample k (in arrival order) was measured at m(k), an increasing piecewise-linear function
//    of k with a knot every knot_spacing_samples samples (so lost frames and rate drift are
//    absorbed at that scale). Knots start at the constant-lag times and are refined by
//    coordinate descent (each knot searched within knot_search_s, keeping the sample spacing at
//    least min_period_fraction of the mean), minimising the heading-rate mismatch.
// Neither model moves a pose, only its time, so both apply to every estimate alike.
#include <cstddef>
#include <optional>
#include <vector>

#include "botlab/common/pose2.hpp"

namespace botlab::evaluation {

struct TruthTimingOptions {
  double grid_step_s = 0.01;
  double rate_window_s = 0.2;
  double max_lag_s = 1.5;  // lags searched in [0, max_lag_s]: the truth arrives late
  double lag_step_s = 0.005;
  // A fit needs the motion to turn: sum over the grid of squared motion heading rates
  // [rad^2/s^2] at least this (one 90-degree turn at 1 rad/s gives ~150).
  double min_rate_energy = 50.0;
  int knot_spacing_samples = 100;
  double knot_search_s = 0.3;
  double min_period_fraction = 0.5;
  int passes = 3;

  void check() const;  // throws std::invalid_argument naming the bad value
};

struct LagFit {
  double lag_s = 0.0;                 // truth time - robot time of the same motion
  double rms_rate_error_radps = 0.0;  // heading-rate mismatch at that lag
  std::size_t grid_points = 0;        // grid points compared
};

// The constant lag of `truth` (any clock, sorted by it) behind `motion` (robot clock, sorted;
// repeated utimes are ignored), over the motion's whole span or the robot-clock window
// [from, to]; nullopt when the motion turns too little there (min_rate_energy).
std::optional<LagFit> estimate_truth_lag(const std::vector<StampedPose2>& truth,
                                         const std::vector<StampedPose2>& motion,
                                         const TruthTimingOptions& options = {},
                                         std::optional<TimestampUs> from = std::nullopt,
                                         std::optional<TimestampUs> to = std::nullopt);

struct WindowedLag {
  TimestampUs centre_utime = 0;  // robot clock
  LagFit fit;
};

// estimate_truth_lag over sliding robot-clock windows of window_s every step_s (windows where
// the motion turns too little are left out): shows whether the lag is constant.
std::vector<WindowedLag> windowed_truth_lags(const std::vector<StampedPose2>& truth,
                                             const std::vector<StampedPose2>& motion, double window_s, double step_s,
                                             const TruthTimingOptions& options = {});

struct RetimedTruth {
  std::vector<StampedPose2> poses;            // the truth in arrival order, utime = robot-clock time
  double initial_lag_s = 0.0;                 // the constant lag the knots started from
  double mean_period_s = 0.0;                 // mean retimed spacing of consecutive samples
  double rms_rate_error_radps = 0.0;          // heading-rate mismatch after the fit
  double initial_rms_rate_error_radps = 0.0;  // ... with the constant lag
  std::size_t knots = 0;
};

// The frame-index model above. `truth` in arrival order; nullopt when no lag can be fitted.
std::optional<RetimedTruth> retime_truth(const std::vector<StampedPose2>& truth,
                                         const std::vector<StampedPose2>& motion,
                                         const TruthTimingOptions& options = {});

}  // namespace botlab::evaluation
