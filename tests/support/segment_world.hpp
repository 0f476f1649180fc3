#pragma once
// A world of line segments for synthetic lidar scans in tests: the range along a ray to the
// nearest wall, exact (no grid), so that what a test measures is the code under test.
#include <cmath>
#include <vector>

#include "botlab/common/pose2.hpp"

namespace botlab::test {

struct Segment {
  Point2 a, b;
};

// Distance from `origin` along direction `angle` [rad] to the nearest segment; 0 when the ray
// hits nothing (a lidar's "no return").
inline double cast_ray(const std::vector<Segment>& walls, Point2 origin, double angle) {
  const double dx = std::cos(angle), dy = std::sin(angle);
  double best = 0.0;
  for (const Segment& s : walls) {
    const double ex = s.b.x - s.a.x, ey = s.b.y - s.a.y;
    const double den = dx * ey - dy * ex;
    if (std::abs(den) < 1e-12) continue;
    const double t = ((s.a.x - origin.x) * ey - (s.a.y - origin.y) * ex) / den;
    const double u = ((s.a.x - origin.x) * dy - (s.a.y - origin.y) * dx) / den;
    if (t > 0 && u >= 0 && u <= 1 && (best == 0.0 || t < best)) best = t;
  }
  return best;
}

// The four walls of an axis-aligned box.
inline void add_box(std::vector<Segment>& walls, Point2 lo, Point2 hi) {
  walls.push_back({{lo.x, lo.y}, {hi.x, lo.y}});
  walls.push_back({{hi.x, lo.y}, {hi.x, hi.y}});
  walls.push_back({{hi.x, hi.y}, {lo.x, hi.y}});
  walls.push_back({{lo.x, hi.y}, {lo.x, lo.y}});
}

}  // namespace botlab::test
