// What `slam --log IN --out OUT.log --report R.json` writes on a building log (aces, imported
// from ../shared/data/radish): an output log whose SLAM_MAP stream stays within its byte budget
// and ends with the final map, and the report's agreement with the map drawn from TRUE_POSE. On
// a course log: --no-truth-map leaves that agreement out.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>

#include "botlab/logtools/carmen/carmen_import.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "tests/integration/slam/slam_test_support.hpp"

namespace botlab::test {
namespace {

std::filesystem::path radish(const std::string& name) { return shared_data_dir() / "radish" / name; }

struct LogSpan {
  TimestampUs first_us = 0;
  TimestampUs last_us = 0;
  uint64_t events = 0;
};

LogSpan span_of(const std::string& path) {
  LogReader reader(path);
  LogSpan s;
  while (const std::optional<LogEvent> e = reader.next()) {
    if (s.events++ == 0) s.first_us = e->timestamp_us;
    s.last_us = e->timestamp_us;
  }
  return s;
}

TEST(SlamOutputs, ABuildingLogsOutputLogIsProportionateAndEndsWithTheFinalMap) {
  if (!std::filesystem::exists(radish("aces-corrected.log.gz"))) {
    GTEST_SKIP() << "Radish data not found at " << radish("")
                 << " (set BOTLAB_SHARED_DATA to the folder holding radish/)";
  }
  const std::filesystem::path dir = scratch_dir("slam_outputs_aces");
  const std::string in = (dir / "aces.log").string(), out = (dir / "aces.out.log").string();
  carmen::import_carmen_log(radish("aces-corrected.log.gz").string(), in, carmen::CarmenImportOptions{});
  const nlohmann::json r = run_slam({"--log", in, "--out", out});
  const slam::SlamOptions defaults;
  const LogSpan input = span_of(in);
  const double span_s = us_to_seconds(input.last_us - input.first_us);
  ASSERT_GT(span_s, 1000.0);

  // The maps: each after the previous by at least its own size over the budget, the last one
  // the final map, stamped with the last scan; the whole stream within budget x span plus the
  // first and the last map (a 1,300 x 1,350 map at today's 1 s period made 0.6 GB here).
  const auto final_cells = r.at("map_growth").at("final_cells");
  const uint64_t final_map_cells = final_cells[0].get<uint64_t>() * final_cells[1].get<uint64_t>();
  ASSERT_GT(final_map_cells, 1000u * 1000u);
  LogReader reader(out);
  std::optional<TimestampUs> previous_map_utime;
  TimestampUs last_pose_utime = 0, last_map_utime = 0;
  uint64_t maps = 0, map_bytes = 0, first_map_bytes = 0, last_map_cells = 0, output_events = 0;
  while (const std::optional<LogEvent> e = reader.next()) {
    ++output_events;
    if (e->channel == channels::kSlamPose) last_pose_utime = decode_message<lcmtypes::pose_xyt_t>(e->data)->utime;
    if (e->channel != channels::kSlamMap) continue;
    const auto map = decode_message<lcmtypes::occupancy_grid_t>(e->data);
    ASSERT_TRUE(map);
    if (maps++ == 0) first_map_bytes = e->data.size();
    map_bytes += e->data.size();
    last_map_cells = static_cast<uint64_t>(map->num_cells);
    last_map_utime = map->utime;
    if (previous_map_utime && map->utime != last_pose_utime) {  // the final map may come early
      EXPECT_GE(us_to_seconds(map->utime - *previous_map_utime),
                std::max(defaults.map_period_s, static_cast<double>(map->num_cells) / defaults.map_bytes_per_s) - 1e-6);
    }
    previous_map_utime = map->utime;
  }
  EXPECT_EQ(last_map_utime, last_pose_utime);
  EXPECT_EQ(last_map_cells, final_map_cells);
  EXPECT_EQ(maps, r.at("published").at("SLAM_MAP").at("messages").get<uint64_t>());
  EXPECT_EQ(map_bytes, r.at("published").at("SLAM_MAP").at("bytes").get<uint64_t>());
  EXPECT_LE(static_cast<double>(map_bytes),
            defaults.map_bytes_per_s * span_s + static_cast<double>(first_map_bytes + final_map_cells + 1000 * maps));
  // The output log: the input's events and what SLAM published, nothing else.
  uint64_t published_bytes = 0, published_messages = 0;
  for (const auto& [channel, p] : r.at("published").items()) {
    published_bytes += p.at("bytes").get<uint64_t>();
    published_messages += p.at("messages").get<uint64_t>();
  }
  EXPECT_EQ(output_events, input.events + published_messages);
  EXPECT_LE(std::filesystem::file_size(out),
            std::filesystem::file_size(in) + published_bytes + 64 * published_messages);
  EXPECT_LT(std::filesystem::file_size(out), 300u * 1000u * 1000u);

  // The final map against the map drawn from TRUE_POSE, every processed scan drawn.
  const nlohmann::json& m = r.at("accuracy").at("map_agreement_with_truth_map");
  EXPECT_EQ(m.at("scans_drawn").get<uint64_t>(), r.at("scans").at("processed").get<uint64_t>());
  EXPECT_GT(m.at("known_in_both").get<uint64_t>(), 100000u);
  EXPECT_GE(m.at("agreement").get<double>(), 0.9);  // 0.954 when this was written (issue 11's target: 0.95)
  EXPECT_LE(m.at("agreement").get<double>(), 1.0);

  // Mapping only from TRUE_POSE itself, every ray at its logged time (the scan's instant), draws
  // the truth map: the measure's own floor is exact agreement.
  const nlohmann::json truth_run =
      run_slam({"--log", in, "--mapping-only", "--pose-channel", "TRUE_POSE", "--ray-timing", "logged"});
  const nlohmann::json& t = truth_run.at("accuracy").at("map_agreement_with_truth_map");
  EXPECT_GT(t.at("known_in_both").get<uint64_t>(), 100000u);
  EXPECT_GE(t.at("agreement").get<double>(), 0.9999);
  EXPECT_GE(t.at("occupied_agreement").get<double>(), 0.999);
  std::filesystem::remove_all(dir);
}

TEST(SlamOutputs, TheTruthMapAgreementIsInTheReportUnlessTurnedOff) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const std::string log = real_log("sweep_drive_square_10mx10m_5cm");
  const nlohmann::json with = run_slam({"--log", log, "--num-particles", "100"});
  const nlohmann::json& m = with.at("accuracy").at("map_agreement_with_truth_map");
  EXPECT_EQ(m.at("scans_drawn").get<uint64_t>(), with.at("scans").at("processed").get<uint64_t>());
  EXPECT_GT(m.at("agreement").get<double>(), 0.8);
  EXPECT_EQ(with.at("map_schedule").at("final_map_interval_s").get<double>(), 1.0);  // the arena keeps its period
  const nlohmann::json without = run_slam({"--log", log, "--num-particles", "100", "--no-truth-map"});
  EXPECT_FALSE(without.at("accuracy").contains("map_agreement_with_truth_map"));
  EXPECT_EQ(without.at("accuracy").at("lidar-offset"), with.at("accuracy").at("lidar-offset"));
}

}  // namespace
}  // namespace botlab::test
