#include "sim/lib/noise.hpp"

#include <cmath>

namespace botlab::sim {
namespace {

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

uint64_t derive_seed(uint64_t run_seed, NoiseStream stream) {
  return splitmix64(splitmix64(run_seed) ^ static_cast<uint64_t>(stream));
}

NoiseSource::NoiseSource(uint64_t run_seed, NoiseStream stream) : engine_(derive_seed(run_seed, stream)) {}

double NoiseSource::uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double NoiseSource::gaussian(double std_dev) {
  if (std_dev == 0.0) return 0.0;
  if (has_spare_) {
    has_spare_ = false;
    return spare_normal_ * std_dev;
  }
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * uniform01() - 1.0;
    v = 2.0 * uniform01() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double scale = std::sqrt(-2.0 * std::log(s) / s);
  spare_normal_ = v * scale;
  has_spare_ = true;
  return u * scale * std_dev;
}

bool NoiseSource::bernoulli(double p) {
  if (p <= 0.0) return false;
  if (p >= 1.0) return true;
  return uniform01() < p;
}

}  // namespace botlab::sim
