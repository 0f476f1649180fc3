// Global localization's hypotheses (issue 17): the particle set's modes (pose_hypotheses), the
// map searched for look-alike places (look_alikes), the tracker that adds particles at rivals
// (hypothesis_tracker), and the confidence test's place and mode conditions.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "botlab/slam/global_localization.hpp"
#include "botlab/slam/hypothesis_tracker.hpp"
#include "botlab/slam/localization_confidence.hpp"
#include "botlab/slam/look_alikes.hpp"
#include "botlab/slam/pose_hypotheses.hpp"
#include "botlab/slam/sensor_model.hpp"
#include "tests/support/particle_clouds.hpp"

namespace botlab::slam {
namespace {

using test::cloud;
using test::joined;

TEST(PoseHypotheses, TwoPlacesAreTwoModesWithTheirWeights) {
  const std::vector<Particle> set =
      joined(cloud({0.0, 0.0, 0.0}, 0.02, 0.02, 700, 1), cloud({2.0, 1.0, kPi / 2}, 0.02, 0.02, 300, 2));
  const std::vector<PoseHypothesis> h = cluster_particles(set, {});
  ASSERT_EQ(h.size(), 2u);
  EXPECT_NEAR(h[0].weight, 0.7, 1e-9);
  EXPECT_NEAR(h[1].weight, 0.3, 1e-9);
  EXPECT_EQ(h[0].particles, 700u);
  EXPECT_NEAR(h[0].pose.x, 0.0, 0.005);
  EXPECT_NEAR(h[1].pose.x, 2.0, 0.005);
  EXPECT_NEAR(h[1].pose.theta, kPi / 2, 0.005);
  EXPECT_NEAR(h[0].position_std_m, std::sqrt(2.0) * 0.02, 0.003);
  EXPECT_NEAR(h[1].heading_std_rad, 0.02, 0.003);
}

TEST(PoseHypotheses, WeightsDecideTheOrderNotTheCounts) {
  const std::vector<Particle> set = joined(cloud({0.0, 0.0, 0.0}, 0.02, 0.02, 100, 3, 0.8 / 100),
                                           cloud({3.0, 0.0, 0.0}, 0.02, 0.02, 900, 4, 0.2 / 900));
  const std::vector<PoseHypothesis> h = cluster_particles(set, {});
  ASSERT_EQ(h.size(), 2u);
  EXPECT_NEAR(h[0].pose.x, 0.0, 0.01);
  EXPECT_NEAR(h[0].weight, 0.8, 1e-9);
}

TEST(PoseHypotheses, AModeAcrossPlusMinusPiIsOneMode) {
  const std::vector<Particle> h_set = cloud({1.0, 1.0, kPi}, 0.02, 0.05, 1000, 5);
  const std::vector<PoseHypothesis> h = cluster_particles(h_set, {});
  ASSERT_EQ(h.size(), 1u);
  EXPECT_NEAR(std::abs(h[0].pose.theta), kPi, 0.01);
  EXPECT_NEAR(h[0].weight, 1.0, 1e-12);
}

TEST(PoseHypotheses, OneSpotWithOppositeHeadingsIsTwoPlaces) {
  const std::vector<PoseHypothesis> h = cluster_particles(
      joined(cloud({0.0, 0.0, 0.3}, 0.02, 0.02, 500, 6), cloud({0.0, 0.0, 0.3 + kPi}, 0.02, 0.02, 500, 7)), {});
  ASSERT_EQ(h.size(), 2u);
  EXPECT_NEAR(std::abs(angle_diff(h[0].pose.theta, h[1].pose.theta)), kPi, 0.01);
}

TEST(PoseHypotheses, TheResultDoesNotDependOnTheParticleOrder) {
  std::vector<Particle> set =
      joined(joined(cloud({0.0, 0.0, 0.0}, 0.05, 0.05, 400, 8), cloud({1.0, 0.0, 1.0}, 0.05, 0.05, 300, 9)),
             cloud({0.0, 2.0, -2.0}, 0.05, 0.05, 300, 10));
  const std::vector<PoseHypothesis> a = cluster_particles(set, {});
  std::reverse(set.begin(), set.end());
  std::rotate(set.begin(), set.begin() + 123, set.end());
  const std::vector<PoseHypothesis> b = cluster_particles(set, {});
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 3u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].particles, b[i].particles);
    EXPECT_NEAR(a[i].weight, b[i].weight, 1e-12);
    EXPECT_NEAR(a[i].pose.x, b[i].pose.x, 1e-9);
  }
}

