#include "botlab/evaluation/map_agreement.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace botlab::evaluation {

namespace {

struct KnownCell {
  Point2 centre;
  int value;
};

// The known cells of `a`, with their centres in a's world frame.
std::vector<KnownCell> known_cells(const OccupancyGrid& a) {
  std::vector<KnownCell> cells;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      const int v = a.log_odds({x, y});
      if (v != 0) cells.push_back({a.cell_center({x, y}), v});
    }
  }
  return cells;
}

// The counts over a's known cells only (known_only_in_b needs every cell of a: not counted).
MapAgreement compare_known(const std::vector<KnownCell>& cells, const OccupancyGrid& b, const Pose2& a_to_b) {
  MapAgreement m;
  for (const KnownCell& c : cells) {
    const int vb = b.log_odds(b.world_to_cell(a_to_b.transform(c.centre)));
    if (vb == 0) {
      ++m.known_only_in_a;
      continue;
    }
    ++m.known_in_both;
    if (c.value > 0 && vb > 0) ++m.occupied_in_both;
    if (c.value < 0 && vb < 0) ++m.free_in_both;
    if (c.value > 0 && vb < 0) ++m.a_occupied_b_free;
    if (c.value < 0 && vb > 0) ++m.a_free_b_occupied;
  }
  return m;
}

}  // namespace

MapAgreement compare_maps(const OccupancyGrid& a, const OccupancyGrid& b, const Pose2& a_to_b) {
  MapAgreement m;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      const int va = a.log_odds({x, y});
      const int vb = b.log_odds(b.world_to_cell(a_to_b.transform(a.cell_center({x, y}))));
      if (va == 0 && vb == 0) continue;
      if (va == 0) {
        ++m.known_only_in_b;
      } else if (vb == 0) {
        ++m.known_only_in_a;
      } else {
        ++m.known_in_both;
        if (va > 0 && vb > 0) ++m.occupied_in_both;
        if (va < 0 && vb < 0) ++m.free_in_both;
        if (va > 0 && vb < 0) ++m.a_occupied_b_free;
        if (va < 0 && vb > 0) ++m.a_free_b_occupied;
      }
    }
  }
  return m;
}

void MapAlignmentOptions::check() const {
  const bool ok = max_shift_m >= 0.0 && shift_step_m > 0.0 && max_rotation_rad >= 0.0 && rotation_step_rad > 0.0 &&
                  refinements >= 0 && std::isfinite(max_shift_m + shift_step_m + max_rotation_rad + rotation_step_rad);
  if (!ok) throw std::invalid_argument("map alignment: ranges must be >= 0 and steps > 0");
}

AlignedAgreement align_maps(const OccupancyGrid& a, const OccupancyGrid& b, const MapAlignmentOptions& o) {
  o.check();
  const std::vector<KnownCell> cells = known_cells(a);
  Pose2 best;
  double best_agreement = compare_known(cells, b, best).agreement();
  Pose2 centre;
  double shift_range = o.max_shift_m, shift_step = o.shift_step_m;
  double rotation_range = o.max_rotation_rad, rotation_step = o.rotation_step_rad;
  for (int level = 0; level <= o.refinements; ++level) {
    const int ns = static_cast<int>(std::floor(shift_range / shift_step + 1e-9));
    const int nr = static_cast<int>(std::floor(rotation_range / rotation_step + 1e-9));
    for (int r = -nr; r <= nr; ++r) {
      for (int iy = -ns; iy <= ns; ++iy) {
        for (int ix = -ns; ix <= ns; ++ix) {
          const Pose2 candidate{centre.x + ix * shift_step, centre.y + iy * shift_step,
                                centre.theta + r * rotation_step};
          const double agreement = compare_known(cells, b, candidate).agreement();
          if (agreement > best_agreement) {
            best_agreement = agreement;
            best = candidate;
          }
        }
      }
    }
    // Refine around the best: one coarse step either way, at half the step.
    centre = best;
    shift_range = shift_step;
    rotation_range = rotation_step;
    shift_step *= 0.5;
    rotation_step *= 0.5;
  }
  return {best, compare_maps(a, b, best), compare_maps(a, b)};
}

std::string describe(const MapAgreement& m) {
  char text[400];
  std::snprintf(text, sizeof text,
                "agreement %.4f over %llu cells known in both (occupied in both %llu, free in both %llu, "
                "occupied/free %llu, free/occupied %llu); known only in the first %llu, only in the second %llu\n",
                m.agreement(), static_cast<unsigned long long>(m.known_in_both),
                static_cast<unsigned long long>(m.occupied_in_both), static_cast<unsigned long long>(m.free_in_both),
                static_cast<unsigned long long>(m.a_occupied_b_free),
                static_cast<unsigned long long>(m.a_free_b_occupied),
                static_cast<unsigned long long>(m.known_only_in_a), static_cast<unsigned long long>(m.known_only_in_b));
  return text;
}

}  // namespace botlab::evaluation
