// The revolution assembler: whole turns only, per-ray times from the sample clock, express
// capsules decoded with their successor, gaps and restarts counted.
#include <gtest/gtest.h>

#include <cmath>

#include "botlab/drivers/rplidar/scan_assembler.hpp"
#include "stream_builder.hpp"

namespace botlab::rplidar {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(RplidarSampleClock, LeastDelayedPacketFixesTheOrigin) {
  SampleClock clock(500.0, 1'000'000);
  // Samples at 1e6 + 500 j; delivered 100 us after the wire, in bursts with extra delay.
  const TimestampUs origin = 1'000'000;
  for (int j = 0; j < 100; ++j) {
    const TimestampUs delay = j == 37 ? 0 : 100 + (j % 8) * 400;
    clock.observe(j, origin + 500 * j + 434 + delay, 434.0);
  }
  EXPECT_EQ(clock.time_of(0), origin);
  EXPECT_EQ(clock.time_of(99), origin + 500 * 99);
}

TEST(RplidarSampleClock, OldPacketsLeaveTheWindow) {
  SampleClock clock(1000.0, 10'000);
  clock.observe(0, 0, 0.0);  // early
  for (int j = 1; j < 50; ++j) clock.observe(j, 1000 * j + 200, 0.0);
  EXPECT_EQ(clock.time_of(0), 200);  // the early packet is more than 10 ms old
}

// Feeds SCAN nodes of samples [first, first + count) as if each arrived wire time after its
// sample, sample i taken at t0 + 500 i.
std::vector<Revolution> feed_nodes(ScanAssembler& a, int first, int count, int per_turn, TimestampUs t0) {
  std::vector<Revolution> done;
  const auto nodes = testing::scan_nodes(first, count, per_turn);
  for (int i = 0; i < count; ++i) {
    const TimestampUs t = t0 + 500 * (first + i);
    a.add_node({nodes[static_cast<size_t>(i)], i > 0}, t + 434, done);
  }
  return done;
}

TEST(RplidarAssembler, StandardScanGivesWholeTurnsWithMeasuredTimes) {
  AssemblerOptions o;
  o.sample_period_us = 500;
  o.baud = 115200;  // 5 bytes: 434 us on the wire
  ScanAssembler a(o);
  const TimestampUs t0 = 1'600'000'000'000'000;
  // Starts mid-turn (sample 150 of 200), runs 3.5 turns.
  const auto revs = feed_nodes(a, 150, 700, 200, t0);
  ASSERT_EQ(revs.size(), 3u);
  EXPECT_EQ(a.stats().partial_revolutions, 1u);  // samples 150..199, before the first start flag
  for (size_t r = 0; r < revs.size(); ++r) {
    const Revolution& rev = revs[r];
    ASSERT_EQ(rev.rays.size(), 200u);
    EXPECT_FALSE(rev.gaps);
    // utime: its first ray's time, the real sample time (sample 200 (r + 1)).
    const TimestampUs first_sample_time = t0 + 500 * 200 * static_cast<TimestampUs>(r + 1);
    EXPECT_NEAR(static_cast<double>(rev.utime), static_cast<double>(first_sample_time), 1.0);
    for (size_t i = 0; i < rev.rays.size(); ++i) {
      const ScanRay& ray = rev.rays[i];
      EXPECT_NEAR(static_cast<double>(ray.utime),
                  static_cast<double>(first_sample_time + 500 * static_cast<TimestampUs>(i)), 1.0);
      EXPECT_NEAR(ray.angle_rad, 2 * kPi * (i + 0.5) / 200, 2 * kPi / 360 / 64);
      if (i > 0) {
        EXPECT_GT(ray.angle_rad, rev.rays[i - 1].angle_rad);
      }
    }
  }
  EXPECT_EQ(a.stats().revolutions, 3u);
}

TEST(RplidarAssembler, MinQualityTurnsWeakReturnsIntoNoReturn) {
  AssemblerOptions o;
  o.min_quality = 10;
  ScanAssembler a(o);
  const auto revs = feed_nodes(a, 0, 401, 200, 0);
  ASSERT_EQ(revs.size(), 2u);
  for (const auto& ray : revs[0].rays) {
    if (ray.intensity < 10) {
      EXPECT_EQ(ray.range_m, 0.0f);
    } else {
      EXPECT_GT(ray.range_m, 0.0f);
    }
  }
  EXPECT_GT(a.stats().low_quality_rays, 0u);
}

TEST(RplidarAssembler, RestartDropsThePartialTurn) {
  ScanAssembler a(AssemblerOptions{});
  feed_nodes(a, 0, 250, 200, 0);
  a.restart();
  EXPECT_EQ(a.stats().partial_revolutions, 1u);               // the 50 rays of the second turn
  const auto revs = feed_nodes(a, 10, 400, 200, 10'000'000);  // starts mid-turn again
  EXPECT_EQ(revs.size(), 1u);
  EXPECT_EQ(a.stats().partial_revolutions, 2u);  // the 190 rays before the first start flag
}

TEST(RplidarAssembler, GapMarksTheTurnAndItsLostSamplesAreCountedFromTheAngle) {
  ScanAssembler a(AssemblerOptions{});
  std::vector<Revolution> done;
  const auto nodes = testing::scan_nodes(0, 600, 200);
  for (int i = 0; i < 600; ++i) {
    if (i >= 250 && i < 260) continue;  // lost
    a.add_node({nodes[static_cast<size_t>(i)], i != 260 && i > 0}, 500 * i + 434, done);
  }
  ASSERT_EQ(done.size(), 2u);
  EXPECT_FALSE(done[0].gaps);
  EXPECT_TRUE(done[1].gaps);
  EXPECT_EQ(done[1].rays.size(), 190u);
  // Times after the gap are still right: the 10 lost samples were counted from the angle.
  EXPECT_NEAR(static_cast<double>(done[1].rays[60].utime), 500.0 * 270, 1.0);
  EXPECT_EQ(a.stats().gaps_bridged, 1u);
  EXPECT_EQ(a.stats().clock_restarts, 0u);
}

TEST(RplidarAssembler, GapLongerThanTheAngleExplainsRestartsTheClock) {
  ScanAssembler a(AssemblerOptions{});
  std::vector<Revolution> done;
  const auto nodes = testing::scan_nodes(0, 600, 200);
  for (int i = 0; i < 600; ++i) {
    if (i >= 250 && i < 260) continue;
    // After the loss everything arrives 0.2 s late (two turns of the head could hide in there).
    const TimestampUs late = i >= 260 ? 200'000 : 0;
    a.add_node({nodes[static_cast<size_t>(i)], i != 260 && i > 0}, 500 * i + 434 + late, done);
  }
  ASSERT_EQ(done.size(), 2u);
  EXPECT_EQ(a.stats().gaps_bridged, 0u);
  EXPECT_EQ(a.stats().clock_restarts, 1u);
  // Rays before the gap keep their times; the ones after follow their (late) arrival.
  EXPECT_NEAR(static_cast<double>(done[1].rays[49].utime), 500.0 * 249, 1.0);
  EXPECT_NEAR(static_cast<double>(done[1].rays[60].utime), 500.0 * 270 + 200'000, 1.0);
}

TEST(RplidarAssembler, HostReadDelayDoesNotDisturbTheTimes) {
  // The host reads nothing for 80 ms, then the whole backlog at once: one receipt time for all.
  ScanAssembler a(AssemblerOptions{});
  std::vector<Revolution> done;
  const auto nodes = testing::scan_nodes(0, 800, 200);
  for (int i = 0; i < 800; ++i) {
    TimestampUs received = 500 * i + 434;
    if (i >= 300 && i < 460) received = 500 * 460 + 434;  // read late, together with node 460
    a.add_node({nodes[static_cast<size_t>(i)], i > 0}, received, done);
  }
  ASSERT_EQ(done.size(), 3u);
  for (const auto& rev : done) {
    for (const auto& ray : rev.rays) {
      const double sample = std::round(ray.angle_rad / (2 * kPi) * 200 - 0.5);
      EXPECT_NEAR(std::fmod(static_cast<double>(ray.utime) / 500.0 - sample + 2000.0, 200.0), 0.0, 0.01);
    }
  }
  EXPECT_EQ(a.stats().clock_restarts, 0u);
}

TEST(RplidarAssembler, LostStartNodeStillEndsTheTurn) {
  ScanAssembler a(AssemblerOptions{});
  std::vector<Revolution> done;
  const auto nodes = testing::scan_nodes(0, 700, 200);
  for (int i = 0; i < 700; ++i) {
    if (i >= 398 && i < 403) continue;  // the start node of turn 2 is among the lost
    a.add_node({nodes[static_cast<size_t>(i)], i != 403 && i > 0}, 500 * i + 434, done);
  }
  ASSERT_EQ(done.size(), 3u);
  EXPECT_EQ(done[0].rays.size(), 200u);
  EXPECT_EQ(done[1].rays.size(), 198u);  // samples 200..397
  EXPECT_EQ(done[2].rays.size(), 197u);  // samples 403..599
  EXPECT_LT(done[2].rays.front().angle_rad, 2 * kPi * 4 / 200);
}

TEST(RplidarAssembler, ExpressCapsulesDecodeWithTheirSuccessor) {
  AssemblerOptions o;
  o.sample_period_us = 250;
  o.baud = 115200;
  ScanAssembler a(o);
  std::vector<Revolution> done;
  const double wire_us = 84 * 10e6 / 115200;
  // 400 samples a turn; capsule c holds samples 32c..32c+31 and arrives after its last sample.
  for (int c = 0; c < 60; ++c) {
    const double last_sample_us = 250.0 * (32 * c + 31);
    a.add_capsule({testing::express_capsule(c, 400), c > 0},
                  static_cast<TimestampUs>(std::llround(last_sample_us + wire_us)), done);
  }
  // 60 capsules = 1920 samples, the last capsule waits: 1888 decoded. Turns begin at samples
  // 400, 800, ...; the samples before 400 follow the start flag, not a turn's start: dropped.
  ASSERT_EQ(done.size(), 3u);
  EXPECT_EQ(a.stats().partial_revolutions, 1u);
  for (size_t r = 0; r < done.size(); ++r) {
    ASSERT_EQ(done[r].rays.size(), 400u) << r;
    for (size_t i = 0; i < 400; ++i) {
      const int sample = 400 * static_cast<int>(r + 1) + static_cast<int>(i);
      const ScanRay& ray = done[r].rays[i];
      EXPECT_NEAR(ray.angle_rad, 2 * kPi * (i + 0.5) / 400, 2 * kPi / 360 / 32) << r << " " << i;
      EXPECT_NEAR(static_cast<double>(ray.utime), 250.0 * sample, 1.0);
      EXPECT_NEAR(ray.range_m, (200 + sample % 10000) / 1000.0, 1e-6);
    }
  }
  EXPECT_EQ(done[0].utime, done[0].rays[0].utime);
}

TEST(RplidarAssembler, ExpressGapDropsTheCapsuleBeforeIt) {
  ScanAssembler a(AssemblerOptions{250});
  std::vector<Revolution> done;
  for (int c = 0; c < 40; ++c) {
    if (c == 20) continue;
    a.add_capsule({testing::express_capsule(c, 400), c > 0 && c != 21}, 8000 * c + 7300, done);
  }
  EXPECT_EQ(a.stats().undecodable_capsules, 1u);  // capsule 19 has no successor
  EXPECT_EQ(a.stats().gaps_bridged, 1u);
  // Ray times keep 250 us a sample, across the 64 lost samples too.
  for (const auto& rev : done) {
    for (size_t i = 1; i < rev.rays.size(); ++i) {
      const double samples = std::round((rev.rays[i].angle_rad - rev.rays[i - 1].angle_rad) / (2 * kPi / 400));
      EXPECT_NEAR(static_cast<double>(rev.rays[i].utime - rev.rays[i - 1].utime), 250.0 * samples, 1.5);
    }
  }
  ASSERT_EQ(done.size(), 2u);  // turns 1 and 2
  EXPECT_TRUE(done[0].gaps);
  EXPECT_EQ(done[0].rays.size(), 400u - 64u);  // capsules 19 and 20 lie in turn 1
  EXPECT_FALSE(done[1].gaps);
}

TEST(RplidarAssemblerOptions, CheckNamesTheField) {
  AssemblerOptions o;
  o.min_quality = 64;
  try {
    o.check();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_quality"), std::string::npos);
  }
}

}  // namespace
}  // namespace botlab::rplidar
