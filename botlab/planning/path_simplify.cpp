#include "botlab/planning/path_simplify.hpp"

namespace botlab::planning {

std::vector<Point2> simplify_path(const Clearance& rule, const std::vector<Point2>& chain) {
  if (chain.size() <= 2) return chain;
  std::vector<Point2> out;
  for (const std::size_t i : simplify_indices(
           chain.size(), [&](std::size_t a, std::size_t b) { return rule.segment_is_clear(chain[a], chain[b]); })) {
    out.push_back(chain[i]);
  }
  return out;
}

}  // namespace botlab::planning
