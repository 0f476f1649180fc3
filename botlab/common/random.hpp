#pragma once
// The one random source of the project. Every algorithm and simulated sensor that draws numbers
// takes an Rng constructed from an explicit seed, so a run is a pure function of its inputs and
// its seed.
//
// Streams. Rng(seed) is a run's main stream: std::mt19937_64 seeded with the seed itself.
// Rng(seed, name, index) is the named stream `name` (and, for a family of streams, number
// `index`) of the same run: std::mt19937_64 seeded through std::seed_seq from the seed, the
// 64-bit FNV-1a hash of the name and the index. Different names (or indices) give sequences
// that are independent for every practical purpose, so how often one consumer draws (more lidar
// rays, another re-spread of particles) never shifts another's numbers. std::seed_seq's mixing
// and the engine are specified by the C++ standard, and the distributions below are written here
// from the engine's raw 64-bit output (not <random>'s distributions, whose algorithms each
// standard library chooses), so a seed gives the same numbers with any compiler.
#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>

namespace botlab {

// 64-bit FNV-1a of the bytes of `text` (Fowler, Noll, Vo); the stream names' hash.
uint64_t fnv1a64(std::string_view text);

class Rng {
 public:
  // The run's main stream.
  explicit Rng(uint64_t seed);
  // The stream named `stream` (number `index` of a family) of the run with this seed; the name
  // must not be empty.
  Rng(uint64_t seed, std::string_view stream, uint64_t index = 0);

  // Uniform in [0, 1), 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform01(); }
  // Uniform integer in [0, n); n > 0. Multiply-shift (Lemire), bias below 2^-32 for n < 2^32.
  uint64_t below(uint64_t n) { return static_cast<uint64_t>((static_cast<unsigned __int128>(engine_()) * n) >> 64); }
  // Zero-mean normal with standard deviation `stddev` (Box-Muller: one pair of uniforms gives
  // two values; the second is kept for the next call). Draws even when stddev is 0.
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
  // True with probability p; p <= 0 is never and p >= 1 always, neither draws.
  bool bernoulli(double p) { return p >= 1.0 || (p > 0.0 && uniform01() < p); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace botlab