TEST(PoseHypotheses, EmptyAndZeroWeightSetsAndOptions) {
  EXPECT_TRUE(cluster_particles({}, {}).empty());
  std::vector<Particle> set =
      joined(cloud({0.0, 0.0, 0.0}, 0.01, 0.01, 10, 11, 0.0), cloud({2.0, 0.0, 0.0}, 0.01, 0.01, 30, 12, 0.0));
  const std::vector<PoseHypothesis> h = cluster_particles(set, {});
  ASSERT_EQ(h.size(), 2u);
  EXPECT_NEAR(h[0].weight, 0.75, 1e-12);  // all-zero weights: every particle counts once
  HypothesisOptions bad;
  bad.bin_theta_rad = 4.0;
  EXPECT_THROW(bad.check(), std::invalid_argument);
  bad = {};
  bad.merge_xy_m = 0.0;
  EXPECT_THROW(bad.check(), std::invalid_argument);
}

// --- look-alike places ---

constexpr double kCell = 0.05;

// A w x h room centred on the origin (walls one cell thick) with boxes [lo, hi).
OccupancyGrid room(double w, double h, const std::vector<std::pair<Point2, Point2>>& boxes) {
  const int cw = static_cast<int>(std::lround(w / kCell)) + 4, ch = static_cast<int>(std::lround(h / kCell)) + 4;
  OccupancyGrid g(cw, ch, kCell, {-0.5 * cw * kCell, -0.5 * ch * kCell});
  for (int y = 0; y < ch; ++y) {
    for (int x = 0; x < cw; ++x) {
      const Point2 c = g.cell_center({x, y});
      const bool inside = std::abs(c.x) < 0.5 * w && std::abs(c.y) < 0.5 * h;
      const bool wall = !inside && std::abs(c.x) < 0.5 * w + kCell && std::abs(c.y) < 0.5 * h + kCell;
      CellOdds v = inside ? -100 : (wall ? 100 : 0);
      for (const auto& [lo, hi] : boxes) {
        if (c.x >= lo.x && c.x < hi.x && c.y >= lo.y && c.y < hi.y) v = 100;
      }
      g.set_log_odds({x, y}, v);
    }
  }
  return g;
}

// Endpoints (robot frame) of `rays` rays cast from `pose` until an occupied cell (step 1 cm, 5 m).
std::vector<Point2> cast_scan(const OccupancyGrid& g, const Pose2& pose, int rays = 180) {
  std::vector<Point2> out;
  for (int i = 0; i < rays; ++i) {
    const double a = 2.0 * kPi * i / rays;
    for (double r = 0.05; r < 5.0; r += 0.01) {
      const Point2 w{pose.x + r * std::cos(pose.theta + a), pose.y + r * std::sin(pose.theta + a)};
      if (g.log_odds(g.world_to_cell(w)) > 0) {
        out.push_back({r * std::cos(a), r * std::sin(a)});
        break;
      }
    }
  }
  return out;
}

struct Scene {
  OccupancyGrid map;
  LikelihoodField field;
  FreeSpace space;
  explicit Scene(OccupancyGrid g) : map(std::move(g)), field(field_for(map)), space(map, field, 0.05) {}
  static LikelihoodField field_for(const OccupancyGrid& g) {
    LikelihoodField f;
    f.rebuild(g);
    return f;
  }
};

// Half-turn symmetric: boxes at +-(1.0, 0.5) of different sizes than the room's aspect.
OccupancyGrid symmetric() { return room(4.0, 3.0, {{{0.8, 0.3}, {1.2, 0.7}}, {{-1.2, -0.7}, {-0.8, -0.3}}}); }
// The same with the second box moved: no pose has a twin.
OccupancyGrid asymmetric() { return room(4.0, 3.0, {{{0.8, 0.3}, {1.2, 0.7}}, {{-1.2, 0.3}, {-0.8, 0.7}}}); }

