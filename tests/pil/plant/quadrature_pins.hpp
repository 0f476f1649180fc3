#pragma once
// The A/B pins of one quadrature encoder over a physics step: when each level change happens.
//
// Over a step the wheel angle moves linearly from angle0 to angle1 (the physics step holds the
// wheel speed constant, as sim/lib/simulation.cpp integrates it), and the encoder's tick count
// (sim WheelEncoder: floor(angle x ticks per rad)) changes each time the angle crosses a
// multiple of one tick. Each crossing is one edge, at the fraction of the step where the linear
// angle reaches it, rounded to the nanosecond; the new pin state is the Gray state of the new
// raw count (board_wiring.hpp). So the pins show every count the encoder model makes, one edge at
// a time, in order, and the firmware's x4 decoder can count them all.
#include <cstdint>
#include <vector>

namespace botlab::pil {

struct EncoderEdge {
  int64_t offset_ns = 0;  // from the start of the step, in [0, step length]
  int encoder = 0;        // 0 = ENC0 (left), 1 = ENC1 (right)
  uint8_t state = 0;      // (A << 1) | B after the edge
};

class QuadraturePins {
 public:
  // encoder: 0 or 1 (ENC0/ENC1); raw_sign: +1 or -1 (raw count = raw_sign x forward ticks);
  // ticks_per_rad > 0: the encoder model's resolution.
  QuadraturePins(int encoder, int raw_sign, double ticks_per_rad);

  // Appends the edges of a step of step_ns in which the wheel turned from angle0_rad to
  // angle1_rad and the encoder's forward tick count went from ticks0 to ticks1 (as the encoder
  // model counted them: the counts are authoritative, the angles only place the edges in time).
  void step(double angle0_rad, double angle1_rad, int64_t ticks0, int64_t ticks1, int64_t step_ns,
            std::vector<EncoderEdge>& out) const;

 private:
  int encoder_;
  int raw_sign_;
  double ticks_per_rad_;
};

// Merges the edges of two encoders into time order (stable: equal times keep ENC0 first).
void sort_edges(std::vector<EncoderEdge>& edges);

}  // namespace botlab::pil
