// The incremental map products equal their full recomputation after random edits: the hole-filled
// map equals fill_unknown_holes of the raw map, the tracked frontiers equal find_frontiers.
#include "botlab/explore/map_updates.hpp"

#include "botlab/explore/frontier_targets.hpp"
#include "botlab/planning/distance_grid.hpp"

#include <random>

#include <gtest/gtest.h>

#include "ascii_grid.hpp"

namespace botlab::explore {
namespace {

// A map being explored: mostly unknown, a free region with speckle holes and some walls.
OccupancyGrid exploring_map(int w, int h, uint32_t seed) {
  OccupancyGrid g(w, h, 0.05, {-1.0, 0.5});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool inside = x > w / 5 && x < 4 * w / 5 && y > h / 6 && y < 5 * h / 6;
      const double r = u(rng);
      g.set_log_odds({x, y}, inside ? (r < 0.08 ? CellOdds{0} : r < 0.12 ? CellOdds{90} : CellOdds{-90}) : CellOdds{0});
    }
  }
  return g;
}

// One random edit: a revealed blob (free with speckle), a wall stroke, scattered cells of any
// state (unknown again included: holes merge and split), or a blob forgotten (unknown).
void random_edit(OccupancyGrid& g, std::mt19937& rng) {
  std::uniform_int_distribution<int> kind(0, 3);
  std::uniform_int_distribution<int> xs(0, g.width() - 1);
  std::uniform_int_distribution<int> ys(0, g.height() - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const CellOdds values[3] = {-90, 0, 90};
  const int k = kind(rng);
  const int cx = xs(rng), cy = ys(rng);
  if (k == 0 || k == 3) {
    const int rad = 1 + static_cast<int>(u(rng) * 6);
    for (int y = cy - rad; y <= cy + rad; ++y) {
      for (int x = cx - rad; x <= cx + rad; ++x) {
        if (!g.contains({x, y})) continue;
        if (k == 3)
          g.set_log_odds({x, y}, 0);
        else
          g.set_log_odds({x, y}, u(rng) < 0.1 ? CellOdds{0} : CellOdds{-90});
      }
    }
  } else if (k == 1) {
    const int len = 3 + static_cast<int>(u(rng) * 12);
    const bool horizontal = u(rng) < 0.5;
    for (int s = 0; s < len; ++s) g.set_log_odds({cx + (horizontal ? s : 0), cy + (horizontal ? 0 : s)}, 90);
  } else {
    for (int i = 0; i < 15; ++i)
      g.set_log_odds({xs(rng), ys(rng)}, values[std::uniform_int_distribution<int>(0, 2)(rng)]);
  }
}

void expect_same_frontiers(const std::vector<Frontier>& a, const std::vector<Frontier>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].cells, b[i].cells) << what << " frontier " << i;
    ASSERT_EQ(a[i].length_m, b[i].length_m) << what;
    ASSERT_EQ(a[i].centroid.x, b[i].centroid.x) << what;
    ASSERT_EQ(a[i].centroid.y, b[i].centroid.y) << what;
  }
}

TEST(MapUpdates, HoleFilledMapAndFrontiersEqualTheFullRecomputationAfterRandomEdits) {
  int incremental_updates = 0;
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    OccupancyGrid raw = exploring_map(70 + static_cast<int>(seed) * 3, 50, seed);
    HoleFilledMap holes(9);
    FrontierTracker tracker;
    std::mt19937 rng(seed * 104729u);
    for (int round = 0; round < 40; ++round) {
      if (round > 0) random_edit(raw, rng);
      const std::vector<std::size_t>& changed = holes.update(raw);
      incremental_updates += !holes.full();
      OccupancyGrid expected = raw;
      fill_unknown_holes(expected, 9);
      const std::string what = "seed " + std::to_string(seed) + " round " + std::to_string(round);
      ASSERT_EQ(holes.map(), expected) << what;
      expect_same_frontiers(tracker.update(holes.map(), changed), find_frontiers(expected), what);
      if (HasFatalFailure()) return;
    }
  }
  EXPECT_EQ(incremental_updates, 8 * 39);
}

// The cached candidates of every frontier equal target_candidates after every random edit, and
// the cache is used (frontiers away from an edit keep theirs).
TEST(MapUpdates, CachedTargetCandidatesEqualTheirRecomputationAfterRandomEdits) {
  std::size_t hits = 0;
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    OccupancyGrid raw = exploring_map(80 + static_cast<int>(seed) * 3, 60, seed);
    HoleFilledMap holes(9);
    FrontierTracker tracker;
    planning::DistanceGrid grid;
    CandidateCache cache;
    std::mt19937 rng(seed * 7919u);
    for (int round = 0; round < 30; ++round) {
      if (round > 0) random_edit(raw, rng);
      const std::vector<std::size_t>& changed = holes.update(raw);
      grid.update(holes.map(), changed);
      cache.note_changes(grid, changed, holes.full());
      for (const Frontier& f : tracker.update(holes.map(), changed)) {
        const std::vector<TargetCandidate> expected = target_candidates(f, grid, TargetOptions{});
        const std::vector<TargetCandidate>& cached = cache.candidates(f, grid);
        ASSERT_EQ(cached.size(), expected.size()) << "seed " << seed << " round " << round;
        for (std::size_t k = 0; k < expected.size(); ++k) {
          ASSERT_EQ(cached[k].cell.x, expected[k].cell.x);
          ASSERT_EQ(cached[k].cell.y, expected[k].cell.y);
          ASSERT_EQ(cached[k].nearest_sq, expected[k].nearest_sq);
          ASSERT_EQ(cached[k].roomy, expected[k].roomy);
        }
      }
    }
    hits += cache.hits();
  }
  EXPECT_GT(hits, 0u);
}

TEST(MapUpdates, HolesMergingIntoUnknownSpaceAreEmptied) {
  // A 2-cell hole next to a wall cell; the wall cell becomes unknown and joins the hole to the
  // unknown space on its left: the hole is no longer a hole.
  OccupancyGrid raw = test::ascii_grid({"???#......", "???#..??..", "???#......"});
  HoleFilledMap holes(9);
  holes.update(raw);
  EXPECT_EQ(holes.map().log_odds({6, 1}), -1);
  EXPECT_EQ(holes.map().log_odds({7, 1}), -1);
  raw.set_log_odds({3, 1}, 0);
  raw.set_log_odds({4, 1}, 0);
  raw.set_log_odds({5, 1}, 0);
  holes.update(raw);
  OccupancyGrid expected = raw;
  fill_unknown_holes(expected, 9);
  EXPECT_EQ(holes.map(), expected);
  EXPECT_EQ(holes.map().log_odds({6, 1}), 0);
  EXPECT_EQ(holes.map().log_odds({7, 1}), 0);
}

TEST(MapUpdates, ChangedCellsAreExactlyTheDifferences) {
  OccupancyGrid a = exploring_map(100, 9, 3);
  OccupancyGrid b = a;
  b.set_log_odds({0, 0}, 5);
  b.set_log_odds({99, 8}, 7);
  b.set_log_odds({64, 0}, 9);
  EXPECT_EQ(changed_cells(a, b), (std::vector<std::size_t>{0, 64, 899}));
  EXPECT_TRUE(changed_cells(a, a).empty());
  const OccupancyGrid other(10, 10, 0.05);
  EXPECT_EQ(changed_cells(a, other).size(), 100u);
}

}  // namespace
}  // namespace botlab::explore