// The robot drove from `start` along `steps` odometry moves, a scan at each.
void drive(LookAlikeSearch& search, const OccupancyGrid& g, Pose2 pose, int steps, const Pose2& step) {
  for (int i = 0; i < steps; ++i) {
    search.add_scan(pose, cast_scan(g, pose));
    pose = pose.compose(step);
  }
}

TEST(LookAlikes, ASymmetricRoomHasTheHalfTurnedTwin) {
  const Scene s(symmetric());
  LookAlikeSearch search(s.map, s.field, s.space);
  const Pose2 start{0.5, -0.6, 0.3};
  drive(search, s.map, start, 8, {0.05, 0.0, 0.02});
  Pose2 now = start;
  for (int i = 0; i < 7; ++i) now = now.compose({0.05, 0.0, 0.02});
  const LookAlikeResult r = search.check(s.field, now);
  ASSERT_EQ(r.places(), 2) << r.candidates << " candidates";
  const Pose2 twin{-now.x, -now.y, wrap_angle(now.theta + kPi)};
  EXPECT_LT(distance(r.rivals[0].pose, twin), 0.05);
  EXPECT_LT(std::abs(angle_diff(r.rivals[0].pose.theta, twin.theta)), 0.05);
  EXPECT_NEAR(r.rivals[0].score, r.winner.score, 0.05);  // log-likelihood per endpoint
  EXPECT_LT(distance(r.winner.pose, now), 0.03);
  EXPECT_GT(r.winner.score, 1.5);  // log(0.9 N(0; 0.05)) = 1.97 for a perfect fit
}

TEST(LookAlikes, AnAsymmetricRoomHasOnePlace) {
  const Scene s(asymmetric());
  LookAlikeSearch search(s.map, s.field, s.space);
  const Pose2 start{0.5, -0.6, 0.3};
  drive(search, s.map, start, 8, {0.05, 0.0, 0.02});
  Pose2 now = start;
  for (int i = 0; i < 7; ++i) now = now.compose({0.05, 0.0, 0.02});
  const LookAlikeResult r = search.check(s.field, now);
  EXPECT_EQ(r.places(), 1) << (r.rivals.empty() ? 0.0 : r.rivals[0].score) << " vs " << r.winner.score;
  EXPECT_GT(r.coarse_poses, 1000u);
}

TEST(LookAlikes, AWrongWinnerHasTheTruePoseAsARival) {
  // The filter settled on the half-turned pose of an asymmetric room: the truth explains the
  // scans better and is found, so the wrong pose cannot be declared.
  const Scene s(asymmetric());
  LookAlikeSearch search(s.map, s.field, s.space);
  const Pose2 truth{0.6, -0.5, 0.2};
  search.add_scan(truth, cast_scan(s.map, truth));
  const Pose2 wrong{-0.6, 0.5, wrap_angle(0.2 + kPi)};
  const LookAlikeResult r = search.check(s.field, wrong);
  ASSERT_GE(r.places(), 2);
  EXPECT_LT(distance(r.rivals[0].pose, truth), 0.05);
  EXPECT_GT(r.rivals[0].score, r.winner.score);
}

TEST(LookAlikes, KeyframesAreSpacedByMotionAndCapped) {
  const Scene s(asymmetric());
  LookAlikeOptions o;
  o.max_keyframes = 4;
  LookAlikeSearch search(s.map, s.field, s.space, o);
  const Pose2 p{0.0, -0.5, 0.0};
  for (int i = 0; i < 10; ++i) search.add_scan(p, cast_scan(s.map, p, 36));  // standing still
  EXPECT_EQ(search.keyframes(), 2u);                                         // the first and the newest
  drive(search, s.map, p, 10, {0.12, 0.0, 0.0});
  EXPECT_EQ(search.keyframes(), 4u);
  o.distinct_ratio = 0.5;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.distinct_miss_m = 0.05;  // below distinct_fit_m
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.coarse_min_ratio = 0.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
}

