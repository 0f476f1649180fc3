#pragma once
// Path simplification by line-of-sight shortcutting ("string pulling"): the planner's cell path
// becomes the few waypoints a rotate-translate-rotate controller wants, without giving up
// clearance: every segment of the result is certified by Clearance::segment_is_clear.
#include <cstddef>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/planning/clearance.hpp"

namespace botlab::planning {

// Returns a subsequence of `chain` with the same first and last points in which every segment
// is clear by `rule`. Precondition for a useful result: the
// consecutive segments of `chain` are clear; if one is not, its endpoints are both kept, so the
// result is never less clear than the input.
//
// From each kept point the next kept point is found by galloping: test the segments to the
// points 1, 2, 4, 8, ... ahead until one is blocked (or the end is clear), then bisect between
// the last clear and the first blocked offset. That is O(log n) segment tests per kept point;
// because line of sight along a path is not monotone, the point kept is far but not always the
// farthest visible one. Deterministic.
std::vector<Point2> simplify_path(const Clearance& rule, const std::vector<Point2>& chain);

// The same galloping over the indices of a chain of n points under any visibility test:
// visible(i, j) says whether the segment from point i to point j (i < j) may replace the points
// between them. Returns the indices kept, 0 and n - 1 among them (n >= 1); j = i + 1 is taken on
// trust, as above.
template <class Visible>
std::vector<std::size_t> simplify_indices(std::size_t n, Visible&& visible) {
  std::vector<std::size_t> out;
  if (n == 0) return out;
  out.push_back(0);
  const std::size_t last = n - 1;
  std::size_t anchor = 0;
  while (anchor < last) {
    // `good` is an offset known visible, `bad` the first offset found blocked, or one past the end.
    std::size_t good = 1;
    std::size_t bad = last - anchor + 1;
    for (std::size_t step = 2;; step *= 2) {
      const std::size_t probe = step < last - anchor ? step : last - anchor;
      if (probe <= good) break;
      if (visible(anchor, anchor + probe)) {
        good = probe;
        if (probe == last - anchor) break;
      } else {
        bad = probe;
        break;
      }
    }
    while (bad - good > 1) {
      const std::size_t mid = good + (bad - good) / 2;
      if (visible(anchor, anchor + mid)) {
        good = mid;
      } else {
        bad = mid;
      }
    }
    anchor += good;
    out.push_back(anchor);
  }
  return out;
}

}  // namespace botlab::planning
