// The twin's truth track and measures: interpolation on the host clock (held at the ends, the
// heading along the shorter arc), pose errors against it, and map agreement with the world.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "sim/twin/truth_track.hpp"
#include "sim/twin/twin_report.hpp"

namespace tw = botlab::sim::twin;
using botlab::Pose2;
using botlab::StampedPose2;

TEST(TruthTrack, InterpolatesHoldsAtTheEndsAndRefusesTimeGoingBack) {
  tw::TruthTrack t;
  EXPECT_FALSE(t.at(5).has_value());
  EXPECT_TRUE(t.add(1000, {0, 0, 3.0}));
  EXPECT_TRUE(t.add(2000, {1, 2, -3.0}));
  EXPECT_FALSE(t.add(2000, {9, 9, 0}));
  EXPECT_FALSE(t.add(1500, {9, 9, 0}));
  const Pose2 mid = *t.at(1500);
  EXPECT_DOUBLE_EQ(mid.x, 0.5);
  EXPECT_DOUBLE_EQ(mid.y, 1.0);
  // From 3.0 to -3.0 the short way is through pi (0.28 rad), not through 0 (6 rad).
  EXPECT_NEAR(std::abs(mid.theta), M_PI, 1e-9);
  EXPECT_DOUBLE_EQ(t.at(0)->x, 0.0);
  EXPECT_DOUBLE_EQ(t.at(99999)->y, 2.0);
  EXPECT_EQ(t.size(), 2u);
}

TEST(TruthTrack, ConcurrentWriterAndReaderSeeConsistentPoses) {
  tw::TruthTrack t;
  std::thread writer([&] {
    for (int i = 1; i <= 20000; ++i) t.add(i, {static_cast<double>(i), 0, 0});
  });
  double last = 0;
  for (int i = 0; i < 20000; ++i) {
    if (const auto p = t.at(1 << 30)) {
      EXPECT_GE(p->x, last);  // the latest sample only grows
      last = p->x;
    }
  }
  writer.join();
  EXPECT_EQ(t.size(), 20000u);
}

TEST(PoseErrors, MeasuresEachEstimateAgainstTheTruthAtItsTime) {
  // Truth: straight along x at 1 m/s, samples every 10 ms for 2 s.
  std::vector<StampedPose2> truth;
  for (int i = 0; i <= 200; ++i) truth.push_back({i * 10'000, {0.01 * i, 0, 0}});
  // Estimates every 100 ms, 5 cm to the left and 0.1 rad off; one before the truth, one after.
  std::vector<StampedPose2> est;
  for (int i = 0; i <= 20; ++i) est.push_back({i * 100'000 + 5'000, {0.1 * i + 0.005, 0.05, 0.1}});
  est.push_back({-50'000, {100, 100, 0}});
  est.push_back({5'000'000, {100, 100, 0}});
  const tw::PoseErrors e = tw::pose_errors(est, truth);
  EXPECT_EQ(e.compared, 20u);  // the last in-range estimate is at 2.005 s: past the truth's end
  EXPECT_NEAR(e.rms_position_m, 0.05, 1e-9);
  EXPECT_NEAR(e.max_position_m, 0.05, 1e-9);
  EXPECT_NEAR(e.rms_heading_rad, 0.1, 1e-9);
  // Estimates in a frame that starts at the start pose: moved into the world first.
  std::vector<StampedPose2> odometry{{1'000'000, {1.0, 0, 0}}};
  std::vector<StampedPose2> turned;
  for (int i = 0; i <= 200; ++i) turned.push_back({i * 10'000, {2.0, 3.0 + 0.01 * i, M_PI / 2}});
  const tw::PoseErrors o = tw::pose_errors(odometry, turned, Pose2{2.0, 3.0, M_PI / 2});
  ASSERT_EQ(o.compared, 1u);
  EXPECT_NEAR(o.max_position_m, 0.0, 1e-9);
  EXPECT_NEAR(o.max_heading_rad, 0.0, 1e-9);
}

TEST(MapMeasures, AgreementCountsCellsKnownInBoth) {
  // World: 10 x 10 cells of 0.1 m, wall on the border, free inside.
  botlab::OccupancyGrid world(10, 10, 0.1, {0, 0});
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) world.set_log_odds({x, y}, (x == 0 || y == 0 || x == 9 || y == 9) ? 100 : -100);
  }
  botlab::OccupancyGrid map = world;
  for (int x = 0; x < 10; ++x) map.set_log_odds({x, 5}, 0);  // a row unknown
  for (int x = 1; x < 9; ++x) map.set_log_odds({x, 3}, 50);  // a row wrongly occupied
  const tw::MapMeasures m = tw::map_measures(map, world);
  EXPECT_EQ(m.agreement.known_in_both, 90u);
  EXPECT_EQ(m.agreement.a_occupied_b_free, 8u);
  EXPECT_NEAR(m.agreement.agreement(), 82.0 / 90.0, 1e-12);
  EXPECT_NEAR(m.world_free_known_fraction, 56.0 / 64.0, 1e-12);
}