TEST(HypothesisTracker, RivalsTheParticlesDoNotHoldGetParticles) {
  const Scene s(symmetric());
  HypothesisTracker tracker(s.map, s.field, s.space, {}, 1);
  const Pose2 pose{0.5, -0.6, 0.3};
  tracker.add_scan(pose, cast_scan(s.map, pose));
  const std::vector<Particle> set = cloud(pose, 0.01, 0.01, 500, 13, 1.0 / 500);
  const std::vector<Point2> scan = cast_scan(s.map, pose);
  const std::vector<PoseHypothesis>& h = tracker.update(set, s.field, scan, 0.1);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_GT(h[0].fit_fraction, 0.95);
  EXPECT_EQ(tracker.count_places(s.field), 2);
  const std::vector<Pose2> more = tracker.with_rivals(set);
  ASSERT_EQ(more.size(), 1000u);  // the set resampled, and as many at the twin
  const Pose2 twin{-pose.x, -pose.y, wrap_angle(pose.theta + kPi)};
  int at_twin = 0;
  for (const Pose2& p : more) at_twin += distance(p, twin) < 0.15 && std::abs(angle_diff(p.theta, twin.theta)) < 0.15;
  EXPECT_GE(at_twin, 495);
  // Once the set holds both places, nothing more is added.
  std::vector<Particle> both;
  for (const Pose2& p : more) both.push_back({p, p, 1.0 / 1000});
  tracker.update(both, s.field, scan, 0.1);
  EXPECT_EQ(tracker.count_places(s.field), 2);
  EXPECT_TRUE(tracker.with_rivals(both).empty());
}

// --- the confidence test with places and modes ---

TEST(LocalizationConfidence, ATightCloudWithALookAlikeIsAmbiguousNeverConfident) {
  LocalizationConfidence c;
  const std::vector<Particle> tight = cloud({1.0, 1.0, 0.0}, 0.01, 0.01, 500, 14, 1.0 / 500);
  int searches = 0;
  const PlaceCount two = [&] {
    ++searches;
    return 2;
  };
  PoseHypothesis mode;
  mode.pose = {1.0, 1.0, 0.0};
  mode.weight = 1.0;
  mode.position_std_m = 0.014;
  mode.heading_std_rad = 0.01;
  mode.fit_fraction = 1.0;
  for (int i = 0; i < 30; ++i) {
    const ConfidenceStatus& s = c.update(tight, {1.0, 1.0, 0.0}, 1.0, &two, &mode);
    EXPECT_FALSE(s.confident);
    if (i >= 2) {
      EXPECT_TRUE(s.ambiguous);
      EXPECT_EQ(s.places, 2);
    }
  }
  EXPECT_EQ(searches, 10);  // every scans_to_confirm passing scans
  // The rival is ruled out: confident at the next completed streak.
  const PlaceCount one = [] { return 1; };
  int became = -1;
  for (int i = 0; i < 3; ++i) {
    if (c.update(tight, {1.0, 1.0, 0.0}, 1.0, &one, &mode).became_confident) became = i;
  }
  EXPECT_EQ(became, 2);
  EXPECT_FALSE(c.status().ambiguous);
  EXPECT_EQ(c.status().places, 1);
}

