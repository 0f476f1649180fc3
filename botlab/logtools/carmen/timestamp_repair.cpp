#include "botlab/logtools/carmen/timestamp_repair.hpp"

#include <algorithm>
#include <cmath>

#include "botlab/common/statistics.hpp"

namespace botlab::carmen {

namespace {

// The earliest time a printed value allows: printf rounds to its last digit, so half a digit
// earlier; a microsecond clock's value itself (half a microsecond is below our resolution).
double earliest(const PrintedTime& t) {
  const double half = 0.5 * t.resolution_s;
  return half >= 1e-6 ? t.value_s - half : t.value_s;
}

double median_step(const std::vector<double>& times) {
  if (times.size() < 2) return 0.0;
  std::vector<double> steps;
  steps.reserve(times.size() - 1);
  for (std::size_t i = 1; i < times.size(); ++i) steps.push_back(times[i] - times[i - 1]);
  return *median(std::move(steps));
}

}  // namespace

TimestampRepair repair_timestamps(const std::vector<TimedReading>& readings) {
  constexpr double kFallbackStepS = 1.0;
  TimestampRepair out;
  const std::size_t count = readings.size();
  std::vector<double> placed;
  placed.reserve(count);
  std::size_t g = 0;
  while (g < count) {
    const double v = readings[g].time.value_s;
    std::size_t e = g + 1;  // one past the group
    for (; e < count && readings[e].time.value_s <= v; ++e) {
      if (readings[e].time.value_s == v) {
        ++out.repeated;
      } else {
        ++out.backwards;
      }
    }
    const std::size_t n = e - g;
    if (n == 1) {
      placed.push_back(v);
      g = e;
      continue;
    }
    ++out.groups;
    const bool has_next = e < count;
    double lo = earliest(readings[g].time);
    const double bound = readings[g].lower_bound_s;
    if (bound > lo && bound < v + 0.5 * readings[g].time.resolution_s) lo = bound;
    double step = 0.0;
    if (!has_next) {
      step = median_step(placed);
      if (!(step > 0.0)) step = kFallbackStepS;
      out.extrapolated_last_group = true;
      out.extrapolation_step_s = step;
    }
    double hi = has_next ? earliest(readings[e].time) : lo + static_cast<double>(n) * step;
    const bool follows = placed.empty() || lo > placed.back();
    if (!follows || !(hi > lo)) {
      lo = v;
      hi = has_next ? readings[e].time.value_s : v + static_cast<double>(n) * step;
    }
    for (std::size_t k = 0; k < n; ++k) {
      placed.push_back(lo + static_cast<double>(k) * (hi - lo) / static_cast<double>(n));
    }
    g = e;
  }

  out.utimes.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    TimestampUs t = seconds_to_us(placed[i]);
    if (!out.utimes.empty() && t <= out.utimes.back()) {
      t = out.utimes.back() + 1;
      ++out.rounding_bumps;
    }
    out.utimes.push_back(t);
    const double printed = readings[i].time.value_s;
    if (std::llabs(t - seconds_to_us(printed)) > 1) ++out.moved;
    out.max_shift_s = std::max(out.max_shift_s, std::fabs(us_to_seconds(t) - printed));
  }
  return out;
}

}  // namespace botlab::carmen
