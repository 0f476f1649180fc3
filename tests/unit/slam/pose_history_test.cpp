#include "botlab/slam/pose_history.hpp"

#include <gtest/gtest.h>

namespace botlab::slam {
namespace {

TEST(PoseHistory, InterpolatesBetweenPosesAndHoldsBriefly) {
  PoseHistory h;
  h.add({0, {0.0, 0.0, 0.0}});
  h.add({100000, {0.1, 0.0, 0.2}});
  const auto mid = h.at(50000);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->x, 0.05, 1e-12);
  EXPECT_NEAR(mid->theta, 0.1, 1e-12);
  EXPECT_FALSE(h.at(-1));
  EXPECT_TRUE(h.at(100000 + 200000));  // held within max_extrapolation_s
  EXPECT_FALSE(h.at(100000 + 300000));
}

TEST(PoseHistory, DropsOutOfOrderAndCountsGaps) {
  PoseHistory h;
  h.add({0, {}});
  EXPECT_EQ(h.add({0, {}}), PoseHistory::AddResult::kDuplicate);
  EXPECT_EQ(h.add({0, {0.1, 0, 0}}), PoseHistory::AddResult::kOutOfOrder);
  EXPECT_EQ(h.add({2000000, {0.1, 0, 0}}), PoseHistory::AddResult::kAddedAfterGap);
  EXPECT_EQ(h.counters().duplicates, 1u);
  EXPECT_EQ(h.counters().out_of_order, 1u);
  EXPECT_EQ(h.counters().gaps, 1u);
}

TEST(PoseHistory, RepairsJumpsAsNoMotion) {
  PoseHistory h;
  h.add({0, {0.0, 0.0, 0.0}});
  h.add({20000, {0.01, 0.0, 0.0}});
  EXPECT_EQ(h.add({40000, {5.0, 3.0, 1.0}}), PoseHistory::AddResult::kJumpRepaired);
  h.add({60000, {5.0, 3.01, 1.0}});  // later motion continues from before the jump
  EXPECT_EQ(h.counters().jumps, 1u);
  EXPECT_NEAR(h.at(40000)->x, 0.01, 1e-12);
  const Pose2 after = *h.at(60000);
  // 1 cm along the jumped frame's +y, which is 1 rad from the repaired frame's
  EXPECT_NEAR(distance(after, *h.at(40000)), 0.01, 1e-9);
}

TEST(PoseHistory, KeepsJumpsWhenRepairIsOff) {
  PoseHistoryOptions o;
  o.repair_jumps = false;
  PoseHistory h(o);
  h.add({0, {0.0, 0.0, 0.0}});
  h.add({20000, {5.0, 0.0, 0.0}});
  EXPECT_NEAR(h.at(20000)->x, 5.0, 1e-12);
  EXPECT_EQ(h.counters().jumps, 0u);
}

}  // namespace
}  // namespace botlab::slam
