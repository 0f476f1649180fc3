#include "quadrature_pins.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "board_wiring.hpp"

namespace botlab::pil {

QuadraturePins::QuadraturePins(int encoder, int raw_sign, double ticks_per_rad)
    : encoder_(encoder), raw_sign_(raw_sign), ticks_per_rad_(ticks_per_rad) {
  if ((encoder != 0 && encoder != 1) || (raw_sign != 1 && raw_sign != -1) ||
      !(std::isfinite(ticks_per_rad) && ticks_per_rad > 0.0)) {
    throw std::invalid_argument("quadrature pins: encoder 0/1, raw sign +-1, ticks per rad > 0");
  }
}

void QuadraturePins::step(double angle0_rad, double angle1_rad, int64_t ticks0, int64_t ticks1, int64_t step_ns,
                          std::vector<EncoderEdge>& out) const {
  if (ticks1 == ticks0) return;
  const double span_rad = angle1_rad - angle0_rad;
  const int64_t dir = ticks1 > ticks0 ? 1 : -1;
  for (int64_t count = ticks0 + dir; count != ticks1 + dir; count += dir) {
    // Counting up to `count` happens where the angle reaches count ticks; counting down to it,
    // where the angle falls below count + 1 ticks.
    const double boundary_rad = static_cast<double>(dir > 0 ? count : count + 1) / ticks_per_rad_;
    double fraction = span_rad != 0.0 ? (boundary_rad - angle0_rad) / span_rad : 1.0;
    fraction = std::clamp(fraction, 0.0, 1.0);
    const auto offset_ns = static_cast<int64_t>(std::llround(fraction * static_cast<double>(step_ns)));
    out.push_back({offset_ns, encoder_, quadrature_state(raw_sign_ * count)});
  }
}

void sort_edges(std::vector<EncoderEdge>& edges) {
  std::stable_sort(edges.begin(), edges.end(),
                   [](const EncoderEdge& a, const EncoderEdge& b) { return a.offset_ns < b.offset_ns; });
}

}  // namespace botlab::pil
