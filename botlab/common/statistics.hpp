#pragma once
// Order statistics of samples, one rule everywhere: the percentile by linear interpolation
// between closest ranks (definition 7 of R. J. Hyndman and Y. Fan, "Sample quantiles in
// statistical packages", The American Statistician 50(4), 1996; the default of R and NumPy).
// With the n values sorted, x_0 <= ... <= x_{n-1}, the percentile at fraction f in [0, 1] sits at
// position h = f (n - 1): x_floor(h) + (h - floor(h)) (x_ceil(h) - x_floor(h)). So fraction 0 is
// the minimum, 1 the maximum, and the median (f = 0.5) of an even count is the mean of the two
// middle values. Empty input has no percentile: nullopt (the caller says what to print).
// A NaN value or a fraction outside [0, 1] is a programming error: std::invalid_argument.
// The mean is the sum in the values' order divided by their count; empty input: nullopt.
// nth_smallest is no percentile rule but the order statistic itself, for a caller that wants a
// sample at a rank it chose (the k-th smallest, k from 0); nullopt when k >= the count.
#include <cstddef>
#include <optional>
#include <vector>

#include "botlab/common/time.hpp"

namespace botlab {

std::optional<double> percentile(std::vector<double> values, double fraction);
std::optional<double> median(std::vector<double> values);
std::optional<double> mean(const std::vector<double>& values);
std::optional<double> nth_smallest(std::vector<double> values, std::size_t k);

// The median of microsecond values (clock offsets), rounded to the nearest microsecond (a half
// away from zero).
std::optional<TimestampUs> median_us(const std::vector<TimestampUs>& values);

}  // namespace botlab
