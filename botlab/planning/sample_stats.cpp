#include "botlab/planning/sample_stats.hpp"

#include <algorithm>
#include <cmath>

#include "botlab/common/statistics.hpp"

namespace botlab::planning {

SampleStats summarize(std::vector<double> samples) {
  SampleStats s;
  s.count = samples.size();
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());  // the mean sums in sorted order
  s.min = samples.front();
  s.max = samples.back();
  s.median = *median(samples);
  s.mean = *mean(samples);
  double squares = 0.0;
  for (double v : samples) squares += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(squares / static_cast<double>(samples.size()));
  return s;
}

}  // namespace botlab::planning
