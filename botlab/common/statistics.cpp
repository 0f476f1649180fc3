#include "botlab/common/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace botlab {

std::optional<double> percentile(std::vector<double> values, double fraction) {
  if (!(fraction >= 0.0 && fraction <= 1.0)) {
    throw std::invalid_argument("percentile: fraction " + std::to_string(fraction) + " is not in [0, 1]");
  }
  if (std::any_of(values.begin(), values.end(), [](double v) { return std::isnan(v); })) {
    throw std::invalid_argument("percentile: the values contain NaN");
  }
  if (values.empty()) return std::nullopt;
  const double h = fraction * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(h));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  // Only the two values around h are needed in their sorted places.
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(below), values.end());
  const double lo = values[below];
  if (above == below || h == static_cast<double>(below)) return lo;
  const double hi = *std::min_element(values.begin() + static_cast<std::ptrdiff_t>(above), values.end());
  return lo + (h - static_cast<double>(below)) * (hi - lo);
}

std::optional<double> median(std::vector<double> values) { return percentile(std::move(values), 0.5); }

std::optional<double> mean(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

std::optional<double> nth_smallest(std::vector<double> values, std::size_t k) {
  if (std::any_of(values.begin(), values.end(), [](double v) { return std::isnan(v); })) {
    throw std::invalid_argument("nth_smallest: the values contain NaN");
  }
  if (k >= values.size()) return std::nullopt;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

std::optional<TimestampUs> median_us(const std::vector<TimestampUs>& values) {
  const std::optional<double> m = median(std::vector<double>(values.begin(), values.end()));
  if (!m) return std::nullopt;
  return static_cast<TimestampUs>(std::llround(*m));
}

}  // namespace botlab
