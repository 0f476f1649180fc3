#include "botlab/planning/path_simplify.hpp"

namespace botlab::planning {

std::vector<Point2> simplify_path(const Clearance& rule, const std::vector<Point2>& chain) {
  if (chain.size() <= 2) return chain;
  std::vector<Point2> out;
  out.push_back(chain.front());
  const std::size_t last = chain.size() - 1;
  std::size_t anchor = 0;
  while (anchor < last) {
    auto visible = [&](std::size_t j) { return rule.segment_is_clear(chain[anchor], chain[j]); };
    // Galloping: `good` is an offset known visible (1 is taken on trust, see the header),
    // `bad` the first offset found blocked, or one past the end.
    std::size_t good = 1;
    std::size_t bad = last - anchor + 1;
    for (std::size_t step = 2;; step *= 2) {
      const std::size_t probe = step < last - anchor ? step : last - anchor;
      if (probe <= good) break;
      if (visible(anchor + probe)) {
        good = probe;
        if (probe == last - anchor) break;
      } else {
        bad = probe;
        break;
      }
    }
    while (bad - good > 1) {
      const std::size_t mid = good + (bad - good) / 2;
      if (visible(anchor + mid)) {
        good = mid;
      } else {
        bad = mid;
      }
    }
    anchor += good;
    out.push_back(chain[anchor]);
  }
  return out;
}

}  // namespace botlab::planning
