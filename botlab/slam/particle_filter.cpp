#include "botlab/slam/particle_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace botlab::slam {

void ParticleFilterOptions::check() const {
  if (num_particles < 1 || num_particles > kMaxParticles) {
    throw std::invalid_argument("particle filter: num_particles must be in 1.." + std::to_string(kMaxParticles) +
                                " (got " + std::to_string(num_particles) + ")");
  }
  if (!(resample_ess_fraction >= 0.0 && resample_ess_fraction <= 1.0)) {
    throw std::invalid_argument("particle filter: resample_ess_fraction must be in [0, 1]");
  }
  if (!(estimate_top_fraction > 0.0 && estimate_top_fraction <= 1.0)) {
    throw std::invalid_argument("particle filter: estimate_top_fraction must be in (0, 1]");
  }
  if (num_threads < 0 || num_threads > kMaxThreads) {
    throw std::invalid_argument("particle filter: num_threads must be in 0.." + std::to_string(kMaxThreads) +
                                " (0 = all cores; got " + std::to_string(num_threads) + ")");
  }
  const AugmentedMclOptions& a = augmented;
  if (a.enabled && !(a.alpha_slow > 0.0 && a.alpha_slow < a.alpha_fast && a.alpha_fast < 1.0)) {
    throw std::invalid_argument("particle filter: augmented MCL needs 0 < alpha_slow < alpha_fast < 1");
  }
  const KldSamplingOptions& k = kld;
  if (k.enabled) {
    if (k.max_particles < num_particles || k.max_particles > kMaxParticles) {
      throw std::invalid_argument("particle filter: kld max_particles must be in num_particles.." +
                                  std::to_string(kMaxParticles) + " (got " + std::to_string(k.max_particles) + ")");
    }
    if (!(k.bin_size_m > 0.0 && std::isfinite(k.bin_size_m) && k.bin_size_rad > 0.0 && std::isfinite(k.bin_size_rad))) {
      throw std::invalid_argument("particle filter: kld bin sizes must be positive");
    }
    if (!(k.epsilon > 0.0 && k.epsilon < 1.0))
      throw std::invalid_argument("particle filter: kld epsilon must be in (0, 1)");
    if (!(k.z_quantile > 0.0 && std::isfinite(k.z_quantile))) {
      throw std::invalid_argument("particle filter: kld z_quantile must be positive");
    }
  }
}

std::size_t kld_sample_bound(std::size_t bins, double epsilon, double z_quantile) {
  if (bins <= 1) return 1;
  const double k1 = static_cast<double>(bins - 1);
  const double a = 2.0 / (9.0 * k1);
  const double cube = 1.0 - a + std::sqrt(a) * z_quantile;
  return static_cast<std::size_t>(std::ceil(k1 / (2.0 * epsilon) * cube * cube * cube));
}

double effective_sample_size(const std::vector<Particle>& particles) {
  double sum_sq = 0.0;
  for (const Particle& p : particles) sum_sq += p.weight * p.weight;
  return sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
}

std::vector<std::size_t> low_variance_resample(const std::vector<double>& weights, std::size_t count, Rng& rng) {
  std::vector<std::size_t> chosen;
  if (weights.empty() || count == 0) return chosen;
  chosen.reserve(count);
  const double step = 1.0 / static_cast<double>(count);
  const double r = rng.uniform(0.0, step);
  double cumulative = weights[0];
  std::size_t i = 0;
  for (std::size_t m = 0; m < count; ++m) {
    const double u = r + static_cast<double>(m) * step;
    while (u > cumulative && i + 1 < weights.size()) cumulative += weights[++i];
    chosen.push_back(i);
  }
  return chosen;
}

namespace {

// The particles' indices by weight, heaviest first, ties in index order (a stable sort's
// order); when all weights are equal (after every resampling) that is the index order itself.
std::vector<std::size_t> weight_order(const std::vector<Particle>& particles) {
  const std::size_t n = particles.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (n == 0) return order;
  const double first_weight = particles[0].weight;
  if (std::all_of(particles.begin(), particles.end(), [&](const Particle& p) { return p.weight == first_weight; })) {
    return order;
  }
  std::vector<std::pair<double, std::size_t>> keyed(n);  // contiguous keys: no indirection
  for (std::size_t i = 0; i < n; ++i) keyed[i] = {particles[i].weight, i};
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (!(b.first > a.first) && a.second < b.second);
  });
  for (std::size_t i = 0; i < n; ++i) order[i] = keyed[i].second;
  return order;
}

