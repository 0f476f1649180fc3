#pragma once
// Sample-importance-resample particle filter over SE(2) robot poses (Monte Carlo localization,
// Probabilistic Robotics 8.3, table 8.2), with
//  - low-variance (systematic) resampling, PR table 4.4;
//  - resampling only when the effective sample size 1 / sum(w^2) drops below a fraction of the
//    particle count (Doucet, Godsill, Andrieu 2000), so weights carry over between scans;
//  - optional augmented MCL, PR table 8.3: short- and long-term averages w_fast, w_slow of the
//    measurement likelihood; while w_fast < w_slow, each resampled particle is replaced with
//    probability 1 - w_fast / w_slow by a pose drawn from an injection sampler (recovery from
//    kidnapping; global localization starts from the same sampler);
//  - optional KLD-sampling (D. Fox, "Adapting the sample size in particle filters through
//    KLD-sampling", IJRR 22(12), 2003; PR table 8.4): resampling draws particles one at a time
//    until their number reaches the bound that keeps the K-L divergence between the sample-based
//    and the true posterior below epsilon with probability 1 - delta, for the number k of
//    histogram bins (bin_size_m x bin_size_m x bin_size_rad) the drawn particles occupy:
//      n = (k - 1) / (2 epsilon) * (1 - 2 / (9 (k - 1)) + sqrt(2 / (9 (k - 1))) z_{1-delta})^3,
//    clamped to [num_particles, max_particles]. A cloud spread over the map keeps many
//    particles, a converged one few.
// The estimate is the weighted mean of the highest-weight particles (circular mean for heading),
// taken from the weighted set before it is resampled.
// Threads: update() weighs the particles on num_threads threads (parallel_loop.hpp); each
// particle's weight depends on its pose alone, every random draw stays on the one sequential
// Rng, and sums over particles run in index order, so a seed gives bit-identical results for
// any thread count.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/slam/action_model.hpp"
#include "botlab/slam/parallel_loop.hpp"
#include "botlab/common/random.hpp"

namespace botlab::slam {

struct Particle {
  Pose2 pose;
  Pose2 parent_pose;    // the pose before the last prediction
  double weight = 0.0;  // normalised: the weights of a set sum to 1
};

// Particle counts outside [1, kMaxParticles] are refused.
constexpr int kMaxParticles = 200000;

struct AugmentedMclOptions {
  bool enabled = false;
  double alpha_slow = 0.001;  // 0 < alpha_slow << alpha_fast < 1 (PR table 8.3)
  double alpha_fast = 0.1;
};

struct KldSamplingOptions {
  bool enabled = false;
  int max_particles = 20000;  // the bound's cap (>= num_particles)
  double bin_size_m = 0.2;    // histogram bins in x and y [m]
  double bin_size_rad = 0.2;  // and in heading [rad]
  double epsilon = 0.05;      // K-L divergence bound
  double z_quantile = 2.326;  // upper 1 - delta quantile of N(0, 1); 2.326: delta = 0.01
};

// Fox's bound for k occupied bins (1 for k <= 1).
std::size_t kld_sample_bound(std::size_t bins, double epsilon, double z_quantile);

struct ParticleFilterOptions {
  // The particle count; with KLD-sampling the least count a resampling may give.
  int num_particles = 500;
  // Resample when ESS < resample_ess_fraction * N; 1 resamples after every update.
  double resample_ess_fraction = 0.5;
  // The estimate averages the ceil(fraction * N) highest-weight particles (and any tied with
  // the last of them); 1 is the weighted mean of the whole set.
  double estimate_top_fraction = 1.0;
  AugmentedMclOptions augmented;
  KldSamplingOptions kld;
  // Threads that weigh the particles in update(): 0 = all cores, 1 = the caller's thread only,
  // at most kMaxThreads. The results do not depend on it.
  int num_threads = 0;
  static constexpr int kMaxThreads = 256;

