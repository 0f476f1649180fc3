// Full SLAM on the three Radish building logs of ../shared/data/radish (imported with
// `botlab-log import-carmen`'s defaults: 5 % seeded odometry noise), with slam's defaults and no
// tuning flag, as botlab/slam/README.md ("Building scale") measures them. Each test asserts what
// the stack achieves today on the optimised trajectory (the measure chosen for the targets) with
// a margin for the seed-to-seed spread, so a change that makes mapping a building worse fails
// here; the targets are in the README beside them. Skips when the data is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "botlab/logtools/carmen/carmen_import.hpp"
#include "tests/integration/slam/slam_test_support.hpp"

namespace botlab::test {
namespace {

struct Bounds {
  double rpe1_m, rpe1_deg, rpe20_m, rpe20_deg, ate_m, agreement;
  std::size_t min_closures;
};

double mean_of(const nlohmann::json& trajectory, int d, const char* part) {
  for (const auto& e : trajectory.at("relative_pose_error")) {
    if (e.at("d").get<int>() == d) return e.at(part).at("mean").get<double>();
  }
  ADD_FAILURE() << "no RPE for d = " << d;
  return 1e9;
}

void map_building(const std::string& name, const Bounds& bounds) {
  const std::filesystem::path carmen = shared_data_dir() / "radish" / (name + "-corrected.log.gz");
  if (!std::filesystem::exists(carmen)) {
    GTEST_SKIP() << "Radish data not found at " << carmen << " (set BOTLAB_SHARED_DATA to the folder holding radish/)";
  }
  const std::string log = (scratch_dir("slam_building") / (name + ".log")).string();
  carmen::import_carmen_log(carmen.string(), log, carmen::CarmenImportOptions{});
  const nlohmann::json r = run_slam({"--log", log});
  EXPECT_EQ(r.at("scans").at("processed"), r.at("scans").at("received"));
  const nlohmann::json& optimised = r.at("accuracy").at("log-time").at("slam_optimized");
  const double rpe1_m = mean_of(optimised, 1, "translation_m");
  const double rpe1_deg = mean_of(optimised, 1, "rotation_rad") * 180.0 / kPi;
  const double rpe20_m = mean_of(optimised, 20, "translation_m");
  const double rpe20_deg = mean_of(optimised, 20, "rotation_rad") * 180.0 / kPi;
  const double ate_m = optimised.at("absolute_trajectory_error_best_fit").at("position_m").at("rms").get<double>();
  const double agreement = r.at("accuracy").at("map_agreement_with_truth_map").at("agreement").get<double>();
  EXPECT_LT(rpe1_m, bounds.rpe1_m);
  EXPECT_LT(rpe1_deg, bounds.rpe1_deg);
  EXPECT_LT(rpe20_m, bounds.rpe20_m);
  EXPECT_LT(rpe20_deg, bounds.rpe20_deg);
  EXPECT_LT(ate_m, bounds.ate_m);
  EXPECT_GT(agreement, bounds.agreement);
  EXPECT_GE(r.at("loop_closure").at("closures").get<std::size_t>(), bounds.min_closures);
  // The optimised trajectory is never worse than the odometry it started from.
  const nlohmann::json& odometry = r.at("accuracy").at("log-time").at("ODOMETRY");
  EXPECT_LT(ate_m, odometry.at("absolute_trajectory_error_best_fit").at("position_m").at("rms").get<double>());
  std::printf("%s: RPE d=1 %.3f m / %.2f deg, d=20 %.3f m / %.2f deg, ATE %.3f m, map agreement %.3f\n", name.c_str(),
              rpe1_m, rpe1_deg, rpe20_m, rpe20_deg, ate_m, agreement);
}

// Measured (seed 1): 0.028 m / 0.26 deg, 0.124 m / 0.58 deg, ATE 0.141 m, agreement 0.960.
TEST(SlamBuilding, Aces) { map_building("aces", {0.033, 0.32, 0.16, 0.80, 0.17, 0.95, 5}); }

// Measured (seed 1): 0.027 m / 0.85 deg, 0.218 m / 1.67 deg, ATE 0.201 m, agreement 0.939.
TEST(SlamBuilding, Csail) { map_building("csail", {0.032, 1.0, 0.25, 2.0, 0.23, 0.93, 15}); }

// Measured (seed 1): 0.007 m / 0.39 deg, 0.033 m / 0.66 deg, ATE 0.064 m, agreement 0.950.
TEST(SlamBuilding, Freiburg079) { map_building("freiburg-079", {0.010, 0.46, 0.040, 0.80, 0.08, 0.945, 50}); }

}  // namespace
}  // namespace botlab::test
