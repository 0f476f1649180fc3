// Global localization's parts: the convergence test (LocalizationConfidence), KLD-sampling,
// adaptive tempering and roughening in the particle filter, and the free-space spread.
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <gtest/gtest.h>

#include "botlab/slam/global_localization.hpp"
#include "botlab/slam/localization_confidence.hpp"
#include "botlab/slam/particle_filter.hpp"
#include "botlab/slam/sensor_model.hpp"
#include "tests/support/particle_clouds.hpp"

namespace botlab::slam {
namespace {

using test::cloud;
using test::joined;

TEST(MeasureCloud, TightCloudHasSmallSpreadAndAllItsWeightNear) {
  const Pose2 c{1.0, 2.0, 0.5};
  const CloudSpread s = measure_cloud(cloud(c, 0.01, 0.01, 2000, 1), c, 0.1, 0.1);
  EXPECT_NEAR(s.mean.x, 1.0, 0.002);
  EXPECT_NEAR(s.mean.theta, 0.5, 0.002);
  // Radial spread of a 2-D Gaussian: sqrt(2) sigma.
  EXPECT_NEAR(s.position_std_m, std::sqrt(2.0) * 0.01, 0.001);
  EXPECT_NEAR(s.heading_std_rad, 0.01, 0.001);
  EXPECT_DOUBLE_EQ(s.weight_near, 1.0);
  EXPECT_NEAR(s.near_position_std_m, s.position_std_m, 1e-9);
  EXPECT_EQ(s.particles, 2000u);
}

TEST(MeasureCloud, HeadingSpreadIsCircularAcrossPlusMinusPi) {
  const Pose2 c{0.0, 0.0, kPi};
  const CloudSpread s = measure_cloud(cloud(c, 0.01, 0.02, 2000, 2), c, 0.1, 0.1);
  EXPECT_NEAR(std::abs(s.mean.theta), kPi, 0.003);
  EXPECT_NEAR(s.heading_std_rad, 0.02, 0.002);  // not ~pi, as a linear std of +-pi values would be
  EXPECT_DOUBLE_EQ(s.weight_near, 1.0);
}

TEST(MeasureCloud, BimodalCloudHasLittleWeightNearItsMean) {
  const std::vector<Particle> two =
      joined(cloud({0.0, 0.0, 0.0}, 0.01, 0.01, 1000, 3), cloud({1.0, 0.0, 0.0}, 0.01, 0.01, 1000, 4));
  const CloudSpread s = measure_cloud(two, measure_cloud(two, {}, 0.1, 0.1).mean, 0.1, 0.1);
  EXPECT_NEAR(s.mean.x, 0.5, 0.01);
  EXPECT_NEAR(s.position_std_m, 0.5, 0.01);
  EXPECT_LT(s.weight_near, 0.01);
  // Near one of the modes: half the weight, and that half is tight.
  const CloudSpread at_one = measure_cloud(two, {0.0, 0.0, 0.0}, 0.1, 0.1);
  EXPECT_NEAR(at_one.weight_near, 0.5, 0.01);
  EXPECT_LT(at_one.near_position_std_m, 0.02);
}

TEST(MeasureCloud, WeightsCountAndAllZeroWeightsCountEqually) {
  std::vector<Particle> p =
      joined(cloud({0.0, 0.0, 0.0}, 0.0, 0.0, 1, 5, 0.9), cloud({1.0, 0.0, 0.0}, 0.0, 0.0, 1, 6, 0.1));
  EXPECT_NEAR(measure_cloud(p, {}, 0.1, 0.1).mean.x, 0.1, 1e-12);
  EXPECT_NEAR(measure_cloud(p, {}, 0.1, 0.1).weight_near, 0.9, 1e-12);
  for (Particle& q : p) q.weight = 0.0;
  EXPECT_NEAR(measure_cloud(p, {}, 0.1, 0.1).mean.x, 0.5, 1e-12);
}

TEST(MeasureCloud, OppositeHeadingsHaveAHugeCircularSpread) {
  std::vector<Particle> p = joined(cloud({0.0, 0.0, 0.0}, 0.0, 0.0, 1, 7), cloud({0.0, 0.0, kPi}, 0.0, 0.0, 1, 8));
  EXPECT_GT(measure_cloud(p, {}, 0.1, 0.1).heading_std_rad, 5.0);  // R ~ 1e-16 (rounding), not 0
}

TEST(LocalizationConfidence, TightCloudBecomesConfidentAfterExactlyTheConfirmScans) {
  LocalizationConfidenceOptions o;
  o.scans_to_confirm = 3;
  LocalizationConfidence test(o);
  const Pose2 c{0.3, -0.2, 1.0};
  const std::vector<Particle> tight = cloud(c, 0.01, 0.01, 500, 9);
  EXPECT_FALSE(test.update(tight, c).confident);
  EXPECT_TRUE(test.status().passed);
  EXPECT_FALSE(test.update(tight, c).confident);
  const ConfidenceStatus& s = test.update(tight, c);
  EXPECT_TRUE(s.confident);
  EXPECT_TRUE(s.became_confident);
  EXPECT_FALSE(test.update(tight, c).became_confident);  // said once
  EXPECT_TRUE(test.status().confident);
  EXPECT_EQ(test.status().scans, 4u);
}

TEST(LocalizationConfidence, SpreadCloudIsNeverConfident) {
  LocalizationConfidence test;
  const Pose2 c{0.0, 0.0, 0.0};
  for (uint64_t i = 0; i < 20; ++i) {
    const std::vector<Particle> wide = cloud(c, 0.5, 1.0, 500, 10 + i);
    EXPECT_FALSE(test.update(wide, measure_cloud(wide, c, 0.1, 0.1).mean).confident);
  }
}

TEST(LocalizationConfidence, BimodalCloudIsNotConfidentWhereverTheEstimateIs) {
  // Two tight modes (a symmetric room), 80/20: neither the mean nor the heavier mode holds 95%.
  const std::vector<Particle> two =
      joined(cloud({0.0, 0.0, 0.0}, 0.01, 0.01, 800, 30), cloud({2.0, 1.0, kPi}, 0.01, 0.01, 200, 31));
  for (const Pose2& estimate : {measure_cloud(two, {}, 0.1, 0.1).mean, Pose2{0.0, 0.0, 0.0}}) {
    LocalizationConfidence test;
    for (int i = 0; i < 10; ++i) EXPECT_FALSE(test.update(two, estimate).confident);
  }
  // A 2% remnant of the other mode does not hold it back (the weight test's limit is 95%).
  const std::vector<Particle> mostly =
      joined(cloud({0.0, 0.0, 0.0}, 0.01, 0.01, 980, 32), cloud({2.0, 1.0, kPi}, 0.01, 0.01, 20, 33));
  LocalizationConfidence test;
  for (int i = 0; i < 3; ++i) test.update(mostly, {0.0, 0.0, 0.0});
  EXPECT_TRUE(test.status().confident);
}

TEST(LocalizationConfidence, OneBadScanDoesNotLoseConfidenceButScansToLoseInARowDo) {
  LocalizationConfidenceOptions o;
  o.scans_to_confirm = 2;
  o.scans_to_lose = 3;
  LocalizationConfidence test(o);
  const Pose2 c{0.0, 0.0, 0.0};
  const std::vector<Particle> tight = cloud(c, 0.01, 0.01, 500, 40);
  const std::vector<Particle> wide = cloud(c, 1.0, 2.0, 500, 41);
  test.update(tight, c);
  ASSERT_TRUE(test.update(tight, c).confident);
  EXPECT_TRUE(test.update(wide, c).confident);
  EXPECT_TRUE(test.update(tight, c).confident);  // the streak starts again
  EXPECT_TRUE(test.update(wide, c).confident);
  EXPECT_TRUE(test.update(wide, c).confident);
  const ConfidenceStatus& s = test.update(wide, c);
  EXPECT_FALSE(s.confident);
  EXPECT_TRUE(s.lost_confidence);
  EXPECT_FALSE(test.update(wide, c).lost_confidence);  // said once
}

TEST(LocalizationConfidence, KeepTestIsLooserThanTheConfirmTest) {
  LocalizationConfidenceOptions o;
  o.scans_to_confirm = 1;
  LocalizationConfidence test(o);
  const Pose2 c{0.0, 0.0, 0.0};
  // 88% near: not enough to become confident (95%), enough to stay so (80%).
  const std::vector<Particle> most = joined(cloud(c, 0.01, 0.01, 880, 50), cloud({1.0, 1.0, 0.0}, 0.01, 0.01, 120, 51));
  EXPECT_FALSE(test.update(most, c).confident);
  ASSERT_TRUE(test.update(cloud(c, 0.01, 0.01, 1000, 52), c).confident);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(test.update(most, c).confident);
}

TEST(LocalizationConfidence, ATightCloudTheScansDoNotFitIsAMismatchNotConfidence) {
  LocalizationConfidenceOptions o;  // min fit 0.95, keep 0.9, 3 scans
  LocalizationConfidence test(o);
  const Pose2 c{0.0, 0.0, 0.0};
  const std::vector<Particle> tight = cloud(c, 0.01, 0.01, 500, 60);
  EXPECT_FALSE(test.update(tight, c, 0.5).confident);
  EXPECT_FALSE(test.update(tight, c, 0.5).mismatch);
  const ConfidenceStatus& s = test.update(tight, c, 0.5);
  EXPECT_FALSE(s.confident);
  EXPECT_TRUE(s.mismatch);
  // Fitting scans: confident; then three misfits lose it, and flag the mismatch.
  for (int i = 0; i < 3; ++i) test.update(tight, c, 1.0);
  ASSERT_TRUE(test.status().confident);
  test.update(tight, c, 0.6);
  test.update(tight, c, 0.6);
  const ConfidenceStatus& lost = test.update(tight, c, 0.6);
  EXPECT_TRUE(lost.lost_confidence);
  EXPECT_TRUE(lost.mismatch);
}

TEST(LocalizationConfidence, OptionsAreChecked) {
  auto bad = [](auto edit) {
    LocalizationConfidenceOptions o;
    edit(o);
    EXPECT_THROW(o.check(), std::invalid_argument);
    EXPECT_THROW(LocalizationConfidence{o}, std::invalid_argument);
  };
  bad([](LocalizationConfidenceOptions& o) { o.max_position_std_m = 0.0; });
  bad([](LocalizationConfidenceOptions& o) { o.near_heading_rad = 4.0; });
  bad([](LocalizationConfidenceOptions& o) { o.min_weight_near = 1.5; });
  bad([](LocalizationConfidenceOptions& o) { o.min_weight_near_to_keep = 0.99; });
  bad([](LocalizationConfidenceOptions& o) { o.lose_factor = 0.5; });
  bad([](LocalizationConfidenceOptions& o) { o.scans_to_confirm = 0; });
  bad([](LocalizationConfidenceOptions& o) { o.min_fit_fraction_to_keep = 0.99; });
  EXPECT_NO_THROW(LocalizationConfidenceOptions{}.check());
}

TEST(KldSampleBound, FollowsFoxsFormula) {
  EXPECT_EQ(kld_sample_bound(0, 0.05, 2.326), 1u);
  EXPECT_EQ(kld_sample_bound(1, 0.05, 2.326), 1u);
  // k = 100: (99 / 0.1) * (1 - 2/891 + sqrt(2/891) * 2.326)^3 = 1346.4...
  EXPECT_EQ(kld_sample_bound(100, 0.05, 2.326), 1347u);
  std::size_t previous = 0;
  for (std::size_t k = 2; k < 5000; k += 97) {
    const std::size_t n = kld_sample_bound(k, 0.05, 2.326);
    EXPECT_GT(n, previous);
    EXPECT_GT(static_cast<double>(n), (static_cast<double>(k) - 1.0) / 0.1);  // above the chi-square mean
    previous = n;
  }
  EXPECT_GT(kld_sample_bound(100, 0.01, 2.326), kld_sample_bound(100, 0.05, 2.326));  // tighter bound, more samples
}

ParticleFilterOptions kld_options() {
  ParticleFilterOptions o;
  o.num_particles = 100;
  o.resample_ess_fraction = 1.0;  // resample after every update
  o.kld.enabled = true;
  o.kld.max_particles = 20000;
  return o;
}

std::vector<Pose2> poses_of(const std::vector<Particle>& particles) {
  std::vector<Pose2> out;
  for (const Particle& p : particles) out.push_back(p.pose);
  return out;
}

TEST(KldSampling, ConvergedCloudShrinksToTheLeastCount) {
  // Inside one 0.2 m x 0.2 m x 0.2 rad bin (x, y in [0, 0.2), heading bin [0.058, 0.258)).
  ParticleFilter f(kld_options(), 1);
  f.initialize_poses(poses_of(cloud({0.1, 0.1, 0.158}, 0.01, 0.01, 5000, 70)));
  ASSERT_EQ(f.particles().size(), 5000u);
  EXPECT_TRUE(f.update([](const Pose2&) { return 0.0; }, 0.0, nullptr).resampled);
  EXPECT_EQ(f.particles().size(), 100u);  // one bin: the bound is 1, the least count wins
  // Straddling bin edges (around the origin: 2 x 2 x 2 bins) it is at most the bound for 8 bins.
  ParticleFilter g(kld_options(), 1);
  g.initialize_poses(poses_of(cloud({0.0, 0.0, 0.058}, 0.01, 0.01, 5000, 70)));
  g.update([](const Pose2&) { return 0.0; }, 0.0, nullptr);
  EXPECT_GE(g.particles().size(), 100u);
  EXPECT_LE(g.particles().size(), kld_sample_bound(8, 0.05, 2.326));
  EXPECT_EQ(f.weighted_particles().size(), 5000u);
}

TEST(KldSampling, SpreadCloudKeepsManyAndABandInBetween) {
  Rng rng(71);
  std::vector<Pose2> poses;
  for (int i = 0; i < 20000; ++i) poses.push_back({rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)});
  ParticleFilter flat(kld_options(), 2);
  flat.initialize_poses(poses);
  flat.update([](const Pose2&) { return 0.0; }, 0.0, nullptr);
  // 10 m x 10 m x 2 pi is 80000 bins: nearly every draw opens a bin, the bound passes the cap.
  EXPECT_EQ(flat.particles().size(), 20000u);
  ParticleFilter band(kld_options(), 2);
  band.initialize_poses(poses);
  band.update([](const Pose2& p) { return -50.0 * p.x * p.x; }, 0.0, nullptr);  // |x| below ~0.2 m
  // About 2 x 50 x 32 = 3200 bins hold the weight: thousands of particles, fewer than the cap.
  EXPECT_GT(band.particles().size(), 2000u);
  EXPECT_LT(band.particles().size(), 20000u);
}

TEST(KldSampling, OptionsAreChecked) {
  ParticleFilterOptions o = kld_options();
  o.kld.max_particles = 50;  // below num_particles
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = kld_options();
  o.kld.epsilon = 0.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = kld_options();
  o.kld.bin_size_rad = -1.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
}

TEST(AdaptiveTempering, KeepsTheEffectiveSampleSizeAtTheTarget) {
  ParticleFilterOptions o;
  o.num_particles = 2000;
  o.resample_ess_fraction = 0.0;  // never resample: look at the weights
  auto sharp = [](const Pose2& p) { return -5000.0 * (p.x * p.x + p.y * p.y); };
  ParticleFilter plain(o, 3), tempered(o, 3);
  plain.initialize_gaussian({}, 0.5, 0.5, 0.0);
  tempered.initialize_gaussian({}, 0.5, 0.5, 0.0);
  const auto a = plain.update(sharp, 0.0, nullptr);
  EXPECT_LT(a.effective_sample_size, 20.0);
  EXPECT_DOUBLE_EQ(a.tempering, 1.0);
  FilterUpdateControl control;
  control.min_effective_particles = 200.0;
  const auto b = tempered.update(sharp, 0.0, nullptr, control);
  EXPECT_LT(b.tempering, 0.1);
  EXPECT_NEAR(b.effective_sample_size, 200.0, 2.0);
  // The target is capped at max_target_fraction of the particles.
  ParticleFilter capped(o, 3);
  capped.initialize_gaussian({}, 0.5, 0.5, 0.0);
  control.min_effective_particles = 5000.0;
  control.max_target_fraction = 0.1;
  EXPECT_NEAR(capped.update(sharp, 0.0, nullptr, control).effective_sample_size, 200.0, 2.0);
  // A likelihood that keeps the ESS anyway is applied in full.
  ParticleFilter mild(o, 3);
  mild.initialize_gaussian({}, 0.5, 0.5, 0.0);
  control.min_effective_particles = 100.0;
  EXPECT_DOUBLE_EQ(mild.update([](const Pose2& p) { return -0.1 * p.x; }, 0.0, nullptr, control).tempering, 1.0);
}

TEST(Roughening, CopiesOfOneParticleSpreadByTheRougheningStd) {
  ParticleFilterOptions o;
  o.num_particles = 4000;
  ParticleFilter f(o, 4);
  std::vector<Pose2> poses(4000, Pose2{1.0, 1.0, 0.0});
  poses[17] = {0.0, 0.0, 0.5};
  f.initialize_poses(poses);
  FilterUpdateControl control;
  control.roughen_xy_m = 0.02;
  control.roughen_theta_rad = 0.03;
  // Only particle 17 has any weight: every resampled particle is a copy of it, jittered.
  const auto r = f.update([](const Pose2& p) { return p.x == 0.0 ? 0.0 : -1e9; }, 0.0, nullptr, control);
  ASSERT_TRUE(r.resampled);
  const CloudSpread s = measure_cloud(f.particles(), {0.0, 0.0, 0.5}, 0.2, 0.2);
  EXPECT_NEAR(s.mean.x, 0.0, 0.002);
  EXPECT_NEAR(s.mean.theta, 0.5, 0.003);
  EXPECT_NEAR(s.position_std_m, std::sqrt(2.0) * 0.02, 0.002);
  EXPECT_NEAR(s.heading_std_rad, 0.03, 0.002);
  // The weighted set before resampling is still there, unjittered.
  EXPECT_EQ(f.weighted_particles().size(), 4000u);
  EXPECT_DOUBLE_EQ(f.weighted_particles()[17].weight, 1.0);
}

// A 2 m x 1 m room (walls on the border cells) of 0.1 m cells, free inside, with unknown cells
// at x >= 1.5 m.
OccupancyGrid room() {
  OccupancyGrid g(20, 10, 0.1);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 20; ++x) {
      const bool wall = x == 0 || y == 0 || x == 19 || y == 9;
      g.set_log_odds({x, y}, static_cast<CellOdds>(wall ? 100 : (x >= 15 ? 0 : -50)));
    }
  }
  return g;
}

