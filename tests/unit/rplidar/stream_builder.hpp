#pragma once
// Test helper: device byte streams built with the codec.
#include <cmath>
#include <vector>

#include "botlab/drivers/rplidar/protocol.hpp"

namespace botlab::rplidar::testing {

inline void append(std::vector<uint8_t>& out, const uint8_t* p, size_t n) { out.insert(out.end(), p, p + n); }
template <size_t N>
void append(std::vector<uint8_t>& out, const std::array<uint8_t, N>& a) {
  out.insert(out.end(), a.begin(), a.end());
}

// A SCAN stream: descriptor, then `count` nodes of `per_turn` samples per revolution starting at
// sample `first` (sample i at angle 360 * (i + 0.5) / per_turn, S on each revolution's first).
inline std::vector<MeasurementNode> scan_nodes(int first, int count, int per_turn) {
  std::vector<MeasurementNode> nodes;
  for (int i = first; i < first + count; ++i) {
    const int in_turn = i % per_turn;
    MeasurementNode n;
    n.start = in_turn == 0;
    n.quality = static_cast<uint8_t>(i % 64);
    n.angle_q6 = static_cast<uint16_t>(std::lround(360.0 * (in_turn + 0.5) / per_turn * 64));
    n.distance_q2 = static_cast<uint16_t>(4 * (100 + i % 5000));
    nodes.push_back(n);
  }
  return nodes;
}

inline std::vector<uint8_t> node_bytes(const std::vector<MeasurementNode>& nodes) {
  std::vector<uint8_t> out;
  for (const auto& n : nodes) append(out, encode_node(n));
  return out;
}

// Capsule c of an express stream with `per_turn` samples a revolution: 32 samples from sample
// 32 c, start angle the first sample's, no compensation.
inline Capsule express_capsule(int c, int per_turn) {
  Capsule cap;
  const int first = 32 * c;
  cap.start = c == 0;
  cap.start_angle_q6 =
      static_cast<uint16_t>(std::lround(std::fmod(360.0 * (first + 0.5) / per_turn, 360.0) * 64) % kFullTurnQ6);
  for (int k = 0; k < kSamplesPerCapsule; ++k) {
    cap.cabins[static_cast<size_t>(k / 2)].distance_mm[static_cast<size_t>(k % 2)] =
        static_cast<uint16_t>(200 + (first + k) % 10000);
  }
  return cap;
}

}  // namespace botlab::rplidar::testing
