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

}  // namespace

std::vector<PoseHypothesis> cluster_particles(const std::vector<Particle>& particles, const HypothesisOptions& o) {
  if (particles.empty()) return {};
  double total = 0.0;
  for (const Particle& p : particles) total += p.weight;
  const bool equal = !(total > 0.0) || !std::isfinite(total);
  auto weight = [&](const Particle& p) { return equal ? 1.0 : std::max(p.weight, 0.0); };
  const int64_t theta_bins = std::max<int64_t>(1, std::llround(2.0 * kPi / o.bin_theta_rad));
  auto key_of = [&](const Pose2& p) {
    const double u = (wrap_angle(p.theta) + kPi) / (2.0 * kPi);  // [0, 1]
    int64_t t = static_cast<int64_t>(std::floor(u * static_cast<double>(theta_bins)));
    t = ((t % theta_bins) + theta_bins) % theta_bins;
    return BinKey{static_cast<int64_t>(std::floor(p.x / o.bin_xy_m)),
                  static_cast<int64_t>(std::floor(p.y / o.bin_xy_m)), t};
  };

  // Particles sorted by bin: the occupied bins in key order, each with its weight.
  std::vector<std::pair<BinKey, std::size_t>> keyed;
  keyed.reserve(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) keyed.emplace_back(key_of(particles[i].pose), i);
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  });
  std::vector<BinKey> bins;
  std::vector<double> bin_weight;
  std::vector<std::size_t> bin_of_particle(particles.size());
  for (const auto& [key, i] : keyed) {
    if (bins.empty() || !(bins.back() == key)) {
      bins.push_back(key);
      bin_weight.push_back(0.0);
    }
    bin_weight.back() += weight(particles[i]);
    bin_of_particle[i] = bins.size() - 1;
  }
  auto find = [&](const BinKey& k) -> std::ptrdiff_t {
    const auto it = std::lower_bound(bins.begin(), bins.end(), k);
    return it != bins.end() && *it == k ? it - bins.begin() : -1;
  };
  // The 3 x 3 x 3 neighbourhood of each bin (heading wrapped), found once.
  const std::size_t nb = bins.size();
  std::vector<std::vector<std::size_t>> neighbours(nb);
  std::vector<double> density(nb, 0.0);
  for (std::size_t b = 0; b < nb; ++b) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dt = -1; dt <= 1; ++dt) {
          if (theta_bins < 3 && dt != 0) continue;  // the same bin twice
          const BinKey k{bins[b].x + dx, bins[b].y + dy, ((bins[b].t + dt) % theta_bins + theta_bins) % theta_bins};
          const std::ptrdiff_t n = find(k);
          if (n < 0) continue;
          neighbours[b].push_back(static_cast<std::size_t>(n));
          density[b] += bin_weight[static_cast<std::size_t>(n)];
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
  // Modes numbered in bin-key order of their first bin, so ties in weight do not depend on the
  // particles' order.
  std::vector<std::ptrdiff_t> mode_of_root(nb, -1);
  std::size_t num_modes = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    if (mode_of_root[root[b]] < 0) mode_of_root[root[b]] = static_cast<std::ptrdiff_t>(num_modes++);
  }
  std::vector<Moments> modes(num_modes);
  std::vector<std::size_t> mode_of_particle(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const auto m = static_cast<std::size_t>(mode_of_root[root[bin_of_particle[i]]]);
    modes[m].add(weight(particles[i]), particles[i].pose);
    mode_of_particle[i] = m;
  }
  // Merge near modes into heavier ones, heaviest first (ties: first found).
  std::vector<std::size_t> order(modes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return modes[a].w > modes[b].w; });
  std::vector<std::size_t> merged_into(modes.size());
  std::vector<std::size_t> kept;
  for (std::size_t m : order) {
    const Pose2 mean = modes[m].mean();
    std::size_t target = m;
    for (std::size_t k : kept) {
      const Pose2 other = modes[k].mean();
      if (std::hypot(mean.x - other.x, mean.y - other.y) <= o.merge_xy_m &&
          std::abs(angle_diff(mean.theta, other.theta)) <= o.merge_theta_rad) {
        target = k;
        break;
      }
    }
    merged_into[m] = target;
    if (target == m) {
      kept.push_back(m);
    } else {
      modes[target].add(modes[m]);
    }
  }
  // Spreads about each kept mode's mean.
  std::vector<double> var(modes.size(), 0.0);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const std::size_t m = merged_into[mode_of_particle[i]];
    const Pose2 mean = modes[m].mean();
    const double dx = particles[i].pose.x - mean.x, dy = particles[i].pose.y - mean.y;
    var[m] += weight(particles[i]) * (dx * dx + dy * dy);
  }
  double all = 0.0;
  for (std::size_t k : kept) all += modes[k].w;
  std::vector<PoseHypothesis> out;
  for (std::size_t k : kept) {
    PoseHypothesis h;
    h.pose = modes[k].mean();
    h.weight = all > 0.0 ? modes[k].w / all : 0.0;
    h.position_std_m = modes[k].w > 0.0 ? std::sqrt(var[k] / modes[k].w) : 0.0;
    h.heading_std_rad = modes[k].circular_std();
    h.particles = modes[k].n;
    out.push_back(h);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const PoseHypothesis& a, const PoseHypothesis& b) { return a.weight > b.weight; });
  return out;
}

}  // namespace botlab::slam
