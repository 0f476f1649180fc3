// SLAM on the real BotLab logs: accuracy against TRUE_POSE and the course staff's results, map
// agreement with the staff maps, drift when standing still, and the clockwise lidar convention.
//
// How accuracy is measured (botlab/slam/README.md, "Evaluation"): TRUE_POSE is stamped with its
// arrival times, which lag the robot by 0.2-1 s, and it tracks a point 4 cm from the rotation
// centre. Every estimate (ours, the staff's SLAM_POSE, ODOMETRY) is compared the same way on four
// clocks and three truth variants. On the robot-clock measures (lag-corrected, retimed) and on
// event times, ours must beat both the staff SLAM and the odometry; on the lidar-offset clock,
// which ignores the truth's lag, even the retimed truth itself scores worse than the staff SLAM,
// so that clock cannot rank estimators and only the odometry is beaten there.
#include <gtest/gtest.h>

#include "botlab/evaluation/map_agreement.hpp"
#include "botlab/logtools/log_map.hpp"
#include "tests/integration/slam/slam_test_support.hpp"

namespace botlab::test {
namespace {

constexpr char kSquare[] = "sweep_drive_square_10mx10m_5cm";
constexpr char kConvex[] = "sweep_convex_10mx10m_5cm";
constexpr char kOffcenter[] = "mapping_convex_10mx10m_5cm_offcenter";
constexpr char kStaff[] = "SLAM_POSE_INPUT";
constexpr char kOdometry[] = "ODOMETRY";
constexpr char kPerfect[] = "TRUTH_RETIMED";

double agreement(const std::string& our_map, const std::string& staff_map) {
  return evaluation::compare_maps(read_map_file(our_map), read_map_file(staff_map)).agreement();
}

// Ours beats the staff SLAM and the odometry on every clock but lidar-offset, for every truth
// variant, by at least `margin_m`; on lidar-offset the truth variants at the rotation centre
// still rank ours above the odometry.
void expect_better_than_staff_and_odometry(const nlohmann::json& r, double margin_m) {
  for (const char* section : {kAsLogged, kCentre, kCentreBestFit}) {
    for (const char* clock : {"log-time", "lag-corrected", "retimed"}) {
      EXPECT_LT(rms(r, clock, "slam", section), rms(r, clock, kStaff, section) - margin_m) << section << " " << clock;
      EXPECT_LT(rms(r, clock, "slam", section), rms(r, clock, kOdometry, section) - margin_m)
          << section << " " << clock;
    }
    // The lidar-offset clock rewards lag: the truth itself, retimed, scores no better there.
    EXPECT_GT(rms(r, "lidar-offset", kPerfect, section), rms(r, "lidar-offset", kStaff, section)) << section;
  }
  for (const char* section : {kCentre, kCentreBestFit}) {
    EXPECT_LT(rms(r, "lidar-offset", "slam", section), rms(r, "lidar-offset", kOdometry, section)) << section;
  }
}

TEST(SlamRealLogs, FullSlamOnTheSquareBeatsStaffSlamAndOdometry) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = scratch_dir("slam_square_full");
  const std::string map = (dir / "square.map").string();
  const nlohmann::json r =
      run_slam({"--log", real_log(kSquare), "--map-out", map, "--compare-map", real_map("drive_square_10mx10m_5cm")});
  // Every scan is paired: the first, which ray timing auto once spread back to before the first
  // odometry (it waited for the scan rate), now keeps its logged times.
  EXPECT_EQ(r["scans"]["processed"].get<int>(), r["scans"]["received"].get<int>());
  expect_better_than_staff_and_odometry(r, 0.003);
  // Absolute bounds a little above what is achieved (the brief's target: 0.05 m).
  EXPECT_LT(rms(r, "retimed", "slam", kCentre), 0.030);
  EXPECT_LT(rms(r, "retimed", "slam", kCentreBestFit), 0.029);
  EXPECT_LT(rms(r, "retimed", "slam", kAsLogged), 0.052);
  EXPECT_LT(rms(r, "lag-corrected", "slam", kCentre), 0.064);
  EXPECT_LT(final_error(r, "retimed", "slam", kCentre), 0.028);  // standing still at the end
  EXPECT_LT(r["scan_to_map_residual"]["rms_m"].get<double>(), 0.0245);
  // The map: against the staff's map file as is and registered (its frame is ~5 cm and 1.6
  // degrees from this log's start), and against the staff SLAM's own last SLAM_MAP.
  EXPECT_GT(r["map_agreement"]["agreement"].get<double>(), 0.918);
  EXPECT_GT(r["map_agreement"]["aligned_agreement"].get<double>(), 0.950);
  const LoggedMap staff = extract_map(real_log(kSquare), "SLAM_MAP", std::nullopt);
  EXPECT_GT(evaluation::compare_maps(read_map_file(map), staff.grid).agreement(), 0.93);
  const double staff_aligned =
      evaluation::align_maps(staff.grid, read_map_file(real_map("drive_square_10mx10m_5cm"))).agreement.agreement();
  EXPECT_GT(r["map_agreement"]["aligned_agreement"].get<double>(), staff_aligned + 0.005);
}

TEST(SlamRealLogs, LocalizationOnTheStaffMapBeatsStaffSlamAndOdometry) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const nlohmann::json r =
      run_slam({"--log", real_log(kSquare), "--localization-only", real_map("drive_square_10mx10m_5cm")});
  for (const char* section : {kCentre, kCentreBestFit}) {
    for (const char* clock : {"lag-corrected", "retimed"}) {
      EXPECT_LT(rms(r, clock, "slam", section), rms(r, clock, kStaff, section)) << section << " " << clock;
      EXPECT_LT(rms(r, clock, "slam", section), rms(r, clock, kOdometry, section)) << section << " " << clock;
    }
  }
  EXPECT_LT(rms(r, "retimed", "slam", kCentre), 0.037);
  EXPECT_LT(rms(r, "retimed", "slam", kCentreBestFit), 0.032);
  EXPECT_LT(final_error(r, "retimed", "slam", kCentre), 0.03);
}

