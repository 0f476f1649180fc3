#include "sim/lib/collision.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <ccd/ccd.h>

namespace botlab::sim {
namespace {

constexpr double kHalfHeightM = 1.0;         // prism half height along z (see the header)
constexpr double kContactToleranceM = 1e-6;  // bisection stops this close to contact [m]
constexpr double kMprTolerance = 1e-10;      // libccd portal refinement tolerance [m]

struct CircleShape {
  double x, y, radius;
};
struct SquareShape {
  double x, y, half_side;
};

void circle_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* c = static_cast<const CircleShape*>(obj);
  const double dx = ccdVec3X(dir);
  const double dy = ccdVec3Y(dir);
  const double n = std::sqrt(dx * dx + dy * dy);
  const double ux = n > 0.0 ? dx / n : 0.0;
  const double uy = n > 0.0 ? dy / n : 0.0;
  ccdVec3Set(out, c->x + c->radius * ux, c->y + c->radius * uy, ccdVec3Z(dir) >= 0.0 ? kHalfHeightM : -kHalfHeightM);
}

void square_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* s = static_cast<const SquareShape*>(obj);
  ccdVec3Set(out, s->x + (ccdVec3X(dir) >= 0.0 ? s->half_side : -s->half_side),
             s->y + (ccdVec3Y(dir) >= 0.0 ? s->half_side : -s->half_side),
             ccdVec3Z(dir) >= 0.0 ? kHalfHeightM : -kHalfHeightM);
}

void circle_center(const void* obj, ccd_vec3_t* out) {
  const auto* c = static_cast<const CircleShape*>(obj);
  ccdVec3Set(out, c->x, c->y, 0.0);
}

void square_center(const void* obj, ccd_vec3_t* out) {
  const auto* s = static_cast<const SquareShape*>(obj);
  ccdVec3Set(out, s->x, s->y, 0.0);
}

ccd_t make_ccd() {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = square_support;
  ccd.support2 = circle_support;
  ccd.center1 = square_center;
  ccd.center2 = circle_center;
  ccd.mpr_tolerance = kMprTolerance;
  ccd.max_iterations = 100;
  return ccd;
}

}  // namespace

FootprintCollider::FootprintCollider(const World& world, double radius_m) : world_(world), radius_m_(radius_m) {
  if (!std::isfinite(radius_m) || radius_m <= 0.0) {
    throw std::invalid_argument("footprint radius must be finite and > 0 [m]");
  }
  max_substep_m_ = 0.25 * std::min(radius_m_, world_.meters_per_cell());
}

void FootprintCollider::walls_near(Point2 lo, Point2 hi, double radius_m, std::vector<Point2>& out) const {
  out.clear();
  const CellIndex a = world_.cell_at({lo.x - radius_m, lo.y - radius_m});
  const CellIndex b = world_.cell_at({hi.x + radius_m, hi.y + radius_m});
  for (int y = a.y; y <= b.y; ++y) {
    for (int x = a.x; x <= b.x; ++x) {
      if (world_.is_wall(x, y)) out.push_back(world_.cell_center({x, y}));
    }
  }
}

bool FootprintCollider::circle_overlaps(Point2 center, double radius_m, const std::vector<Point2>& walls,
                                        std::size_t* hit) const {
  const ccd_t ccd = make_ccd();
  const CircleShape circle{center.x, center.y, radius_m};
  const double half = 0.5 * world_.meters_per_cell();
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const SquareShape square{walls[i].x, walls[i].y, half};
    if (ccdMPRIntersect(&square, &circle, &ccd)) {
      if (hit) *hit = i;
      return true;
    }
  }
  return false;
}

bool FootprintCollider::overlaps(Point2 center, CellIndex* cell) const {
  std::vector<Point2> walls;
  walls_near(center, center, radius_m_, walls);
  std::size_t hit = 0;
  if (!circle_overlaps(center, radius_m_, walls, &hit)) return false;
  if (cell) *cell = world_.cell_at(walls[hit]);
  return true;
}

bool FootprintCollider::near_wall(Point2 center, double distance_m) const {
  const double r = radius_m_ + distance_m;
  std::vector<Point2> walls;
  walls_near(center, center, r, walls);
  return circle_overlaps(center, r, walls, nullptr);
}

Point2 FootprintCollider::advance(Point2 from, Point2 delta, const std::vector<Point2>& walls, bool* blocked) const {
  const Point2 to{from.x + delta.x, from.y + delta.y};
  *blocked = circle_overlaps(to, radius_m_, walls, nullptr);
  if (!*blocked) return to;
  const double length = std::sqrt(delta.x * delta.x + delta.y * delta.y);
  double hit = kContactToleranceM / length;  // fractions of delta: `hit` tested blocked,
  double free = 0.0;                         // `free` tested free
  if (hit >= 1.0) return from;
  // Already touching (pressing on a wall): one test instead of a bisection.
  if (circle_overlaps({from.x + hit * delta.x, from.y + hit * delta.y}, radius_m_, walls, nullptr)) {
    return from;
  }
  free = hit;
  hit = 1.0;
  while ((hit - free) * length > kContactToleranceM) {
    const double mid = 0.5 * (free + hit);
    if (circle_overlaps({from.x + mid * delta.x, from.y + mid * delta.y}, radius_m_, walls, nullptr)) {
      hit = mid;
    } else {
      free = mid;
    }
  }
  return {from.x + free * delta.x, from.y + free * delta.y};
}

FootprintMove FootprintCollider::move(Point2 start, Point2 displacement) const {
  FootprintMove result;
  result.end = start;
  const double length = std::hypot(displacement.x, displacement.y);
  if (!(length > 0.0)) return result;
  const auto n = static_cast<std::size_t>(std::ceil(length / max_substep_m_));
  const Point2 step{displacement.x / static_cast<double>(n), displacement.y / static_cast<double>(n)};
  std::vector<Point2> walls;
  Point2 at = start;
  for (std::size_t k = 0; k < n; ++k) {
    const Point2 next{at.x + step.x, at.y + step.y};
    walls_near({std::min(at.x, next.x), std::min(at.y, next.y)}, {std::max(at.x, next.x), std::max(at.y, next.y)},
               radius_m_, walls);
    if (walls.empty() || !circle_overlaps(next, radius_m_, walls, nullptr)) {
      at = next;
      continue;
    }
    result.contact = true;
    const bool x_first = std::abs(step.x) >= std::abs(step.y);
    for (int part = 0; part < 2; ++part) {
      const bool along_x = (part == 0) == x_first;
      const Point2 delta = along_x ? Point2{step.x, 0.0} : Point2{0.0, step.y};
      if (delta.x == 0.0 && delta.y == 0.0) continue;
      bool blocked = false;
      at = advance(at, delta, walls, &blocked);
      if (blocked) {
        result.wall_normal = along_x ? Point2{step.x > 0.0 ? -1.0 : 1.0, 0.0} : Point2{0.0, step.y > 0.0 ? -1.0 : 1.0};
      }
    }
  }
  result.end = at;
  return result;
}

}  // namespace botlab::sim