// estimate_pose with the particles' weight_order given.
Pose2 estimate_in_order(const std::vector<Particle>& particles, const std::vector<std::size_t>& order,
                        double top_fraction, const ParallelLoop& loop) {
  const std::size_t n = particles.size();
  std::size_t keep = static_cast<std::size_t>(std::ceil(top_fraction * static_cast<double>(n)));
  keep = std::clamp<std::size_t>(keep, 1, n);
  const double cutoff = particles[order[keep - 1]].weight;
  while (keep < order.size() && particles[order[keep]].weight >= cutoff) ++keep;  // ties stay
  // Headings' sines and cosines in parallel, the sums in order.
  std::vector<double> sin_theta(keep), cos_theta(keep);
  loop.run(keep, 1024, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const double theta = particles[order[k]].pose.theta;
      sin_theta[k] = std::sin(theta);
      cos_theta[k] = std::cos(theta);
    }
  });
  double sum_w = 0.0, x = 0.0, y = 0.0, s = 0.0, c = 0.0;
  for (std::size_t k = 0; k < keep; ++k) {
    const Particle& p = particles[order[k]];
    sum_w += p.weight;
    x += p.weight * p.pose.x;
    y += p.weight * p.pose.y;
    s += p.weight * sin_theta[k];
    c += p.weight * cos_theta[k];
  }
  if (!(sum_w > 0.0)) {  // all-zero weights: plain mean of the kept particles
    sum_w = x = y = s = c = 0.0;
    for (std::size_t k = 0; k < keep; ++k) {
      const Pose2& q = particles[order[k]].pose;
      sum_w += 1.0;
      x += q.x;
      y += q.y;
      s += sin_theta[k];
      c += cos_theta[k];
    }
  }
  return {x / sum_w, y / sum_w, std::atan2(s, c)};
}

}  // namespace

Pose2 estimate_pose(const std::vector<Particle>& particles, double top_fraction) {
  return estimate_pose(particles, top_fraction, ParallelLoop(1));
}

Pose2 estimate_pose(const std::vector<Particle>& particles, double top_fraction, const ParallelLoop& loop) {
  return estimate_in_order(particles, weight_order(particles), top_fraction, loop);
}

PoseSampler free_space_sampler(const OccupancyGrid& map) {
  std::vector<CellIndex> free_cells;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      if (map.log_odds({x, y}) < 0) free_cells.push_back({x, y});
    }
  }
  if (free_cells.empty()) throw std::invalid_argument("free-space sampler: the map has no free cell");
  const double cell_m = map.meters_per_cell();
  const Point2 origin = map.origin();
  return [free_cells = std::move(free_cells), cell_m, origin](Rng& rng) {
    const CellIndex c = free_cells[rng.below(free_cells.size())];
    return Pose2{origin.x + (c.x + rng.uniform01()) * cell_m, origin.y + (c.y + rng.uniform01()) * cell_m,
                 rng.uniform(-kPi, kPi)};
  };
}

namespace {

ParticleFilterOptions checked(const ParticleFilterOptions& options) {
  options.check();
  return options;
}

}  // namespace

ParticleFilter::ParticleFilter(ParticleFilterOptions options, uint64_t seed)
    : options_(checked(options)), loop_(options_.num_threads), rng_(seed) {
  initialize_gaussian({}, 0.0, 0.0, 0.0);
}

void ParticleFilter::initialize_gaussian(const Pose2& mean, double x_std_m, double y_std_m, double theta_std_rad) {
  const auto n = static_cast<std::size_t>(options_.num_particles);
  particles_.assign(n, {});
  for (Particle& p : particles_) {
    p.pose = {mean.x + rng_.gaussian(x_std_m), mean.y + rng_.gaussian(y_std_m),
              wrap_angle(mean.theta + rng_.gaussian(theta_std_rad))};
    p.parent_pose = p.pose;
    p.weight = 1.0 / static_cast<double>(n);
  }
  resampled_ = false;
  reestimate(true);
}

void ParticleFilter::initialize_from(const PoseSampler& sampler) {
  const auto n = static_cast<std::size_t>(options_.num_particles);
  particles_.assign(n, {});
  for (Particle& p : particles_) {
    p.pose = sampler(rng_);
    p.parent_pose = p.pose;
    p.weight = 1.0 / static_cast<double>(n);
  }
  resampled_ = false;
  reestimate(true);
}

void ParticleFilter::initialize_poses(const std::vector<Pose2>& poses) {
  if (poses.empty() || poses.size() > static_cast<std::size_t>(kMaxParticles)) {
    throw std::invalid_argument("particle filter: initial pose count must be in 1.." + std::to_string(kMaxParticles) +
                                " (got " + std::to_string(poses.size()) + ")");
  }
  particles_.assign(poses.size(), {});
  const double w = 1.0 / static_cast<double>(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) particles_[i] = {poses[i], poses[i], w};
  resampled_ = false;
  reestimate(true);
}