TEST(SlamRealLogs, MappingOnlyOnStationaryLogsMatchesTheStaffMaps) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = scratch_dir("slam_stationary_maps");
  const std::string convex = (dir / "convex.map").string(), offcenter = (dir / "offcenter.map").string();
  run_slam({"--log", real_log(kConvex), "--mapping-only", "--map-out", convex});
  run_slam({"--log", real_log(kOffcenter), "--mapping-only", "--map-out", offcenter});
  EXPECT_GE(agreement(convex, real_map("convex_10mx10m_5cm")), 0.95);
  EXPECT_GE(agreement(offcenter, real_map("convex_10mx10m_5cm_offcenter")), 0.95);
}

TEST(SlamRealLogs, FullSlamOnStationaryLogsDoesNotDrift) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const nlohmann::json convex = run_slam({"--log", real_log(kConvex)});
  EXPECT_LT(convex["drift_from_first_pose_m"].get<double>(), 0.01);
  EXPECT_LT(rms(convex, "log-time", "slam"), 0.01);
  // The offcenter log's OptiTrack frame is not the map frame: the truth is aligned at the first pose.
  const nlohmann::json off = run_slam({"--log", real_log(kOffcenter), "--truth-align", "first-pose"});
  EXPECT_LT(off["drift_from_first_pose_m"].get<double>(), 0.01);
  EXPECT_LT(rms(off, "log-time", "slam"), 0.01);
  EXPECT_LT(rms(off, "lidar-offset", "slam"), 0.01);
}

// BotLab's lidars turn clockwise: with the sign flipped the map is mirrored scan by scan and
// disagrees with the staff map far more.
TEST(SlamRealLogs, ClockwiseConventionIsTheRightOne) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = scratch_dir("slam_convention");
  struct Case {
    const char* log;
    const char* staff;
    std::vector<std::string> extra;
  };
  const std::vector<Case> cases{{kSquare, "drive_square_10mx10m_5cm", {}},
                                {kConvex, "convex_10mx10m_5cm", {"--mapping-only"}},
                                {kOffcenter, "convex_10mx10m_5cm_offcenter", {"--mapping-only"}}};
  for (const Case& c : cases) {
    double disagreement[2];
    for (int wrong = 0; wrong < 2; ++wrong) {
      const std::string map = (dir / (std::string(c.log) + std::to_string(wrong) + ".map")).string();
      std::vector<std::string> args{"--log", real_log(c.log),      "--map-out",
                                    map,     "--lidar-convention", wrong ? "counterclockwise" : "clockwise"};
      args.insert(args.end(), c.extra.begin(), c.extra.end());
      run_slam(args);
      disagreement[wrong] = 1.0 - agreement(map, real_map(c.staff));
    }
    EXPECT_GT(disagreement[1], 1.5 * disagreement[0]) << c.log;
    EXPECT_GT(disagreement[1], disagreement[0] + 0.04) << c.log;
  }
}

}  // namespace
}  // namespace botlab::test
