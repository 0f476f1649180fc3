#include "botlab/slam/pose_hypotheses.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace botlab::slam {

void HypothesisOptions::check() const {
  auto positive = [](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("hypotheses: ") + field + " must be positive");
  };
  positive(bin_xy_m, "bin_xy_m");
  positive(merge_xy_m, "merge_xy_m");
  positive(merge_theta_rad, "merge_theta_rad");
  if (!(bin_theta_rad > 0.0 && bin_theta_rad <= kPi)) {
    throw std::invalid_argument("hypotheses: bin_theta_rad must be in (0, pi]");
  }
}

namespace {

struct BinKey {
  int64_t x = 0, y = 0, t = 0;
  bool operator<(const BinKey& o) const { return std::tie(x, y, t) < std::tie(o.x, o.y, o.t); }
  bool operator==(const BinKey& o) const { return x == o.x && y == o.y && t == o.t; }
};

struct Moments {
  double w = 0.0, x = 0.0, y = 0.0, s = 0.0, c = 0.0;
  std::size_t n = 0;
  void add(double weight, const Pose2& p) {
    w += weight;
    x += weight * p.x;
    y += weight * p.y;
    s += weight * std::sin(p.theta);
    c += weight * std::cos(p.theta);
    ++n;
  }
  void add(const Moments& o) {
    w += o.w;
    x += o.x;
    y += o.y;
    s += o.s;
    c += o.c;
    n += o.n;
  }
  Pose2 mean() const { return w > 0.0 ? Pose2{x / w, y / w, std::atan2(s, c)} : Pose2{}; }
  double circular_std() const {
    const double r = w > 0.0 ? std::hypot(s, c) / w : 0.0;
    return r > 0.0 ? std::sqrt(-2.0 * std::log(std::min(r, 1.0))) : std::numeric_limits<double>::infinity();
  }
};

// The particles' weights as the clustering uses them: their own (negative ones as 0), or all
// 1 when their sum is not a positive finite number.
std::vector<double> clustering_weights(const std::vector<Particle>& particles) {
  double total = 0.0;
  for (const Particle& p : particles) total += p.weight;
  const bool equal = !(total > 0.0) || !std::isfinite(total);
  std::vector<double> weights;
  weights.reserve(particles.size());
  for (const Particle& p : particles) weights.push_back(equal ? 1.0 : std::max(p.weight, 0.0));
  return weights;
}

// The occupied histogram bins (x, y at bin_xy_m, heading at bin_theta_rad, wrapped) in key order.
struct Bins {
  int64_t theta_bins = 1;
  std::vector<BinKey> keys;
  std::vector<double> weight;                // per bin: its particles' weight
  std::vector<std::size_t> bin_of_particle;  // index into keys
};

Bins bin_particles(const std::vector<Particle>& particles, const std::vector<double>& weights,
                   const HypothesisOptions& o) {
  Bins bins;
  const int64_t theta_bins = std::max<int64_t>(1, std::llround(2.0 * kPi / o.bin_theta_rad));
  bins.theta_bins = theta_bins;
  auto key_of = [&](const Pose2& p) {
    const double u = (wrap_angle(p.theta) + kPi) / (2.0 * kPi);  // [0, 1]
    int64_t t = static_cast<int64_t>(std::floor(u * static_cast<double>(theta_bins)));
    t = ((t % theta_bins) + theta_bins) % theta_bins;
    return BinKey{static_cast<int64_t>(std::floor(p.x / o.bin_xy_m)),
                  static_cast<int64_t>(std::floor(p.y / o.bin_xy_m)), t};
  };
  std::vector<std::pair<BinKey, std::size_t>> keyed;
  keyed.reserve(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) keyed.emplace_back(key_of(particles[i].pose), i);
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  });
  bins.bin_of_particle.resize(particles.size());
  for (const auto& [key, i] : keyed) {
    if (bins.keys.empty() || !(bins.keys.back() == key)) {
      bins.keys.push_back(key);
      bins.weight.push_back(0.0);
    }
    bins.weight.back() += weights[i];
    bins.bin_of_particle[i] = bins.keys.size() - 1;
  }
  return bins;
}

// Each bin's mode: the root reached by moving, from bin to bin, to the densest bin of the
// 3 x 3 x 3 neighbourhood (heading wrapped; density: the neighbourhood's weight).
std::vector<std::size_t> hill_climb_roots(const Bins& bins) {
  auto find = [&](const BinKey& k) -> std::ptrdiff_t {
    const auto it = std::lower_bound(bins.keys.begin(), bins.keys.end(), k);
    return it != bins.keys.end() && *it == k ? it - bins.keys.begin() : -1;
  };
  const int64_t theta_bins = bins.theta_bins;
  const std::size_t nb = bins.keys.size();
  std::vector<std::vector<std::size_t>> neighbours(nb);
  std::vector<double> density(nb, 0.0);
  for (std::size_t b = 0; b < nb; ++b) {
    const BinKey& key = bins.keys[b];
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dt = -1; dt <= 1; ++dt) {
          if (theta_bins < 3 && dt != 0) continue;  // the same bin twice
          const BinKey k{key.x + dx, key.y + dy, ((key.t + dt) % theta_bins + theta_bins) % theta_bins};
          const std::ptrdiff_t n = find(k);
          if (n < 0) continue;
          neighbours[b].push_back(static_cast<std::size_t>(n));
          density[b] += bins.weight[static_cast<std::size_t>(n)];
        }
      }
    }
  }
  // Each bin's parent: its densest neighbour (ties: the lowest index, i.e. the lower key).
  std::vector<std::size_t> parent(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    std::size_t best = b;
    for (std::size_t n : neighbours[b]) {
      if (density[n] > density[best] || (density[n] == density[best] && n < best)) best = n;
    }
    parent[b] = best;
  }
  // Roots (the densest bin of a chain points to itself; a strict increase never cycles, a tie
  // goes to a lower index, so following parents ends).
  std::vector<std::size_t> root(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    std::size_t r = b;
    while (parent[r] != r) r = parent[r];
    root[b] = r;
  }
  return root;
}

