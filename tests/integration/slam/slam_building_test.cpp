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
#include <vector>

#include "botlab/logtools/carmen/carmen_import.hpp"
#include "tests/integration/slam/slam_test_support.hpp"

namespace botlab::test {
namespace {

// Upper bounds on the optimised trajectory's errors on one clock.
struct TrajectoryBounds {
  double rpe1_m, rpe1_deg, rpe20_m, rpe20_deg, ate_m;
};

// Both clocks are asserted (botlab/evaluation/pose_clocks.hpp): `log-time` compares a pose with the
// truth at the log time it was published, `lidar-offset` with the truth at its own scan's time.
// They used to differ in the first scans, whose poses were published seconds late while ray
// timing `auto` learned the scan rate (csail's first four: 3-13 s late), which the log-time clock
// counted as errors of metres; now no scan is held back and the clocks agree.
struct Bounds {
  TrajectoryBounds log_time;
  TrajectoryBounds scan_time;
  double agreement;
  std::size_t min_closures;
};

double mean_of(const nlohmann::json& trajectory, int d, const char* part) {
  for (const auto& e : trajectory.at("relative_pose_error")) {
    if (e.at("d").get<int>() == d) return e.at(part).at("mean").get<double>();
  }
  ADD_FAILURE() << "no RPE for d = " << d;
  return 1e9;
}

// Asserts the bounds on the optimised trajectory on `clock`; returns its ATE RMS [m].
double check_clock(const std::string& name, const nlohmann::json& report, const char* clock,
                   const TrajectoryBounds& bounds) {
  SCOPED_TRACE(name + " on the " + clock + " clock");
  const nlohmann::json& optimised = report.at("accuracy").at(clock).at("slam_optimized");
  const double rpe1_m = mean_of(optimised, 1, "translation_m");
  const double rpe1_deg = mean_of(optimised, 1, "rotation_rad") * 180.0 / kPi;
  const double rpe20_m = mean_of(optimised, 20, "translation_m");
  const double rpe20_deg = mean_of(optimised, 20, "rotation_rad") * 180.0 / kPi;
  const double ate_m = optimised.at("absolute_trajectory_error_best_fit").at("position_m").at("rms").get<double>();
  EXPECT_LT(rpe1_m, bounds.rpe1_m);
  EXPECT_LT(rpe1_deg, bounds.rpe1_deg);
  EXPECT_LT(rpe20_m, bounds.rpe20_m);
  EXPECT_LT(rpe20_deg, bounds.rpe20_deg);
  EXPECT_LT(ate_m, bounds.ate_m);
  // The optimised trajectory is never worse than the odometry it started from.
  const nlohmann::json& odometry = report.at("accuracy").at(clock).at("ODOMETRY");
  EXPECT_LT(ate_m, odometry.at("absolute_trajectory_error_best_fit").at("position_m").at("rms").get<double>());
  std::printf("%s, %s clock: RPE d=1 %.3f m / %.2f deg, d=20 %.3f m / %.2f deg, ATE %.3f m\n", name.c_str(), clock,
              rpe1_m, rpe1_deg, rpe20_m, rpe20_deg, ate_m);
  return ate_m;
}

void map_building(const std::string& name, const Bounds& bounds, const std::vector<std::string>& flags = {}) {
  const std::filesystem::path carmen = shared_data_dir() / "radish" / (name + "-corrected.log.gz");
  if (!std::filesystem::exists(carmen)) {
    GTEST_SKIP() << "Radish data not found at " << carmen << " (set BOTLAB_SHARED_DATA to the folder holding radish/)";
  }
  const std::string log = (scratch_dir("slam_building") / (name + ".log")).string();
  carmen::import_carmen_log(carmen.string(), log, carmen::CarmenImportOptions{});
  std::vector<std::string> args{"--log", log};
  args.insert(args.end(), flags.begin(), flags.end());
  const nlohmann::json r = run_slam(args);
  EXPECT_EQ(r.at("scans").at("processed"), r.at("scans").at("received"));
  const double log_time_ate_m = check_clock(name, r, "log-time", bounds.log_time);
  const double scan_time_ate_m = check_clock(name, r, "lidar-offset", bounds.scan_time);
  // The clocks differ only where poses are published late: none is.
  EXPECT_NEAR(scan_time_ate_m, log_time_ate_m, 1e-9);
  const double agreement = r.at("accuracy").at("map_agreement_with_truth_map").at("agreement").get<double>();
  EXPECT_GT(agreement, bounds.agreement);
  EXPECT_GE(r.at("loop_closure").at("closures").get<std::size_t>(), bounds.min_closures);
  // The final optimisation ran and tied revisited nodes to the submaps near them.
  const std::size_t final_closures = r.at("loop_closure").at("final_closures").get<std::size_t>();
  EXPECT_GE(final_closures, bounds.min_closures);
  std::printf("%s: map agreement %.3f, %zu final closures\n", name.c_str(), agreement, final_closures);
}

// Measured (seed 1), both clocks, defaults (the local constraints, the final optimisation, the
// online closures at 30x, the front end's jumps given the odometry's step): 0.025 m / 0.23 deg,
// 0.091 m / 0.50 deg, ATE 0.077 m; agreement 0.968 (without the jump test, `--loop-jump-mahalanobis2
// 0`: 0.026 m, 0.093 m, ATE 0.081 m, 0.966; closures at the match's own covariance too: 0.027 m,
// 0.099 m, ATE 0.088 m, 0.964; without the final optimisation as well: ATE 0.094 m, 0.963; without
// the local constraints too: 0.123 m, ATE 0.134 m, 0.960).
TEST(SlamBuilding, Aces) {
  map_building("aces", {{0.028, 0.28, 0.105, 0.60, 0.095}, {0.028, 0.28, 0.105, 0.60, 0.095}, 0.96, 5});
}

// The front end tracking in the local submap (`--track-in-local-submap 1`, not the default: csail
// is worse with it). Measured (seed 1): 0.025 m / 0.21 deg, 0.088 m / 0.45 deg, ATE 0.079 m, agreement
// 0.968 (without the jump test: 0.025 m, 0.088 m, ATE 0.076 m; closures at the match's own covariance
// too: 0.024 m, 0.088 m, ATE 0.078 m).
TEST(SlamBuilding, AcesTrackingInTheLocalSubmap) {
  map_building("aces", {{0.028, 0.28, 0.10, 0.55, 0.095}, {0.028, 0.28, 0.10, 0.55, 0.095}, 0.95, 5},
               {"--track-in-local-submap", "1"});
}

// Measured (seed 1), both clocks, defaults: 0.022 m / 0.51 deg, 0.093 m / 0.76 deg, ATE 0.083 m;
// agreement 0.956 (without the jump test: 0.022 m / 0.51 deg, 0.091 m, ATE 0.084 m, 0.955; closures
// at the match's own covariance too: 0.023 m / 0.53 deg, 0.106 m, ATE 0.113 m, 0.949; without the
// final optimisation as well: 0.109 m, ATE 0.122 m, 0.947; without the local constraints too:
// 0.139 m / 1.00 deg, 0.184 m, 0.939).
TEST(SlamBuilding, Csail) {
  map_building("csail", {{0.026, 0.60, 0.11, 0.95, 0.10}, {0.026, 0.60, 0.11, 0.95, 0.10}, 0.95, 15});
}

// Measured (seed 1), both clocks, defaults (the local constraints, the closures' local maps from
// the nodes' scans, the final optimisation, the online closures at 30x, the jump test): 0.008 m /
// 0.40 deg, 0.033 m / 0.67 deg, ATE 0.061 m (without the jump test: 0.032 m, ATE 0.062 m); agreement
// 0.952 (0.951 without the jump test; closures at the match's own covariance: 0.033 m, ATE
// 0.059 m, 0.951; 0.952 without the final optimisation; without the local constraints: 0.007 m /
// 0.39 deg, ATE 0.064 m).
TEST(SlamBuilding, Freiburg079) {
  map_building("freiburg-079", {{0.010, 0.46, 0.040, 0.80, 0.08}, {0.010, 0.46, 0.040, 0.80, 0.08}, 0.945, 50});
}

}  // namespace
}  // namespace botlab::test
