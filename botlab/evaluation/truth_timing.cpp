#include "botlab/evaluation/truth_timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace botlab::evaluation {

void TruthTimingOptions::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("truth timing: ") + what);
  };
  require(grid_step_s > 0.0 && std::isfinite(grid_step_s), "grid_step_s must be positive");
  require(rate_window_s > 0.0 && std::isfinite(rate_window_s), "rate_window_s must be positive");
  require(max_lag_s >= 0.0 && std::isfinite(max_lag_s), "max_lag_s must be >= 0");
  require(lag_step_s > 0.0 && std::isfinite(lag_step_s), "lag_step_s must be positive");
  require(min_rate_energy >= 0.0 && std::isfinite(min_rate_energy), "min_rate_energy must be >= 0");
  require(knot_spacing_samples >= 2, "knot_spacing_samples must be >= 2");
  require(knot_search_s >= 0.0 && std::isfinite(knot_search_s), "knot_search_s must be >= 0");
  require(min_period_fraction > 0.0 && min_period_fraction <= 1.0, "min_period_fraction must be in (0, 1]");
  require(passes >= 0, "passes must be >= 0");
}

namespace {

// Unwrapped heading as a piecewise-linear function of time [s from a reference time].
class HeadingTrack {
 public:
  // Samples at times_s (non-decreasing); headings are unwrapped along the sequence.
  HeadingTrack(std::vector<double> times_s, const std::vector<StampedPose2>& poses) : t_s_(std::move(times_s)) {
    heading_.reserve(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      heading_.push_back(i == 0 ? poses[0].pose.theta
                                : heading_.back() + angle_diff(poses[i].pose.theta, poses[i - 1].pose.theta));
    }
  }

  std::vector<double>& times() { return t_s_; }

  // Where the last lookups were: the first sample after each of the window's two ends. Calls at
  // increasing times (a sweep over a grid) then step a sample or two instead of searching.
  struct Cursor {
    std::size_t after_a = 0, after_b = 0;
  };

  // Heading rate [rad/s] over [t - w/2, t + w/2]; nullopt unless the track covers it. The same
  // value with or without a cursor.
  std::optional<double> rate(double t, double window_s, Cursor* cursor = nullptr) const {
    const double a = t - 0.5 * window_s, b = t + 0.5 * window_s;
    if (t_s_.size() < 2 || a < t_s_.front() || b > t_s_.back()) return std::nullopt;
    Cursor none;
    Cursor& c = cursor ? *cursor : none;
    return (at(b, c.after_b) - at(a, c.after_a)) / window_s;
  }

 private:
  // The first sample after t (std::upper_bound), found from the one after the previous lookup.
  std::size_t first_after(double t, std::size_t hint) const {
    constexpr std::size_t kWalk = 8;  // steps walked before falling back to a binary search
    const auto begin = t_s_.begin();
    if (hint > t_s_.size() || (hint > 0 && t_s_[hint - 1] > t)) hint = 0;  // behind: search all
    for (std::size_t k = 0; k < kWalk; ++k, ++hint) {
      if (hint == t_s_.size() || t_s_[hint] > t) return hint;
    }
    return static_cast<std::size_t>(std::upper_bound(begin + static_cast<std::ptrdiff_t>(hint), t_s_.end(), t) - begin);
  }

  double at(double t, std::size_t& hint) const {
    const std::size_t i = hint = first_after(t, hint);
    if (i == t_s_.size()) return heading_.back();
    if (i == 0) return heading_.front();
    const double span = t_s_[i] - t_s_[i - 1];
    const double f = span > 0.0 ? (t - t_s_[i - 1]) / span : 1.0;
    return heading_[i - 1] + f * (heading_[i] - heading_[i - 1]);
  }

