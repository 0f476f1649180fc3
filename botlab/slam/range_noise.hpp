#pragma once
// The lidar's range noise, estimated from the scans themselves (no calibration target, no
// stationary robot needed). A hit ray's endpoint b and two endpoints a and c of the same scan on
// either side of it, on one flat surface, give a sample: the distance from b to the line a-c,
// measured along b's ray (the perpendicular distance divided by the cosine of the incidence
// angle). For independent range errors of std sigma along nearly parallel rays, with b at
// fraction t of the way from a to c, that distance is |e_b - (1 - t) e_a - t e_c|, of std
// sigma * sqrt(1 + (1 - t)^2 + t^2); each sample is divided by that factor, so the samples'
// median is 0.6745 sigma. A flat surface has no curvature term (unlike second differences of the
// ranges), the median ignores the triples that straddle an edge or a corner, and a and c are
// taken at least min_half_chord_m from b so that the line's direction is not noise.
//
// Samples pooled over every scan given (a sensor constant) in a histogram of 0.05 mm bins up to
// 50 mm; the estimate is the pooled median / 0.6745. What it reads on the simulator's lidar and
// on the real logs: botlab/slam/README.md, "The endpoint rule and grid worlds".
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "botlab/slam/scan_projection.hpp"

namespace botlab::slam {

struct RangeNoiseOptions {
  double min_half_chord_m = 0.03;  // a and c: the nearest hit endpoints at least this far from b
  double max_half_chord_m = 0.15;  // ... and at most this far (farther: not one surface)
  int max_index_step = 8;          // ... at most this many rays away in the scan
  double min_cos_incidence = 0.5;  // rays more than 60 degrees off the surface normal skipped
  double max_mid_offset = 0.25;    // b's projection must lie within 0.5 +- this of the chord
  uint64_t min_samples = 30;       // fewer pooled samples: no estimate

  void check() const;  // throws std::invalid_argument
};

class RangeNoiseEstimator {
 public:
  explicit RangeNoiseEstimator(RangeNoiseOptions options = {});

  // Adds the samples of one scan's rays, in scan order (as project_scan returns them: dropped
  // rays leave gaps, which the chord limit catches). Returns the number of samples added.
  uint64_t add(const std::vector<ScanRay>& rays);

  // The range noise standard deviation [m], or nullopt before min_samples samples.
  std::optional<double> sigma_m() const;
  uint64_t samples() const { return samples_; }

 private:
  long partner(const std::vector<ScanRay>& rays, std::size_t i, int step) const;

  static constexpr double kMedianOfHalfNormal = 0.6744897501960817;  // median |N(0, 1)|
  static constexpr double kBinM = 5e-5;
  static constexpr std::size_t kBins = 1000;  // 0 .. 50 mm; larger samples go to the last bin
  RangeNoiseOptions options_;
  std::array<uint64_t, kBins> histogram_{};
  uint64_t samples_ = 0;
};

}  // namespace botlab::slam
