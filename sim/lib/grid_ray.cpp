#include "sim/lib/grid_ray.hpp"

#include <cmath>
#include <limits>

namespace botlab::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Per-axis traversal state: the next cell boundary crossing along the ray, in metres of ray
// length, and the ray length between successive crossings.
struct Axis {
  int step = 0;           // +1, -1, or 0 for a ray parallel to the other axis
  double t_next = kInf;   // ray length at which the ray crosses the next boundary [m]
  double t_delta = kInf;  // ray length between two boundaries [m]
};

Axis make_axis(double start_cells, int cell, double direction, double meters_per_cell) {
  Axis a;
  if (direction > 0.0) {
    a.step = 1;
    a.t_delta = meters_per_cell / direction;
    a.t_next = (cell + 1 - start_cells) * a.t_delta;
  } else if (direction < 0.0) {
    a.step = -1;
    a.t_delta = -meters_per_cell / direction;
    a.t_next = (start_cells - cell) * a.t_delta;
  }
  return a;
}

// True when the ray, now in column (or row) `cell` moving by `step`, can never enter the grid's
// range [0, size) again.
bool leaving(int cell, int step, int size) { return (cell < 0 && step <= 0) || (cell >= size && step >= 0); }

}  // namespace

RayHit cast_ray(const World& world, Point2 start, double angle_rad, double max_range_m) {
  RayHit result;
  result.range_m = max_range_m;
  const double m = world.meters_per_cell();
  const double gx = (start.x - world.origin().x) / m;  // start in cell units
  const double gy = (start.y - world.origin().y) / m;
  int x = static_cast<int>(std::floor(gx));
  int y = static_cast<int>(std::floor(gy));
  if (world.is_wall(x, y)) {
    result.hit = true;
    result.range_m = 0.0;
    result.cell = {x, y};
    return result;
  }
  Axis ax = make_axis(gx, x, std::cos(angle_rad), m);
  Axis ay = make_axis(gy, y, std::sin(angle_rad), m);
  for (;;) {
    if (leaving(x, ax.step, world.width()) || leaving(y, ay.step, world.height())) return result;
    double t = 0.0;
    if (ax.t_next <= ay.t_next) {
      t = ax.t_next;
      x += ax.step;
      ax.t_next += ax.t_delta;
    } else {
      t = ay.t_next;
      y += ay.step;
      ay.t_next += ay.t_delta;
    }
    if (t > max_range_m) return result;
    if (world.is_wall(x, y)) {
      result.hit = true;
      result.range_m = t;
      result.cell = {x, y};
      return result;
    }
  }
}

}  // namespace botlab::sim