  std::vector<double> t_s_;
  std::vector<double> heading_;
};

double seconds_since(TimestampUs t, TimestampUs reference) { return us_to_seconds(t - reference); }

// The motion with repeated utimes dropped (the 2017 logs send each odometry message twice).
std::vector<StampedPose2> strictly_increasing(const std::vector<StampedPose2>& poses) {
  std::vector<StampedPose2> out;
  for (const StampedPose2& p : poses) {
    if (out.empty() || p.utime > out.back().utime) out.push_back(p);
  }
  return out;
}

HeadingTrack track_on_own_clock(const std::vector<StampedPose2>& poses, TimestampUs reference) {
  std::vector<double> t;
  t.reserve(poses.size());
  for (const StampedPose2& p : poses) t.push_back(seconds_since(p.utime, reference));
  return HeadingTrack(std::move(t), poses);
}

struct GridPoint {
  double t_s;
  double rate_radps;
};

// The motion's heading rate on the grid, inside [from_s, to_s].
std::vector<GridPoint> motion_grid(const HeadingTrack& motion, double span_s, double from_s, double to_s,
                                   const TruthTimingOptions& o) {
  std::vector<GridPoint> grid;
  for (double t = std::max(0.0, from_s); t <= std::min(span_s, to_s); t += o.grid_step_s) {
    if (const auto r = motion.rate(t, o.rate_window_s)) grid.push_back({t, *r});
  }
  return grid;
}

double energy(const std::vector<GridPoint>& grid) {
  double e = 0.0;
  for (const GridPoint& g : grid) e += g.rate_radps * g.rate_radps;
  return e;
}

// Mean squared heading-rate mismatch of the truth (its times shifted by -lag_s) over the grid
// points in [from_s, to_s]; infinite when the truth covers less than 80 % of them.
double mismatch(const HeadingTrack& truth, const std::vector<GridPoint>& grid, double lag_s, double from_s, double to_s,
                const TruthTimingOptions& o, std::size_t* used = nullptr) {
  const auto first =
      std::lower_bound(grid.begin(), grid.end(), from_s, [](const GridPoint& g, double v) { return g.t_s < v; });
  double sum = 0.0;
  std::size_t n = 0, total = 0;
  HeadingTrack::Cursor cursor;
  for (auto g = first; g != grid.end() && g->t_s <= to_s; ++g) {
    ++total;
    if (const auto r = truth.rate(g->t_s + lag_s, o.rate_window_s, &cursor)) {
      sum += (*r - g->rate_radps) * (*r - g->rate_radps);
      ++n;
    }
  }
  if (used) *used = n;
  if (total == 0 || 5 * n < 4 * total) return std::numeric_limits<double>::infinity();
  return sum / static_cast<double>(n);
}

// The minimum of cost(v) over v in [lo, hi] on a grid of `step`: first every kCoarse-th grid
// value, then the grid values within one coarse step of the best (the costs are heading-rate
// mismatches smoothed over rate_window_s, so they vary little over a coarse step of 20 ms).
template <class Cost>
std::pair<double, double> grid_minimum(double lo, double hi, double step, Cost cost) {
  constexpr int kCoarse = 4;
  const int n = static_cast<int>(std::floor((hi - lo) / step + 1e-9));
  int best_i = 0;
  double best = std::numeric_limits<double>::infinity();
  auto visit = [&](int i) {
    const double c = cost(lo + i * step);
    if (c < best) {
      best = c;
      best_i = i;
    }
  };
  for (int i = 0; i <= n; i += kCoarse) visit(i);
  const int centre = best_i;
  for (int i = std::max(0, centre - kCoarse + 1); i <= std::min(n, centre + kCoarse - 1); ++i) {
    if (i != centre) visit(i);
  }
  return {lo + best_i * step, best};
}

}  // namespace

std::optional<LagFit> estimate_truth_lag(const std::vector<StampedPose2>& truth,
                                         const std::vector<StampedPose2>& motion_in, const TruthTimingOptions& o,
                                         std::optional<TimestampUs> from, std::optional<TimestampUs> to) {
  o.check();
  const std::vector<StampedPose2> motion = strictly_increasing(motion_in);
  if (truth.size() < 2 || motion.size() < 2) return std::nullopt;
  const TimestampUs reference = motion.front().utime;
  const HeadingTrack motion_track = track_on_own_clock(motion, reference);
  const HeadingTrack truth_track = track_on_own_clock(truth, reference);
  const double span_s = seconds_since(motion.back().utime, reference);
  const double from_s = from ? seconds_since(*from, reference) : 0.0;
  const double to_s = to ? seconds_since(*to, reference) : span_s;
  const std::vector<GridPoint> grid = motion_grid(motion_track, span_s, from_s, to_s, o);
  if (grid.empty() || energy(grid) < o.min_rate_energy) return std::nullopt;
  const auto [lag, cost] = grid_minimum(0.0, o.max_lag_s, o.lag_step_s,
                                        [&](double v) { return mismatch(truth_track, grid, v, from_s, to_s, o); });
  if (!std::isfinite(cost)) return std::nullopt;
  std::size_t used = 0;
  mismatch(truth_track, grid, lag, from_s, to_s, o, &used);
  return LagFit{lag, std::sqrt(cost), used};
}

std::vector<WindowedLag> windowed_truth_lags(const std::vector<StampedPose2>& truth,
                                             const std::vector<StampedPose2>& motion, double window_s, double step_s,
                                             const TruthTimingOptions& o) {
  if (!(window_s > 0.0) || !(step_s > 0.0))
    throw std::invalid_argument("truth timing: window and step must be positive");
  std::vector<WindowedLag> out;
  if (motion.size() < 2) return out;
  const TimestampUs half = seconds_to_us(0.5 * window_s);
  for (TimestampUs c = motion.front().utime + half; c + half <= motion.back().utime; c += seconds_to_us(step_s)) {
    if (const auto fit = estimate_truth_lag(truth, motion, o, c - half, c + half)) out.push_back({c, *fit});
  }
  return out;
}