struct Modes {
  std::vector<Moments> moments;
  std::vector<std::size_t> mode_of_particle;
};

// The particles' moments per mode, modes numbered in bin-key order of their first bin, so ties
// in weight do not depend on the particles' order.
Modes gather_modes(const std::vector<Particle>& particles, const std::vector<double>& weights, const Bins& bins,
                   const std::vector<std::size_t>& root) {
  const std::size_t nb = bins.keys.size();
  std::vector<std::ptrdiff_t> mode_of_root(nb, -1);
  std::size_t num_modes = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    if (mode_of_root[root[b]] < 0) mode_of_root[root[b]] = static_cast<std::ptrdiff_t>(num_modes++);
  }
  Modes modes;
  modes.moments.resize(num_modes);
  modes.mode_of_particle.resize(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const auto m = static_cast<std::size_t>(mode_of_root[root[bins.bin_of_particle[i]]]);
    modes.moments[m].add(weights[i], particles[i].pose);
    modes.mode_of_particle[i] = m;
  }
  return modes;
}

struct MergedModes {
  std::vector<std::size_t> merged_into;  // per mode: the kept mode it was merged into (itself when kept)
  std::vector<std::size_t> kept;         // heaviest first
};

// Merges near modes (merge_xy_m, merge_theta_rad) into heavier ones, heaviest first (ties: first
// found); the kept modes' moments grow by those merged into them.
MergedModes merge_near_modes(std::vector<Moments>& modes, const HypothesisOptions& o) {
  std::vector<std::size_t> order(modes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return modes[a].w > modes[b].w; });
  MergedModes merged;
  merged.merged_into.resize(modes.size());
  for (std::size_t m : order) {
    const Pose2 mean = modes[m].mean();
    std::size_t target = m;
    for (std::size_t k : merged.kept) {
      const Pose2 other = modes[k].mean();
      if (std::hypot(mean.x - other.x, mean.y - other.y) <= o.merge_xy_m &&
          std::abs(angle_diff(mean.theta, other.theta)) <= o.merge_theta_rad) {
        target = k;
        break;
      }
    }
    merged.merged_into[m] = target;
    if (target == m) {
      merged.kept.push_back(m);
    } else {
      modes[target].add(modes[m]);
    }
  }
  return merged;
}

// One hypothesis per kept mode, with its share of the weight and its spreads, heaviest first.
std::vector<PoseHypothesis> describe_modes(const std::vector<Particle>& particles, const std::vector<double>& weights,
                                           const Modes& modes, const MergedModes& merged) {
  const std::vector<Moments>& moments = modes.moments;
  std::vector<double> var(moments.size(), 0.0);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const std::size_t m = merged.merged_into[modes.mode_of_particle[i]];
    const Pose2 mean = moments[m].mean();
    const double dx = particles[i].pose.x - mean.x, dy = particles[i].pose.y - mean.y;
    var[m] += weights[i] * (dx * dx + dy * dy);
  }
  double all = 0.0;
  for (std::size_t k : merged.kept) all += moments[k].w;
  std::vector<PoseHypothesis> out;
  for (std::size_t k : merged.kept) {
    PoseHypothesis h;
    h.pose = moments[k].mean();
    h.weight = all > 0.0 ? moments[k].w / all : 0.0;
    h.position_std_m = moments[k].w > 0.0 ? std::sqrt(var[k] / moments[k].w) : 0.0;
    h.heading_std_rad = moments[k].circular_std();
    h.particles = moments[k].n;
    out.push_back(h);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const PoseHypothesis& a, const PoseHypothesis& b) { return a.weight > b.weight; });
  return out;
}

}  // namespace

std::vector<PoseHypothesis> cluster_particles(const std::vector<Particle>& particles, const HypothesisOptions& o) {
  if (particles.empty()) return {};
  const std::vector<double> weights = clustering_weights(particles);
  const Bins bins = bin_particles(particles, weights, o);
  const std::vector<std::size_t> root = hill_climb_roots(bins);
  Modes modes = gather_modes(particles, weights, bins, root);
  const MergedModes merged = merge_near_modes(modes.moments, o);
  return describe_modes(particles, weights, modes, merged);
}

}  // namespace botlab::slam