  void check() const;  // throws std::invalid_argument with the reason
};

// Effective sample size 1 / sum(w_i^2) of normalised weights.
double effective_sample_size(const std::vector<Particle>& particles);

// Low-variance resampling (PR table 4.4): `count` indices into `weights` (normalised), drawn
// with one random offset, so particle i is chosen floor(count * w_i) or ceil(count * w_i) times.
std::vector<std::size_t> low_variance_resample(const std::vector<double>& weights, std::size_t count, Rng& rng);

// Weighted mean of the highest-weight particles (see ParticleFilterOptions), heading by circular
// mean. Precondition: particles is not empty.
Pose2 estimate_pose(const std::vector<Particle>& particles, double top_fraction);
// ... with the per-particle part (sines, cosines) on `loop`'s threads: the same bits.
Pose2 estimate_pose(const std::vector<Particle>& particles, double top_fraction, const ParallelLoop& loop);

// Draws one pose; used for augmented-MCL injection and spread initialisation.
using PoseSampler = std::function<Pose2(Rng&)>;

// Uniform over the free cells (log-odds < 0) of a map, uniform heading; throws
// std::invalid_argument when the map has no free cell.
PoseSampler free_space_sampler(const OccupancyGrid& map);

// Per-update choices for a filter that has not converged (global localization):
//  - adaptive tempering: the measurement's log-likelihood is multiplied by the largest
//    beta in [0, 1] that keeps the effective sample size of the new weights at least
//    min(min_effective_particles, max_target_fraction * N) (bisection on beta), so one scan
//    cannot hand all the weight to the single luckiest particle of a sparse spread; the rest
//    of the evidence comes with the next scans (tempered SMC: Del Moral, Doucet & Jasra,
//    "Sequential Monte Carlo samplers", JRSS B 68(3), 2006; adaptive choice of beta by the ESS:
//    Jasra et al., Scand. J. Stat. 38(1), 2011). 0: off (beta = 1).
//  - roughening (Gordon, Salmond & Smith, IEE Proc. F 140(2), 1993): independent Gaussian
//    jitter on each resampled (not injected) particle, so copies of one particle spread out
//    again even while the robot stands still and the action model adds no noise.
struct FilterUpdateControl {
  double min_effective_particles = 0.0;
  double max_target_fraction = 0.5;
  double roughen_xy_m = 0.0;
  double roughen_theta_rad = 0.0;
};

class ParticleFilter {
 public:
  ParticleFilter(ParticleFilterOptions options, uint64_t seed);

  // All particles at `mean` plus independent Gaussian noise (standard deviations may be 0).
  void initialize_gaussian(const Pose2& mean, double x_std_m, double y_std_m, double theta_std_rad);
  // Every particle drawn from `sampler` (e.g. free_space_sampler: global localization).
  void initialize_from(const PoseSampler& sampler);
  // Exactly these poses, equally weighted (any count in [1, kMaxParticles]; later resamplings
  // return to the options' count, or KLD's). Throws std::invalid_argument for a bad count.
  void initialize_poses(const std::vector<Pose2>& poses);

  // Moves each particle by one draw of the action model.
  void predict(const OdometryMotion& motion, const OdometryActionModel& model);

  // Replaces each particle's pose by move(pose) (a proposal's move; parents and weights kept).
  void move_particles(const std::function<Pose2(const Pose2&)>& move);
  // Moves the whole set rigidly: every pose (and parent) p becomes correction ∘ p (a pose graph's
  // correction of the map frame after a loop closure).
  void transform_particles(const Pose2& correction);

  struct UpdateResult {
    double effective_sample_size = 0.0;  // after weighting, before any resampling
    double tempering = 1.0;              // the beta applied (1 unless FilterUpdateControl tempers)
    bool resampled = false;
    std::size_t injected = 0;  // particles replaced by augmented MCL
    bool degenerate = false;   // no particle had a finite weight: weights reset
  };
  // Multiplies each weight by exp(beta * log_weight(pose)) (beta = 1 unless `control` tempers),
  // estimates, then resamples when the ESS is low, when augmented MCL injects, or when the set
  // is larger than the options allow. `likelihood_normalizer` > 0 turns a log weight into the
  // measurement quality that augmented MCL averages, exp(log_weight / likelihood_normalizer)
  // (e.g. the tempered per-ray mean; beta does not enter it); `injector` is required when
  // augmented MCL is enabled. `log_weight` is called once per particle, concurrently from up to
  // options().num_threads threads: it must be safe to call from several threads at once (read
  // shared state only) and depend on its argument alone.
  UpdateResult update(const std::function<double(const Pose2&)>& log_weight, double likelihood_normalizer,
                      const PoseSampler* injector, const FilterUpdateControl& control = {});

  // The estimate of the last update (or of the set, if nothing has been weighted since).
  Pose2 estimate() const { return estimate_; }
  const std::vector<Particle>& particles() const { return particles_; }
  // The set as the last update weighted it, before any resampling and injection (the set the
  // estimate was taken from); particles() when nothing has been resampled since.
  const std::vector<Particle>& weighted_particles() const { return resampled_ ? weighted_ : particles_; }
  const ParticleFilterOptions& options() const { return options_; }
  double w_slow() const { return w_slow_; }
  double w_fast() const { return w_fast_; }

 private:
  // estimate_ from particles_; the weight order is recomputed when the weights changed.
  void reestimate(bool weights_changed);
  void resample(const PoseSampler* injector, double inject_probability, UpdateResult& result);
  // The indices KLD-sampling draws (multinomial, one at a time, until Fox's bound is met).
  std::vector<std::size_t> kld_resample_indices(const std::vector<double>& weights);

  ParticleFilterOptions options_;
  ParallelLoop loop_;
  Rng rng_;
  std::vector<Particle> particles_;
  std::vector<Particle> weighted_;  // the weighted set before the last resampling
  bool resampled_ = false;          // weighted_ is current
  double roughen_xy_m_ = 0.0;       // this update's FilterUpdateControl, for resample()
  double roughen_theta_rad_ = 0.0;
  Pose2 estimate_;
  std::vector<std::size_t> order_;  // particles_ by weight (estimate_pose's order), while valid
  bool order_valid_ = false;
  double w_slow_ = 0.0;
  double w_fast_ = 0.0;
};

}  // namespace botlab::slam
