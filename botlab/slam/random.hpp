#pragma once
// The one random source of the SLAM library. Every algorithm that draws numbers takes an Rng&
// constructed from an explicit seed, so a run is a pure function of its inputs and its seed.
// The distributions are written here (not std::normal_distribution, whose algorithm differs
// between standard libraries), so a seed gives the same numbers with any compiler.
#include <cmath>
#include <cstdint>
#include <random>

namespace botlab::slam {

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1), 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform01(); }
  // Uniform integer in [0, n); n > 0. Multiply-shift (Lemire), bias below 2^-32 for n < 2^32.
  uint64_t below(uint64_t n) { return static_cast<uint64_t>((static_cast<unsigned __int128>(engine_()) * n) >> 64); }
  // Zero-mean normal with standard deviation `stddev` (Box-Muller, both values used).
  double gaussian(double stddev) {
    if (has_spare_) {
      has_spare_ = false;
      return spare_ * stddev;
    }
    double u1 = uniform01();
    while (u1 <= 0.0) u1 = uniform01();
    const double u2 = uniform01();
    const double r = std::sqrt(-2.0 * std::log(u1));
    constexpr double kTwoPi = 6.283185307179586476925;
    spare_ = r * std::sin(kTwoPi * u2);
    has_spare_ = true;
    return r * std::cos(kTwoPi * u2) * stddev;
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace botlab::slam
