// The particle filter's threads change nothing: the SSE2 likelihood sum equals the plain loop
// bit for bit, the parallel loop covers every index once, and a filter run over a synthetic log
// gives bit-identical particles, weights and estimates with 1, 2 and all threads.
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "botlab/slam/action_model.hpp"
#include "botlab/slam/parallel_loop.hpp"
#include "botlab/slam/particle_filter.hpp"
#include "botlab/slam/sensor_model.hpp"

namespace botlab::slam {
namespace {

// A 4 m x 3 m room at 5 cm, walls on its border cells, with a pillar off centre (no symmetry).
OccupancyGrid room() {
  OccupancyGrid grid(80, 60, 0.05, {-2.0, -1.5});
  for (int x = 0; x < 80; ++x) {
    grid.set_log_odds({x, 0}, 60);
    grid.set_log_odds({x, 59}, 60);
  }
  for (int y = 0; y < 60; ++y) {
    grid.set_log_odds({0, y}, 60);
    grid.set_log_odds({79, y}, 60);
  }
  for (int y = 36; y < 44; ++y) {
    for (int x = 55; x < 63; ++x) grid.set_log_odds({x, y}, 60);
  }
  for (int y = 1; y < 59; ++y) {
    for (int x = 1; x < 79; ++x) {
      if (grid.log_odds({x, y}) == 0) grid.set_log_odds({x, y}, -40);
    }
  }
  return grid;
}

// Endpoints (robot frame) of `rays` rays from `pose`, marched 1 cm at a time to the first
// occupied cell (rays that leave the map or exceed 5 m are dropped, as non-hits are).
std::vector<Point2> scan_endpoints(const OccupancyGrid& map, const Pose2& pose, int rays) {
  std::vector<Point2> out;
  for (int k = 0; k < rays; ++k) {
    const double a = pose.theta + 2.0 * kPi * k / rays;
    for (double r = 0.05; r < 5.0; r += 0.01) {
      const Point2 w{pose.x + r * std::cos(a), pose.y + r * std::sin(a)};
      const CellIndex c = map.world_to_cell(w);
      if (!map.contains(c)) break;
      if (map.log_odds(c) > 0) {
        out.push_back(pose.inverse().transform(w));
        break;
      }
    }
  }
  return out;
}

void expect_same_bits(double a, double b, const char* what, std::size_t i) {
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << what << " " << i << ": " << a << " vs " << b;
}

TEST(LikelihoodField, VectorSumEqualsThePlainLoopBitForBit) {
  const OccupancyGrid map = room();
  for (const LikelihoodFieldKind kind : {LikelihoodFieldKind::kCellCentres, LikelihoodFieldKind::kObservedFaces}) {
    SensorModelOptions o;
    o.field = kind;
    LikelihoodField field(o);
    field.rebuild(map);
    Rng rng(5);
    for (int trial = 0; trial < 200; ++trial) {
      // Poses inside the room and beyond its edges, so some endpoints fall outside the table.
      const Pose2 pose{rng.uniform(-2.6, 2.6), rng.uniform(-2.0, 2.0), rng.uniform(-kPi, kPi)};
      std::vector<Point2> endpoints = scan_endpoints(map, {0.3, -0.2, 0.4}, 181 + trial % 2);  // odd and even
      if (trial % 7 == 0) endpoints.push_back({std::nan(""), 0.5});
      if (trial % 11 == 0) endpoints.push_back({std::numeric_limits<double>::infinity(), 0.0});
      if (trial % 13 == 0) endpoints.push_back({-1e6, 1e6});
      const double vector_sum = field.sum_log_likelihood(endpoints, pose);
      const double plain_sum = field.sum_log_likelihood_scalar(endpoints, pose);
      expect_same_bits(vector_sum, plain_sum, "trial", static_cast<std::size_t>(trial));
    }
    // The plain loop is the per-endpoint lookup, summed in order.
    const Pose2 pose{0.3, -0.2, 0.4};
    const std::vector<Point2> endpoints = scan_endpoints(map, pose, 90);
    double by_point = 0.0;
    for (const Point2& p : endpoints) by_point += field.log_likelihood_at(pose.transform(p));
    EXPECT_NEAR(field.sum_log_likelihood(endpoints, pose), by_point, 1e-9 * std::abs(by_point));
  }
}

TEST(LikelihoodField, ShiftedSumsEqualTheSumAtEachShiftedPose) {
  const OccupancyGrid map = room();
  for (const bool bilinear : {true, false}) {
    SensorModelOptions o;
    o.bilinear = bilinear;
    LikelihoodField field(o);
    field.rebuild(map);
    const double cell = map.meters_per_cell();
    Rng rng(9);
    for (int trial = 0; trial < 40; ++trial) {
      // Centres inside the room and near or past its edges: some shifts move endpoints off the table.
      const Pose2 centre{rng.uniform(-2.8, 2.8), rng.uniform(-2.2, 2.2), rng.uniform(-kPi, kPi)};
      std::vector<Point2> endpoints = scan_endpoints(map, {0.3, -0.2, 0.4}, 91 + trial % 3);
      if (trial % 5 == 0) endpoints.push_back({std::nan(""), 0.5});
      if (trial % 7 == 0) endpoints.push_back({-1e6, 1e6});
      // Windows of 3-9 shifts a side, and 23 (the vector kernel's full lanes and masked tails).
      const int half = trial % 8 == 7 ? 11 : 1 + trial % 4, step = 1 + trial % 3;
      std::vector<double> scores;
      field.sum_log_likelihood_shifts(endpoints, centre, half, step, scores);
      ASSERT_EQ(scores.size(), static_cast<std::size_t>((2 * half + 1) * (2 * half + 1)));
      for (int iy = -half; iy <= half; ++iy) {
        for (int ix = -half; ix <= half; ++ix) {
          const Pose2 pose{centre.x + ix * step * cell, centre.y + iy * step * cell, centre.theta};
          const double expected = field.sum_log_likelihood(endpoints, pose);
          const double got = scores[static_cast<std::size_t>((iy + half) * (2 * half + 1) + ix + half)];
          EXPECT_NEAR(got, expected, 1e-9 * (1.0 + std::abs(expected)))
              << "bilinear " << bilinear << " trial " << trial << " shift " << ix << "," << iy;
        }
      }
    }
  }
}

TEST(ParallelLoop, CoversEveryIndexOnceForAnyThreadCount) {
  EXPECT_THROW(ParallelLoop(-1), std::invalid_argument);
  EXPECT_EQ(ParallelLoop(1).num_threads(), 1);
  EXPECT_EQ(ParallelLoop(2).num_threads(), 2);
  EXPECT_GE(ParallelLoop(0).num_threads(), 1);
  for (const int threads : {0, 1, 2, 3}) {
    const ParallelLoop loop(threads);
    for (const std::size_t n : {0u, 1u, 63u, 64u, 65u, 1000u, 10007u}) {
      for (const std::size_t grain : {0u, 1u, 64u, 5000u}) {
        std::vector<int> visits(n, 0);
        loop.run(n, grain, [&](std::size_t begin, std::size_t end) {
          ASSERT_LE(begin, end);
          ASSERT_LE(end, n);
          for (std::size_t i = begin; i < end; ++i) ++visits[i];  // disjoint ranges: no race
        });
        for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(visits[i], 1) << threads << " threads, n " << n << ", i " << i;
      }
    }
  }
}

TEST(ParallelLoop, NeverRunsOnMoreThreadsThanAsked) {
  // Counts the distinct threads that ran ranges of a long loop in a two-thread arena: at most
  // two (TBB may keep all the work on one on a busy machine).
  const ParallelLoop loop(2);
  std::mutex m;
  std::set<std::thread::id> ids;
  loop.run(1 << 16, 1, [&](std::size_t, std::size_t) {
    const std::lock_guard<std::mutex> lock(m);
    ids.insert(std::this_thread::get_id());
  });
  EXPECT_GE(ids.size(), 1u);
  EXPECT_LE(ids.size(), 2u);
}

TEST(ParticleFilterOptions, ThreadCountIsChecked) {
  ParticleFilterOptions o;
  o.num_threads = -1;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o.num_threads = ParticleFilterOptions::kMaxThreads + 1;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o.num_threads = 0;
  EXPECT_NO_THROW(o.check());
}

struct FilterRun {
  std::vector<Particle> particles;  // after every step, all steps concatenated
  std::vector<Pose2> estimates;
  std::vector<ParticleFilter::UpdateResult> results;
};

// Localization in the room along a loop with biased odometry: predict, weigh, resample. With
// `global`, the filter starts over the free space with KLD-sampling, tempering and roughening;
// otherwise near the truth with augmented MCL (its injector draws from the sequential Rng).
FilterRun run_filter(int threads, bool global) {
  const OccupancyGrid map = room();
  SensorModelOptions so;
  LikelihoodField field(so);
  field.rebuild(map);
  const SensorModel sensor(so);
  ActionModelOptions ao;
  const OdometryActionModel action(ao);
  ParticleFilterOptions fo;
  fo.num_particles = global ? 1500 : 2000;
  fo.num_threads = threads;
  fo.estimate_top_fraction = 0.3;
  fo.augmented.enabled = !global;
  fo.kld.enabled = global;
  fo.kld.max_particles = 6000;
  ParticleFilter filter(fo, 42);
  const PoseSampler injector = free_space_sampler(map);
  auto truth = [](int k) {
    const double a = 0.15 * k;
    return Pose2{0.9 * std::cos(a) - 0.6, 0.6 * std::sin(a), wrap_angle(a + kPi / 2)};
  };
  if (global) {
    filter.initialize_from(injector);
  } else {
    filter.initialize_gaussian(truth(0), 0.1, 0.1, 0.05);
  }
  FilterUpdateControl control;
  if (global) {
    control.min_effective_particles = 300;
    control.roughen_xy_m = 0.02;
    control.roughen_theta_rad = 0.01;
  }
  FilterRun run;
  for (int k = 1; k <= 25; ++k) {
    const Pose2 biased_from{truth(k - 1).x * 1.03, truth(k - 1).y, truth(k - 1).theta};
    const Pose2 biased_to{truth(k).x * 1.03, truth(k).y, truth(k).theta + 0.01};
    filter.predict(decompose_motion(biased_from, biased_to, ao.min_trans_for_heading_m), action);
    const std::vector<Point2> endpoints = scan_endpoints(map, truth(k), 240);
    const double normalizer = so.log_likelihood_scale * static_cast<double>(endpoints.size());
    run.results.push_back(filter.update([&](const Pose2& pose) { return sensor.log_weight(field, endpoints, pose); },
                                        normalizer, &injector, control));
    run.estimates.push_back(filter.estimate());
    run.particles.insert(run.particles.end(), filter.particles().begin(), filter.particles().end());
    run.particles.insert(run.particles.end(), filter.weighted_particles().begin(), filter.weighted_particles().end());
  }
  return run;
}

void expect_identical(const FilterRun& a, const FilterRun& b) {
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    expect_same_bits(a.particles[i].pose.x, b.particles[i].pose.x, "x of particle", i);
    expect_same_bits(a.particles[i].pose.y, b.particles[i].pose.y, "y of particle", i);
    expect_same_bits(a.particles[i].pose.theta, b.particles[i].pose.theta, "theta of particle", i);
    expect_same_bits(a.particles[i].parent_pose.x, b.particles[i].parent_pose.x, "parent x of particle", i);
    expect_same_bits(a.particles[i].weight, b.particles[i].weight, "weight of particle", i);
    if (::testing::Test::HasFailure()) return;  // one difference is enough to read
  }
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  for (std::size_t k = 0; k < a.estimates.size(); ++k) {
    expect_same_bits(a.estimates[k].x, b.estimates[k].x, "estimate x at step", k);
    expect_same_bits(a.estimates[k].y, b.estimates[k].y, "estimate y at step", k);
    expect_same_bits(a.estimates[k].theta, b.estimates[k].theta, "estimate theta at step", k);
    expect_same_bits(a.results[k].effective_sample_size, b.results[k].effective_sample_size, "ESS at step", k);
    expect_same_bits(a.results[k].tempering, b.results[k].tempering, "tempering at step", k);
    EXPECT_EQ(a.results[k].resampled, b.results[k].resampled) << k;
    EXPECT_EQ(a.results[k].injected, b.results[k].injected) << k;
  }
}

TEST(ParticleFilter, TrackingIsBitIdenticalWithOneTwoAndAllThreads) {
  const FilterRun one = run_filter(1, false);
  // The run exercises what it claims to: it resamples and tracks the truth.
  std::size_t resamples = 0;
  for (const auto& r : one.results) resamples += r.resampled;
  EXPECT_GT(resamples, 0u);
  EXPECT_LT(std::hypot(one.estimates.back().x - (0.9 * std::cos(0.15 * 25) - 0.6),
                       one.estimates.back().y - 0.6 * std::sin(0.15 * 25)),
            0.1);
  expect_identical(one, run_filter(2, false));
  expect_identical(one, run_filter(0, false));
}

TEST(ParticleFilter, GlobalLocalizationIsBitIdenticalWithOneTwoAndAllThreads) {
  const FilterRun one = run_filter(1, true);
  double min_tempering = 1.0;
  for (const auto& r : one.results) min_tempering = std::min(min_tempering, r.tempering);
  EXPECT_LT(min_tempering, 1.0);  // tempering took part
  expect_identical(one, run_filter(2, true));
  expect_identical(one, run_filter(0, true));
}

}  // namespace
}  // namespace botlab::slam