void ParticleFilter::reestimate(bool weights_changed) {
  if (weights_changed || !order_valid_) {
    order_ = weight_order(particles_);
    order_valid_ = true;
  }
  estimate_ = estimate_in_order(particles_, order_, options_.estimate_top_fraction, loop_);
}

void ParticleFilter::predict(const OdometryMotion& motion, const OdometryActionModel& model) {
  for (Particle& p : particles_) {
    p.parent_pose = p.pose;
    p.pose = model.sample(p.pose, motion, rng_);
  }
  reestimate(false);
}

void ParticleFilter::move_particles(const std::function<Pose2(const Pose2&)>& move) {
  for (Particle& p : particles_) p.pose = move(p.pose);
  reestimate(false);
}

void ParticleFilter::transform_particles(const Pose2& correction) {
  for (Particle& p : particles_) {
    p.pose = correction.compose(p.pose).wrapped();
    p.parent_pose = correction.compose(p.parent_pose).wrapped();
  }
  for (Particle& p : weighted_) p.pose = correction.compose(p.pose).wrapped();
  estimate_ = correction.compose(estimate_).wrapped();
}

namespace {

// Effective sample size of the weights exp(log_prior_i + beta * log_lik_i), normalised.
double tempered_ess(const std::vector<double>& log_prior, const std::vector<double>& log_lik, double beta) {
  double max_a = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < log_lik.size(); ++i) {
    const double a = log_prior[i] + beta * log_lik[i];
    if (std::isfinite(a)) max_a = std::max(max_a, a);
  }
  if (!std::isfinite(max_a)) return 0.0;
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t i = 0; i < log_lik.size(); ++i) {
    const double a = log_prior[i] + beta * log_lik[i];
    if (!std::isfinite(a)) continue;
    const double w = std::exp(a - max_a);
    sum += w;
    sum_sq += w * w;
  }
  return sum_sq > 0.0 ? sum * sum / sum_sq : 0.0;
}

// Adaptive tempering: the largest beta in [0, 1] whose weights keep the ESS at the target
// (bisection; the ESS falls as beta grows for all but contrived weights); 1 when no target is set.
double tempering_exponent(const std::vector<double>& log_prior, const std::vector<double>& log_lik,
                          const FilterUpdateControl& control) {
  if (!(control.min_effective_particles > 0.0)) return 1.0;
  const double target =
      std::min(control.min_effective_particles, control.max_target_fraction * static_cast<double>(log_lik.size()));
  if (tempered_ess(log_prior, log_lik, 1.0) >= target) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    (tempered_ess(log_prior, log_lik, mid) >= target ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

ParticleFilter::UpdateResult ParticleFilter::update(const std::function<double(const Pose2&)>& log_weight,
                                                    double likelihood_normalizer, const PoseSampler* injector,
                                                    const FilterUpdateControl& control) {
  UpdateResult result;
  resampled_ = false;
  roughen_xy_m_ = control.roughen_xy_m;
  roughen_theta_rad_ = control.roughen_theta_rad;
  const std::size_t n = particles_.size();
  // Per-particle work in parallel, each index writing only its own slots; the sums below run
  // sequentially in index order, as they always did, so the thread count cannot change a bit.
  constexpr std::size_t kGrain = 64;  // particles per task: ~300 rays each
  std::vector<double> log_prior(n), log_lik(n), quality(n);
  loop_.run(n, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const double lw = log_weight(particles_[i].pose);
      log_prior[i] = std::log(particles_[i].weight);
      log_lik[i] = lw;
      quality[i] = likelihood_normalizer > 0.0 && std::isfinite(lw) ? std::exp(lw / likelihood_normalizer) : 0.0;
    }
  });
  double quality_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) quality_sum += quality[i];  // + 0.0 for the skipped: exact
  const double beta = tempering_exponent(log_prior, log_lik, control);
  result.tempering = beta;
  std::vector<double> log_w(n);
  double max_log_w = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    log_w[i] = log_prior[i] + beta * log_lik[i];
    if (std::isfinite(log_w[i])) max_log_w = std::max(max_log_w, log_w[i]);
  }
  loop_.run(n, 4 * kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      particles_[i].weight = std::isfinite(log_w[i]) ? std::exp(log_w[i] - max_log_w) : 0.0;
    }
  });
  double total = 0.0;
  for (const Particle& p : particles_) total += p.weight;
  if (!(total > 0.0) || !std::isfinite(total)) {
    result.degenerate = true;
    for (Particle& p : particles_) p.weight = 1.0 / static_cast<double>(n);
  } else {
    for (Particle& p : particles_) p.weight /= total;
  }
  reestimate(true);
  result.effective_sample_size = effective_sample_size(particles_);

  double inject_probability = 0.0;
  if (options_.augmented.enabled && likelihood_normalizer > 0.0) {
    if (injector == nullptr) throw std::invalid_argument("particle filter: augmented MCL needs an injector");
    const double w_avg = quality_sum / static_cast<double>(n);
    if (w_slow_ == 0.0 && w_fast_ == 0.0) {
      w_slow_ = w_fast_ = w_avg;  // first measurement: both averages start at it
    } else {
      w_slow_ += options_.augmented.alpha_slow * (w_avg - w_slow_);
      w_fast_ += options_.augmented.alpha_fast * (w_avg - w_fast_);
    }
    if (w_slow_ > 0.0) inject_probability = std::max(0.0, 1.0 - w_fast_ / w_slow_);
  }
  // A set larger than KLD's cap (or than the fixed count, e.g. a global start) is resampled too.
  const std::size_t cap =
      static_cast<std::size_t>(options_.kld.enabled ? options_.kld.max_particles : options_.num_particles);
  if (inject_probability > 0.0 || n > cap ||
      result.effective_sample_size < options_.resample_ess_fraction * static_cast<double>(n)) {
    resample(injector, inject_probability, result);
  }
  return result;
}