TEST(LocalizationConfidence, AHeavyModeIsNeededAndASettledSplitIsSearchedForPlaces) {
  LocalizationConfidence c;
  const std::vector<Particle> tight = cloud({1.0, 1.0, 0.0}, 0.01, 0.01, 500, 15, 1.0 / 500);
  PoseHypothesis half;
  half.pose = {1.0, 1.0, 0.0};
  half.weight = 0.5;  // the other half elsewhere
  half.position_std_m = 0.014;
  half.heading_std_rad = 0.01;
  half.fit_fraction = 1.0;
  int searches = 0;
  const PlaceCount two = [&] {
    ++searches;
    return 2;
  };
  for (int i = 0; i < 25; ++i) {
    const ConfidenceStatus& s = c.update(tight, {1.0, 1.0, 0.0}, 1.0, &two, &half);
    EXPECT_FALSE(s.passed);
    EXPECT_FALSE(s.confident);
    EXPECT_EQ(s.searched, i == 9 || i == 19);  // every recheck_ambiguous_scans scans
  }
  EXPECT_EQ(searches, 2);
  EXPECT_TRUE(c.status().ambiguous);
  // Without a place count the old test stands (modes aside): a tight cloud is confident.
  LocalizationConfidence old;
  for (int i = 0; i < 3; ++i) old.update(tight, {1.0, 1.0, 0.0});
  EXPECT_TRUE(old.status().confident);
  LocalizationConfidenceOptions bad;
  bad.min_mode_weight = 1.5;
  EXPECT_THROW(bad.check(), std::invalid_argument);
}

}  // namespace
TEST(LookAlikes, ANearTwinIsToldApartByTheSummedEvidenceUnlessTheFilterBelievedInIt) {
  // The second box of the symmetric room moved 0.15 m: the half-turned pose fits every scan a
  // little worse (inside the 0.1 score margin), which the summed evidence tells apart.
  const Scene s(room(4.0, 3.0, {{{0.8, 0.3}, {1.2, 0.7}}, {{-1.35, -0.7}, {-0.95, -0.3}}}));
  const Pose2 start{0.5, -0.6, 0.3};
  Pose2 now = start;
  for (int i = 0; i < 7; ++i) now = now.compose({0.05, 0.0, 0.02});
  auto check = [&](const LookAlikeOptions& o, const std::vector<Pose2>& believed) {
    LookAlikeSearch search(s.map, s.field, s.space, o);
    drive(search, s.map, start, 8, {0.05, 0.0, 0.02});
    return search.check(s.field, now, believed);
  };
  LookAlikeOptions o;
  o.distinct_evidence_nats = 0.0;  // the margin and the counts only
  const LookAlikeResult without = check(o, {});
  ASSERT_EQ(without.places(), 2);
  const LookAlikePlace twin = without.rivals[0];
  EXPECT_LT(distance(twin.pose, {-now.x, -now.y, 0.0}), 0.2);
  const double deficit = without.winner.score - twin.score;
  EXPECT_GT(deficit, o.distinct_min_mean_deficit);
  EXPECT_LT(deficit, o.distinct_score_margin);
  EXPECT_NEAR(twin.evidence_deficit, s.field.options().log_likelihood_scale * deficit * without.endpoints, 1e-9);
  EXPECT_GT(twin.evidence_deficit, 1.0);
  EXPECT_FALSE(twin.believed);

  o.distinct_evidence_nats = 1.0;
  EXPECT_EQ(check(o, {}).places(), 1);
  // A place the filter has believed in keeps its doubt; a believed place elsewhere does not.
  const LookAlikeResult believed = check(o, {twin.pose});
  ASSERT_EQ(believed.places(), 2);
  EXPECT_TRUE(believed.rivals[0].believed);
  EXPECT_EQ(check(o, {{twin.pose.x + 1.0, twin.pose.y, twin.pose.theta}}).places(), 1);
  // Nor is it told apart when the mean deficit is under the floor.
  o.distinct_min_mean_deficit = deficit + 0.01;
  EXPECT_EQ(check(o, {}).places(), 2);
  o.distinct_evidence_nats = -1.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
}

TEST(HypothesisTracker, TheWinnersOfSearchesAreBelievedAndMoveWithOdometry) {
  const Scene s(asymmetric());
  HypothesisTracker tracker(s.map, s.field, s.space, {}, 1);
  EXPECT_TRUE(tracker.believed().empty());
  const Pose2 pose{0.5, -0.6, 0.3};
  const Pose2 odometry{2.0, 1.0, -0.5};  // odometry's own frame
  tracker.add_scan(odometry, cast_scan(s.map, pose));
  tracker.update(cloud(pose, 0.01, 0.01, 500, 13, 1.0 / 500), s.field, cast_scan(s.map, pose), 0.1);
  tracker.count_places(s.field);
  ASSERT_EQ(tracker.believed().size(), 1u);
  EXPECT_LT(distance(tracker.believed()[0], pose), 0.03);
  const Pose2 step{0.3, 0.0, 0.2};
  tracker.add_scan(odometry.compose(step), cast_scan(s.map, pose.compose(step)));
  const Pose2 moved = tracker.believed()[0];
  EXPECT_LT(distance(moved, pose.compose(step)), 0.03);
  EXPECT_LT(std::abs(angle_diff(moved.theta, pose.compose(step).theta)), 0.03);
}

}  // namespace botlab::slam
