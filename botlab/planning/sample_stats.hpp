#pragma once
// Summary statistics of a sample (planning times in astar_test): the columns BotLab's harness
// prints, min / mean / max / median / std. std is the population standard deviation (divides by
// n, as the boost accumulator BotLab used); median and mean are botlab/common/statistics.hpp's
// (the median of an even count is the mean of the two middle values).
#include <cstddef>
#include <vector>

namespace botlab::planning {

struct SampleStats {
  std::size_t count = 0;
  double min = 0.0;  // all zero when count == 0
  double mean = 0.0;
  double max = 0.0;
  double median = 0.0;
  double stddev = 0.0;
};

SampleStats summarize(std::vector<double> samples);

}  // namespace botlab::planning