std::vector<std::size_t> ParticleFilter::kld_resample_indices(const std::vector<double>& weights) {
  const KldSamplingOptions& k = options_.kld;
  std::vector<double> cumulative(weights.size());
  std::partial_sum(weights.begin(), weights.end(), cumulative.begin());
  const double total = cumulative.back();
  const double inv_m = 1.0 / k.bin_size_m, inv_rad = 1.0 / k.bin_size_rad;
  auto bin_of = [&](const Pose2& p) {
    // 21 bits per axis (2^21 bins of 0.2 m is 400 km): distinct keys for distinct bins.
    const auto cell = [](double v) { return static_cast<uint64_t>(static_cast<int64_t>(std::floor(v)) & 0x1fffff); };
    return cell(p.x * inv_m) | cell(p.y * inv_m) << 21 | cell((wrap_angle(p.theta) + kPi) * inv_rad) << 42;
  };
  std::unordered_set<uint64_t> bins;
  std::vector<std::size_t> chosen;
  const auto min_n = static_cast<std::size_t>(options_.num_particles);
  const auto max_n = static_cast<std::size_t>(k.max_particles);
  std::size_t target = min_n;
  while (chosen.size() < target) {
    const double u = rng_.uniform(0.0, total);
    auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    const auto i = static_cast<std::size_t>(
        std::min<std::ptrdiff_t>(it - cumulative.begin(), static_cast<std::ptrdiff_t>(weights.size()) - 1));
    chosen.push_back(i);
    if (bins.insert(bin_of(particles_[i].pose)).second) {
      target = std::clamp(kld_sample_bound(bins.size(), k.epsilon, k.z_quantile), min_n, max_n);
    }
  }
  return chosen;
}

void ParticleFilter::resample(const PoseSampler* injector, double inject_probability, UpdateResult& result) {
  const std::size_t n = particles_.size();
  std::vector<double> weights(n);
  for (std::size_t i = 0; i < n; ++i) weights[i] = particles_[i].weight;
  const std::vector<std::size_t> chosen =
      options_.kld.enabled ? kld_resample_indices(weights)
                           : low_variance_resample(weights, static_cast<std::size_t>(options_.num_particles), rng_);
  std::vector<Particle> next;
  next.reserve(chosen.size());
  const double uniform = 1.0 / static_cast<double>(chosen.size());
  for (std::size_t i : chosen) {
    Particle p = particles_[i];
    if (inject_probability > 0.0 && rng_.uniform01() < inject_probability) {
      p.pose = (*injector)(rng_);
      p.parent_pose = p.pose;
      ++result.injected;
    } else if (roughen_xy_m_ > 0.0 || roughen_theta_rad_ > 0.0) {
      p.pose = {p.pose.x + rng_.gaussian(roughen_xy_m_), p.pose.y + rng_.gaussian(roughen_xy_m_),
                wrap_angle(p.pose.theta + rng_.gaussian(roughen_theta_rad_))};
    }
    p.weight = uniform;
    next.push_back(p);
  }
  weighted_ = std::move(particles_);
  particles_ = std::move(next);
  order_valid_ = false;
  resampled_ = true;
  result.resampled = true;
}

}  // namespace botlab::slam
