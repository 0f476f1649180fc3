#include "botlab/slam/range_noise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace botlab::slam {

void RangeNoiseOptions::check() const {
  if (!(min_half_chord_m > 0.0 && max_half_chord_m > min_half_chord_m) || max_index_step < 1 ||
      !(min_cos_incidence > 0.0 && min_cos_incidence <= 1.0) || !(max_mid_offset > 0.0 && max_mid_offset <= 0.5) ||
      min_samples == 0) {
    throw std::invalid_argument(
        "range noise: need 0 < min_half_chord_m < max_half_chord_m, max_index_step >= 1, min_cos_incidence in (0, 1], "
        "max_mid_offset in (0, 0.5], min_samples > 0");
  }
}

RangeNoiseEstimator::RangeNoiseEstimator(RangeNoiseOptions options) : options_(options) { options_.check(); }

namespace {

double distance(Point2 p, Point2 q) { return std::hypot(p.x - q.x, p.y - q.y); }

}  // namespace

// The index of the partner of ray i in direction `step` (-1 or +1): the nearest hit ray at least
// min_half_chord_m from i's endpoint, through hit rays only; -1 when there is none.
long RangeNoiseEstimator::partner(const std::vector<ScanRay>& rays, std::size_t i, int step) const {
  const Point2 b = rays[i].end;
  for (int k = 1; k <= options_.max_index_step; ++k) {
    const long j = static_cast<long>(i) + step * k;
    if (j < 0 || j >= static_cast<long>(rays.size()) || !rays[static_cast<std::size_t>(j)].hit) return -1;
    const double d = distance(rays[static_cast<std::size_t>(j)].end, b);
    if (d > options_.max_half_chord_m) return -1;
    if (d >= options_.min_half_chord_m) return j;
  }
  return -1;
}

uint64_t RangeNoiseEstimator::add(const std::vector<ScanRay>& rays) {
  uint64_t added = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (!rays[i].hit) continue;
    const long ia = partner(rays, i, -1), ic = partner(rays, i, +1);
    if (ia < 0 || ic < 0) continue;
    const ScanRay& b = rays[i];
    const Point2 a = rays[static_cast<std::size_t>(ia)].end, c = rays[static_cast<std::size_t>(ic)].end;
    const double chord_x = c.x - a.x, chord_y = c.y - a.y;
    const double chord = std::hypot(chord_x, chord_y);
    if (!(chord > 0.0)) continue;
    const double ux = chord_x / chord, uy = chord_y / chord;
    const double bx = b.end.x - a.x, by = b.end.y - a.y;
    const double t = (bx * ux + by * uy) / chord;  // b's projection, 0 at a, 1 at c
    if (std::abs(t - 0.5) > options_.max_mid_offset) continue;
    const double ray_x = b.end.x - b.origin.x, ray_y = b.end.y - b.origin.y;
    const double ray = std::hypot(ray_x, ray_y);
    if (!(ray > 0.0)) continue;
    // |sin| of the angle between the ray and the surface = |cos| of the incidence angle.
    const double cos_incidence = std::abs(ux * ray_y - uy * ray_x) / ray;
    if (cos_incidence < options_.min_cos_incidence) continue;
    const double off_line_m = std::abs(ux * by - uy * bx);  // perpendicular distance of b from a-c
    const double spread = std::sqrt(1.0 + (1.0 - t) * (1.0 - t) + t * t);
    const double sample_m = off_line_m / (cos_incidence * spread);
    const auto bin = static_cast<std::size_t>(std::min(sample_m / kBinM, static_cast<double>(kBins - 1)));
    ++histogram_[bin];
    ++added;
  }
  samples_ += added;
  return added;
}

std::optional<double> RangeNoiseEstimator::sigma_m() const {
  if (samples_ < options_.min_samples) return std::nullopt;
  // The median sample: the bin where the cumulative count reaches half, interpolated within it.
  const double half = 0.5 * static_cast<double>(samples_);
  double below = 0.0;
  for (std::size_t k = 0; k < kBins; ++k) {
    const double here = static_cast<double>(histogram_[k]);
    if (below + here >= half) {
      const double median_m = (static_cast<double>(k) + (half - below) / here) * kBinM;
      return median_m / kMedianOfHalfNormal;
    }
    below += here;
  }
  return static_cast<double>(kBins) * kBinM / kMedianOfHalfNormal;
}

}  // namespace botlab::slam
