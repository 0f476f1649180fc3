// The report's experiments (sim/experiments, scripts/experiments): their numeric claims as
// assertions, on the same code the experiment program runs, with fixed seeds. And the plotting
// end to end when Debian's matplotlib is there.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../../support/run_command.hpp"

#include "mbot_core/gyrodometry.h"
#include "sim/experiments/body_step_experiment.hpp"
#include "sim/experiments/calibration_experiment.hpp"
#include "sim/experiments/gyrodometry_experiment.hpp"
#include "sim/experiments/rtr_experiments.hpp"
#include "sim/experiments/wheel_step_experiment.hpp"

namespace botlab::sim::experiments {
namespace {

namespace fs = std::filesystem;

double from_start(const Pose2& p) { return std::hypot(p.x, p.y); }

TEST(CalibrationExperiment, TheLongSweepRecoversEveryTrueFitWithin2Percent) {
  for (uint64_t seed : {1, 2}) {
    RunSetup setup;
    setup.seed = seed;
    const CalibrationResult r = run_calibration_experiment(setup);
    EXPECT_LT(r.experiment.worst_error, 0.02) << "seed " << seed;
    EXPECT_EQ(r.experiment.duty.size(), 64u);
    // The firmware's own sweep (0.6 s settle: 6 motor time constants, 0.5 s windows, 36 s):
    // slopes within 1%, intercepts within 5% (the 2% motor noise on a 0.07 m/s intercept;
    // seeds 1-8 measured 2.1-5.0% worst). A 0.2 s settle was biased ~11% low.
    for (const FitComparison* f :
         {&r.firmware.left_forward, &r.firmware.left_backward, &r.firmware.right_forward, &r.firmware.right_backward}) {
      EXPECT_LT(std::abs(f->slope_error), 0.015) << "seed " << seed;
    }
    EXPECT_LT(r.firmware.worst_error, 0.06) << "seed " << seed;
    EXPECT_NEAR(r.firmware.duration_s, 36.0, 0.5) << "seed " << seed;
  }
  // Without noise the sweep is exact to the firmware's float arithmetic and tick quantum.
  RunSetup ideal;
  ideal.noise = NoisePreset::kIdeal;
  EXPECT_LT(run_calibration_experiment(ideal).experiment.worst_error, 0.002);
}

TEST(WheelStepExperiment, FeedforwardAloneLeavesAnErrorThatFeedbackRemoves) {
  const WheelStepResult r = run_wheel_step_experiment(RunSetup{});
  ASSERT_EQ(r.runs.size(), 4u);
  const WheelStepRun& ff = r.runs[0];
  const WheelStepRun& report = r.runs[1];
  const WheelStepRun& pid = r.runs[2];
  ASSERT_EQ(ff.gains.name, "ff-only");
  ASSERT_EQ(pid.gains.name, "ff-pid");
  // The motors are 7.5% weaker than calibrated (11.1 V vs 12 V): FF alone falls short.
  EXPECT_GT(ff.worst_steady_state_error, 0.05);
  // The report's PD (no integral) halves it but cannot remove it: it does not meet the claim.
  EXPECT_LT(report.worst_steady_state_error, ff.worst_steady_state_error);
  EXPECT_GT(report.worst_steady_state_error, 0.02);
  EXPECT_FALSE(report.meets_claim);
  // FF + PID (kp 4, ki 15, kd 0.1): within 2% in 0.5 s, overshoot < 10%, on every step.
  EXPECT_TRUE(pid.meets_claim);
  EXPECT_LT(pid.worst_steady_state_error, 0.02);
  EXPECT_GE(pid.worst_settling_time_s, 0.0);
  EXPECT_LE(pid.worst_settling_time_s, 0.5);
  EXPECT_LT(pid.worst_overshoot, 0.10);
}

TEST(OdometryRectangleExperiment, OdometryClosesTheRectangleAndTheTruthIsCentimetresOff) {
  const RectangleResult r = run_odometry_rectangle_experiment(RunSetup{});
  ASSERT_TRUE(r.run.done);
  EXPECT_LT(from_start(r.run.final_odometry), 0.02);  // 1 cm waypoints
  EXPECT_EQ(r.run.lap_end_s.size(), 2u);
  EXPECT_GT(r.run.errors.final_position_m, 0.01);  // the realistic robot's odometry drifts
  EXPECT_LT(r.run.errors.final_position_m, 0.15);  // but by centimetres on 2.2 m of driving
  EXPECT_LT(r.run.errors.rms_position_m, 0.08);
  EXPECT_EQ(r.run.collisions, 0u);
  RunSetup ideal;
  ideal.noise = NoisePreset::kIdeal;
  EXPECT_LT(run_odometry_rectangle_experiment(ideal).run.errors.max_position_m, 0.002);
}

TEST(GyrodometryExperiment, BumpHeadingErrorIsAtLeast5xSmallerWithTheFirmwareDefault) {
  for (uint64_t seed : {1, 2, 3}) {
    RunSetup setup;
    setup.seed = seed;
    const GyrodometryResult r = run_gyrodometry_experiment(setup);
    ASSERT_EQ(r.runs.size(), 2u);
    const GyrodometryRun& report = r.runs[0];
    const GyrodometryRun& tuned = r.runs[1];
    ASSERT_EQ(tuned.threshold_rad, mbot_gyrodometry_default_params().threshold_rad);
    // 3 bumps of 12.5 mm phantom travel: 3 x 80 mrad that odometry misses.
    EXPECT_NEAR(report.plain_bump_error_rad, 0.24, 0.03) << seed;
    // The report's 0.109 rad per update never fires at 100 Hz.
    EXPECT_EQ(report.gyro_updates, 0u) << seed;
    EXPECT_NEAR(report.ratio, 1.0, 1e-9) << seed;
    EXPECT_GE(tuned.ratio, 5.0) << seed;
    EXPECT_GT(tuned.gyro_updates, 0u) << seed;
    EXPECT_LE(tuned.gyro_updates, 20u) << seed;  // only during the bumps (3 x 5-6 updates)
    EXPECT_LT(tuned.gyro_final_error_rad, report.gyro_final_error_rad / 2.0) << seed;
  }
}

TEST(BodyStepExperiment, StepsReachWhatTheRobotCanDo) {
  const BodyStepResult r = run_body_step_experiment(RunSetup{});
  ASSERT_EQ(r.runs.size(), 7u);
  for (const BodyStepRun& run : r.runs) {
    const double error = (run.reached - run.expected) / run.expected;
    if (run.turn && run.gains == "report" && run.command < 0.5) {
      // pi/8 rad/s is +-0.03 m/s per wheel: the report's kd limit-cycles there and turns fast.
      EXPECT_GT(error, 0.05) << run.name;
      continue;
    }
    EXPECT_LT(std::abs(error), 0.03) << run.name;
    EXPECT_GT(run.rise_time_s, 0.0) << run.name;
  }
  // 1.0 m/s is beyond the duty limit: the robot tops out below the firmware's 0.8 m/s.
  EXPECT_LT(r.runs[2].reached, 0.8);
  EXPECT_GT(r.runs[2].reached, 0.7);
  // pi rad/s wraps the heading more than once in 3 s; odometry follows it.
  EXPECT_LT(r.runs[5].final_heading_error_rad, 0.3);
}

TEST(RtrSquareExperiment, ClosesWithinCentimetresOfItsPoseWhileDeadReckoningDrifts) {
  const SquareResult r = run_rtr_square_experiment(RunSetup{});
  ASSERT_TRUE(r.on_odometry.done);
  ASSERT_TRUE(r.on_true_pose.done);
  // The controller closes the loop in the pose it follows (its threshold is 5 cm).
  EXPECT_LT(from_start(r.on_odometry.final_odometry), 0.05);
  EXPECT_LT(from_start(r.on_true_pose.final_truth), 0.05);
  // On odometry the true path drifts, more with every lap.
  ASSERT_EQ(r.on_odometry.lap_end_truth_distance_m.size(), 4u);
  for (std::size_t i = 1; i < 4; ++i) {
    EXPECT_GT(r.on_odometry.lap_end_truth_distance_m[i], r.on_odometry.lap_end_truth_distance_m[i - 1]);
  }
  EXPECT_GT(from_start(r.on_odometry.final_truth), 0.2);
  EXPECT_LT(from_start(r.on_odometry.final_truth), 1.0);
  EXPECT_EQ(r.on_odometry.watchdog_stops, 0u);
  EXPECT_EQ(r.on_odometry.collisions, 0u);
}

using Command = botlab::test::CommandResult;

// Runs a whole shell command line; output is stdout and stderr.
Command shell(const std::string& cmd) { return botlab::test::run_command(cmd, ""); }

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("botlab_experiments_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ExperimentProgram, RtrSquareLogIsExactlyTheBotlabSimCommandsLog) {
  const fs::path dir = scratch("rtr");
  const Command e = shell(std::string(BOTLAB_SIM_EXPERIMENT_EXE) + " rtr-square --seed 3 --out-dir " + dir.string());
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const Command s = shell(std::string(BOTLAB_SIM_EXE) + " --world " + BOTLAB_SOURCE_DIR +
                          "/data/worlds/open_arena_12mx12m_5cm.map --rtr-square 1 --laps 4 "
                          "--duration 150 --seed 3 --quiet --out " +
                          (dir / "cli.log").string());
  ASSERT_EQ(s.exit_code, 0) << s.output;
  const auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = slurp(dir / "rtr-square.log");
  EXPECT_GT(a.size(), 1000000u);
  EXPECT_TRUE(a == slurp(dir / "cli.log"));
  EXPECT_TRUE(fs::exists(dir / "rtr-square.json"));
  EXPECT_TRUE(fs::exists(dir / "rtr-square_odometry.csv"));
  fs::remove_all(dir);
}

TEST(ExperimentPlots, PlotScriptWritesAPngWithDebiansMatplotlib) {
  if (shell("/usr/bin/python3 -c 'import matplotlib, numpy'").exit_code != 0) {
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib/numpy (apt-get install python3-matplotlib "
                    "python3-numpy, as scripts/setup.sh does): plot not checked";
  }
  const fs::path dir = scratch("plot");
  const Command e = shell(std::string(BOTLAB_SIM_EXPERIMENT_EXE) + " gyrodometry --out-dir " + dir.string());
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const Command p = shell("/usr/bin/python3 " + std::string(BOTLAB_SOURCE_DIR) +
                          "/scripts/experiments/plot.py gyrodometry " + dir.string());
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const fs::path png = dir / "gyrodometry.png";
  ASSERT_TRUE(fs::exists(png)) << p.output;
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  EXPECT_EQ(std::string(magic, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(fs::file_size(png), 10000u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace botlab::sim::experiments