std::optional<RetimedTruth> retime_truth(const std::vector<StampedPose2>& truth,
                                         const std::vector<StampedPose2>& motion_in, const TruthTimingOptions& o) {
  const std::optional<LagFit> lag = estimate_truth_lag(truth, motion_in, o);
  if (!lag) return std::nullopt;
  const std::vector<StampedPose2> motion = strictly_increasing(motion_in);
  const TimestampUs reference = motion.front().utime;
  const HeadingTrack motion_track = track_on_own_clock(motion, reference);
  const double span_s = seconds_since(motion.back().utime, reference);
  const std::vector<GridPoint> grid =
      motion_grid(motion_track, span_s, 0.0, std::numeric_limits<double>::infinity(), o);

  const std::size_t n = truth.size();
  const double first_s = seconds_since(truth.front().utime, reference);
  const double mean_period_s = (seconds_since(truth.back().utime, reference) - first_s) / static_cast<double>(n - 1);
  // Knots at every knot_spacing_samples-th sample and at the last; they start at the arrival
  // times moved by the constant lag, kept increasing by the minimum spacing.
  std::vector<std::size_t> knot_index;
  for (std::size_t k = 0; k < n; k += static_cast<std::size_t>(o.knot_spacing_samples)) knot_index.push_back(k);
  if (knot_index.back() != n - 1) knot_index.push_back(n - 1);
  const double min_period_s = o.min_period_fraction * mean_period_s;
  auto min_gap = [&](std::size_t j) {  // least spacing of knots j - 1 and j
    return min_period_s * static_cast<double>(knot_index[j] - knot_index[j - 1]);
  };
  std::vector<double> knot_s(knot_index.size());
  for (std::size_t j = 0; j < knot_index.size(); ++j) {
    knot_s[j] = seconds_since(truth[knot_index[j]].utime, reference) - lag->lag_s;
    if (j > 0) knot_s[j] = std::max(knot_s[j], knot_s[j - 1] + min_gap(j));
  }
  HeadingTrack track(std::vector<double>(n), truth);
  std::vector<double>& times = track.times();
  auto place = [&](std::size_t j0, std::size_t j1) {  // sample times between knots j0 and j1
    for (std::size_t j = j0; j < j1; ++j) {
      const double span = static_cast<double>(knot_index[j + 1] - knot_index[j]);
      for (std::size_t k = knot_index[j]; k <= knot_index[j + 1]; ++k) {
        const double f = static_cast<double>(k - knot_index[j]) / span;
        times[k] = knot_s[j] + f * (knot_s[j + 1] - knot_s[j]);
      }
    }
  };
  const std::size_t last = knot_index.size() - 1;
  place(0, last);
  constexpr double kAll = std::numeric_limits<double>::infinity();
  RetimedTruth out;
  out.initial_lag_s = lag->lag_s;
  out.initial_rms_rate_error_radps = std::sqrt(mismatch(track, grid, 0.0, -kAll, kAll, o));
  for (int pass = 0; pass < o.passes; ++pass) {
    for (std::size_t j = 0; j <= last; ++j) {
      const std::size_t j0 = j == 0 ? 0 : j - 1, j1 = j == last ? last : j + 1;
      const double lo =
          j == 0 ? knot_s[j] - o.knot_search_s : std::max(knot_s[j] - o.knot_search_s, knot_s[j - 1] + min_gap(j));
      const double hi = j == last ? knot_s[j] + o.knot_search_s
                                  : std::min(knot_s[j] + o.knot_search_s, knot_s[j + 1] - min_gap(j + 1));
      // The grid points whose comparison this knot can change: the span of its segments.
      const double from_s = knot_s[j0] - (j == 0 ? o.knot_search_s : 0.0);
      const double to_s = knot_s[j1] + (j == last ? o.knot_search_s : 0.0);
      const double current_s = knot_s[j];
      const double current_cost = mismatch(track, grid, 0.0, from_s, to_s, o);
      const auto [best_s, best_cost] = grid_minimum(lo, hi, o.lag_step_s, [&](double v) {
        knot_s[j] = v;
        place(j0, j1);
        return mismatch(track, grid, 0.0, from_s, to_s, o);
      });
      knot_s[j] = best_cost < current_cost ? best_s : current_s;
      place(j0, j1);
    }
  }
  out.rms_rate_error_radps = std::sqrt(mismatch(track, grid, 0.0, -kAll, kAll, o));
  out.mean_period_s = (times.back() - times.front()) / static_cast<double>(n - 1);
  out.knots = knot_index.size();
  out.poses.reserve(n);
  for (std::size_t k = 0; k < n; ++k) out.poses.push_back({reference + seconds_to_us(times[k]), truth[k].pose});
  return out;
}

}  // namespace botlab::evaluation