TEST(FreeSpace, HoldsTheFreeCellsClearOfObstacles) {
  const OccupancyGrid map = room();
  SensorModelOptions so;
  LikelihoodField field(so);
  field.rebuild(map);
  // Free cells: x 1..14, y 1..8 (unknown x >= 15 excluded): 14 x 8.
  EXPECT_EQ(FreeSpace(map, field, 0.0).num_cells(), 112u);
  // 0.15 m from the walls' centres: the cells next to a wall (0.1 m away) go.
  const FreeSpace clear(map, field, 0.15);
  EXPECT_EQ(clear.num_cells(), 13u * 6u);
  for (const CellIndex& c : clear.cells()) {
    EXPECT_GE(c.x, 2);
    EXPECT_LE(c.y, 7);
  }
  EXPECT_THROW(FreeSpace(map, field, 0.45), std::invalid_argument);  // nothing is 0.45 m clear
}

TEST(FreeSpace, StratifiedSpreadGivesEveryCellItsShareWithEvenHeadings) {
  const OccupancyGrid map = room();
  LikelihoodField field{SensorModelOptions{}};
  field.rebuild(map);
  const FreeSpace space(map, field, 0.15);
  Rng rng(5);
  const std::size_t n = 78 * 10 + 39;  // 10.5 per cell
  const std::vector<Pose2> poses = space.spread(n, true, rng);
  ASSERT_EQ(poses.size(), n);
  std::map<std::pair<int, int>, std::vector<double>> per_cell;
  for (const Pose2& p : poses) {
    const CellIndex c = map.world_to_cell({p.x, p.y});
    ASSERT_TRUE(std::find(space.cells().begin(), space.cells().end(), c) != space.cells().end());
    per_cell[{c.x, c.y}].push_back(p.theta);
  }
  EXPECT_EQ(per_cell.size(), 78u);
  for (auto& [cell, headings] : per_cell) {
    EXPECT_TRUE(headings.size() == 10u || headings.size() == 11u) << headings.size();
    std::sort(headings.begin(), headings.end());
    const double step = 2.0 * kPi / static_cast<double>(headings.size());
    for (std::size_t i = 1; i < headings.size(); ++i) EXPECT_NEAR(headings[i] - headings[i - 1], step, 1e-9);
  }
  // Fewer particles than cells: no cell twice.
  Rng rng2(6);
  std::map<std::pair<int, int>, int> seen;
  for (const Pose2& p : space.spread(40, true, rng2)) {
    const CellIndex c = map.world_to_cell({p.x, p.y});
    EXPECT_EQ(++seen[std::make_pair(c.x, c.y)], 1);
  }
  // Deterministic for a seed.
  Rng a(7), b(7);
  const std::vector<Pose2> pa = space.spread(100, true, a), pb = space.spread(100, true, b);
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i].x, pb[i].x);
}

TEST(GlobalLocalizationOptions, AreChecked) {
  GlobalLocalizationOptions o;
  EXPECT_NO_THROW(o.check());
  o.initial_particles = 0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.max_ess_fraction = 0.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.roughen_xy_m = -0.1;
  EXPECT_THROW(o.check(), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::slam
