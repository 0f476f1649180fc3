#pragma once
// Particle sets for the filter's tests: Gaussian clouds around a pose, and sets joined from them
// (a multi-modal belief: global localization, the hypotheses tracker).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/common/random.hpp"
#include "botlab/slam/particle_filter.hpp"

namespace botlab::test {

// n particles of weight `weight` around `mean`, spread by independent Gaussians (seeded).
inline std::vector<slam::Particle> cloud(const Pose2& mean, double xy_std, double theta_std, int n, uint64_t seed,
                                         double weight = 1.0) {
  Rng rng(seed);
  std::vector<slam::Particle> out(static_cast<std::size_t>(n));
  for (slam::Particle& p : out) {
    p.pose = {mean.x + rng.gaussian(xy_std), mean.y + rng.gaussian(xy_std),
              wrap_angle(mean.theta + rng.gaussian(theta_std))};
    p.weight = weight;
  }
  return out;
}

// The particles of a followed by those of b.
inline std::vector<slam::Particle> joined(std::vector<slam::Particle> a, const std::vector<slam::Particle>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace botlab::test
