// rplidar_driver's node and the emulated RPLidar in one process: the emulator on a
// pseudo-terminal (through a symlink, as udev names a device), the driver's LidarNode reading it
// and publishing lidar_t on memq://. One thread steps both, so faults land at known moments.
// Every published ray must be a ray the simulator's lidar model cast, within the protocol's
// quantisation; every fault must be survived and counted. Waits are for conditions with
// generous wall-clock limits; assertions are on values and counts.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <functional>
#include <memory>

#include <lcm/lcm-cpp.hpp>

#include "botlab/drivers/rplidar/lidar_node.hpp"
#include "sim/rplidar/emulator_runner.hpp"
#include "tests/support/test_paths.hpp"
#include "truth_match.hpp"

namespace botlab::rplidar {
namespace {

using namespace std::chrono_literals;
namespace emu = sim::rplidar;

struct Recorder {
  std::vector<lcmtypes::lidar_t> scans;
  void on_lidar(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::lidar_t* m) { scans.push_back(*m); }
};

class RplidarLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch_dir("rplidar_loop");
    device_ = (dir_ / "ttyRPLIDAR").string();
    world_ = std::make_unique<sim::World>(
        sim::World::from_map_file((test::source_dir() / "data/worlds/room_boxes_5mx4m_5cm.map").string()));
    ASSERT_TRUE(lcm_.good());
    lcm_.subscribe("LIDAR", &Recorder::on_lidar, &rec_);
  }
  void TearDown() override {
    node_.reset();
    emulator_.reset();
    std::filesystem::remove_all(dir_);
  }

  void start(emu::DeviceModel model, ScanMode mode, int baud = 115200) {
    node_.reset();  // the old emulator removes the device symlink when it goes
    emulator_.reset();
    emu::EmulatorOptions eo;
    eo.model = model;
    eo.baud = baud;
    eo.seed = 3;
    const int64_t now = wall_clock_utime_us();
    emulator_ = std::make_unique<emu::EmulatorRunner>(
        eo, *world_,
        [](TimestampUs t) {
          // Turning slowly on the spot near the room's centre.
          const double s = static_cast<double>(t % 100'000'000) * 1e-6;
          return Pose2{0.4, -0.2, 0.3 * s};
        },
        device_, [this](const std::string& l) { emulator_log_.push_back(l); }, now);
    emulator_->device().set_ray_observer([this](const emu::SentRay& r) { truth_.add(r); });
    LidarNodeOptions o;
    o.driver.device = device_;
    o.driver.baud = baud;
    o.driver.mode = mode;
    o.driver.reconnect_initial = 20ms;
    o.driver.reconnect_max = 200ms;
    o.driver.reset_wait = 400ms;
    o.driver.stall_timeout = 1000ms;
    express_ = mode == ScanMode::kExpress;
    node_ = std::make_unique<LidarNode>(lcm_, o, [this](const std::string& l) { log_.push_back(l); });
  }

  // Steps the emulator and the driver until done() or the time limit.
  bool run_until(const std::function<bool()>& done, std::chrono::seconds limit = 20s) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < deadline) {
      emulator_->step(wall_clock_utime_us());
      node_->spin_once(1ms);
      emulator_->step(wall_clock_utime_us());
      lcm_.handleTimeout(0);
      if (node_->driver().failed() || done()) return true;
    }
    return false;
  }
  bool run_scans(size_t n) {
    const size_t target = rec_.scans.size() + n;
    return run_until([&] { return rec_.scans.size() >= target; });
  }
  void apply(const std::string& fault) { emulator_->apply(emu::parse_fault(fault), wall_clock_utime_us()); }

  testing::MatchReport check_all(size_t from = 0) {
    testing::MatchReport report;
    const auto tol = express_ ? testing::express_tolerance() : testing::standard_tolerance();
    for (size_t i = from; i < rec_.scans.size(); ++i) truth_.check(rec_.scans[i], tol, report);
    return report;
  }
  std::string logs() const {
    std::string s;
    for (const auto& l : log_) s += "driver: " + l + "\n";
    for (const auto& l : emulator_log_) s += "emulator: " + l + "\n";
    return s;
  }
  const DriverStats& stats() const { return node_->driver().stats(); }

  std::filesystem::path dir_;
  std::string device_;
  std::unique_ptr<sim::World> world_;
  lcm::LCM lcm_{"memq://"};
  Recorder rec_;
  testing::TruthRays truth_;
  bool express_ = false;
  std::vector<std::string> log_;
  std::vector<std::string> emulator_log_;
  std::unique_ptr<emu::EmulatorRunner> emulator_;
  std::unique_ptr<LidarNode> node_;
};

void expect_whole_turns(const std::vector<lcmtypes::lidar_t>& scans, size_t from, int rays) {
  for (size_t i = from; i < scans.size(); ++i) EXPECT_EQ(scans[i].num_ranges, rays) << "scan " << i;
}

TEST_F(RplidarLoop, StandardScanGivesTheSimulatorsRaysBack) {
  start(emu::DeviceModel::kA1, ScanMode::kStandard);
  ASSERT_TRUE(run_scans(15)) << logs();
  const auto report = check_all();
  EXPECT_EQ(report.matched, report.rays) << report.first_problem;
  EXPECT_TRUE(report.first_problem.empty()) << report.first_problem;
  EXPECT_EQ(report.rays, 200u * report.scans);
  expect_whole_turns(rec_.scans, 0, 200);
  // Per-ray times span the turn (not all equal), and each scan starts after the previous one.
  for (size_t i = 1; i < rec_.scans.size(); ++i) {
    const auto& s = rec_.scans[i];
    EXPECT_NEAR(static_cast<double>(s.times.back() - s.times.front()), 199 * 500.0, 1000.0);
    EXPECT_GT(s.utime, rec_.scans[i - 1].times.back());
  }
  // Some rays have no return (the model's dropouts): 0, not a made-up range.
  size_t zeros = 0;
  for (const auto& s : rec_.scans) {
    for (size_t i = 0; i < s.ranges.size(); ++i) {
      if (s.ranges[i] == 0.0f) {
        ++zeros;
        EXPECT_EQ(s.intensities[i], 0.0f);
      }
    }
  }
  EXPECT_GT(zeros, 0u);
  EXPECT_LT(report.max_time_error_us, 2000.0);
  std::printf("standard: %llu scans, max angle error %.2e rad, range %.2e m, time %.0f us (mean %.0f)\n",
              static_cast<unsigned long long>(report.scans), report.max_angle_error_rad, report.max_range_error_m,
              report.max_time_error_us,
              report.sum_time_error_us / static_cast<double>(std::max<uint64_t>(1, report.matched)));
  EXPECT_EQ(stats().parser.skipped_bytes, 0u);
  EXPECT_EQ(stats().stalls, 0u);
}

TEST_F(RplidarLoop, ExpressScanGivesTheSimulatorsRaysBack) {
  start(emu::DeviceModel::kA2, ScanMode::kExpress, 256000);
  ASSERT_TRUE(run_scans(15)) << logs();
  const auto report = check_all();
  EXPECT_TRUE(report.first_problem.empty()) << report.first_problem;
  EXPECT_EQ(report.matched, report.rays);
  expect_whole_turns(rec_.scans, 0, 400);
  // The A2's motor was started by SET_MOTOR_PWM at the default duty.
  EXPECT_EQ(emulator_->device().motor_pwm(), kDefaultMotorPwm);
  std::printf("express: %llu scans, max angle error %.2e rad, range %.2e m, time %.0f us\n",
              static_cast<unsigned long long>(report.scans), report.max_angle_error_rad, report.max_range_error_m,
              report.max_time_error_us);
  node_->driver().shutdown();
  run_until([] { return false; }, 0s);
  emulator_->step(wall_clock_utime_us());
  EXPECT_EQ(emulator_->device().motor_pwm(), 0);  // motor stopped on shutdown
  EXPECT_FALSE(emulator_->device().scanning());
}

TEST_F(RplidarLoop, GarbageBurstsAreSkippedCountedAndNeverPublished) {
  for (ScanMode mode : {ScanMode::kStandard, ScanMode::kExpress}) {
    SCOPED_TRACE(scan_mode_name(mode));
    start(emu::DeviceModel::kA1, mode);
    ASSERT_TRUE(run_scans(3)) << logs();
    for (int burst = 0; burst < 5; ++burst) {
      apply("garbage:" + std::to_string(200 + 101 * burst));
      ASSERT_TRUE(run_scans(2)) << logs();
    }
    const auto report = check_all();
    EXPECT_TRUE(report.first_problem.empty()) << report.first_problem;
    EXPECT_EQ(report.matched, report.rays);
    const auto& p = stats().parser;
    EXPECT_GE(p.skipped_bytes, 5u * 200u);
    EXPECT_GE(p.resyncs, 5u);
    EXPECT_GE(p.losses(), 5u);
    EXPECT_EQ(emulator_->device().stats().garbage_bytes, 200u * 5 + 101u * 10);
    rec_.scans.clear();
  }
}

TEST_F(RplidarLoop, DroppedBytesAreSurvivedAndCounted) {
  for (ScanMode mode : {ScanMode::kStandard, ScanMode::kExpress}) {
    SCOPED_TRACE(scan_mode_name(mode));
    start(emu::DeviceModel::kA1, mode);
    ASSERT_TRUE(run_scans(3)) << logs();
    for (int k = 0; k < 6; ++k) {
      apply("drop:" + std::to_string(1 + 7 * k));
      ASSERT_TRUE(run_scans(2)) << logs();
    }
    const auto report = check_all();
    EXPECT_TRUE(report.first_problem.empty()) << report.first_problem;
    EXPECT_EQ(report.matched, report.rays);
    EXPECT_GE(stats().parser.losses(), 5u);  // a drop of a whole node's 5 bytes can go unnoticed
    EXPECT_EQ(emulator_->device().stats().dropped_bytes, 6u + 7u * 15u);
    // The turns with a loss are published with the rays that arrived.
    size_t short_turns = 0;
    for (const auto& s : rec_.scans) short_turns += s.num_ranges < (mode == ScanMode::kExpress ? 400 : 200);
    EXPECT_GE(short_turns, 1u);
    rec_.scans.clear();
  }
}

TEST_F(RplidarLoop, StalledMotorIsReportedAndTheScanRestarted) {
  for (ScanMode mode : {ScanMode::kStandard, ScanMode::kExpress}) {
    SCOPED_TRACE(scan_mode_name(mode));
    start(emu::DeviceModel::kA1, mode);
    ASSERT_TRUE(run_scans(3)) << logs();
    apply("stall:1.6");
    const size_t before = rec_.scans.size();
    ASSERT_TRUE(run_until([&] { return stats().stalls >= 1 && rec_.scans.size() >= before + 5; })) << logs();
    EXPECT_GE(stats().scan_starts, 2u);
    bool said = false;
    for (const auto& l : log_) said = said || l.find("no revolution for 1.0 s") != std::string::npos;
    EXPECT_TRUE(said) << logs();
    const auto report = check_all();
    EXPECT_TRUE(report.first_problem.empty()) << report.first_problem;
    EXPECT_EQ(report.matched, report.rays);
    rec_.scans.clear();
    log_.clear();
  }
}

TEST_F(RplidarLoop, ShortStallBelowTheTimeoutKeepsTheScanAndItsTimes) {
  start(emu::DeviceModel::kA1, ScanMode::kStandard);
  ASSERT_TRUE(run_scans(3)) << logs();
  // 0.43 s: the head comes back 0.3 turn further on, the parser sees the angle jump (a whole
  // number of turns would not show; see scan_assembler.hpp) and the clock restarts.
  apply("stall:0.43");
  ASSERT_TRUE(run_scans(6)) << logs();
  EXPECT_EQ(stats().stalls, 0u);
  EXPECT_GE(stats().assembler.clock_restarts, 1u);
  const auto report = check_all();
  EXPECT_TRUE(report.first_problem.empty()) << report.first_problem;
  EXPECT_EQ(report.matched, report.rays);
}

TEST_F(RplidarLoop, MotorOffByDtrSideChannelIsAStallUntilItRunsAgain) {
  start(emu::DeviceModel::kA1, ScanMode::kStandard);
  ASSERT_TRUE(run_scans(2)) << logs();
  apply("dtr:1");
  ASSERT_TRUE(run_until([&] { return stats().stalls >= 1; })) << logs();
  apply("dtr:0");
  const size_t before = rec_.scans.size();
  ASSERT_TRUE(run_scans(3)) << logs();
  EXPECT_GE(rec_.scans.size(), before + 3);
}

TEST_F(RplidarLoop, UnplugAndReplugReopensWithBackoff) {
  start(emu::DeviceModel::kA1, ScanMode::kExpress);
  ASSERT_TRUE(run_scans(3)) << logs();
  apply("unplug:0.8");
  ASSERT_TRUE(run_until([&] { return stats().disconnects >= 1; })) << logs();
  EXPECT_FALSE(std::filesystem::exists(device_));
  const size_t before = rec_.scans.size();
  ASSERT_TRUE(run_until([&] { return rec_.scans.size() >= before + 5; })) << logs();
  EXPECT_EQ(stats().reconnects(), 1u);
  EXPECT_GE(stats().open_failures, 1u);  // attempts while it was away
  EXPECT_EQ(emulator_->unplugs(), 1u);
  const auto report = check_all();
  EXPECT_TRUE(report.first_problem.empty()) << report.first_problem;
}

TEST_F(RplidarLoop, HealthErrorClearedByResetIsReportedAndScanningResumes) {
  start(emu::DeviceModel::kA1, ScanMode::kStandard);
  ASSERT_TRUE(run_scans(2)) << logs();
  apply("health:error:0x8021");
  const size_t before = rec_.scans.size();
  ASSERT_TRUE(run_until([&] { return rec_.scans.size() >= before + 5; })) << logs();
  EXPECT_FALSE(node_->driver().failed());
  EXPECT_EQ(stats().health_errors, 1u);
  EXPECT_EQ(stats().resets, 1u);
  EXPECT_EQ(emulator_->device().stats().resets, 1u);
  EXPECT_GE(stats().parser.unsolicited_bytes, 20u);  // the reboot banner
  bool reported = false;
  for (const auto& l : log_) reported = reported || l.find("code 0x8021") != std::string::npos;
  EXPECT_TRUE(reported) << logs();
}

TEST_F(RplidarLoop, HealthErrorThatPersistsAfterResetFailsTheDriver) {
  start(emu::DeviceModel::kA1, ScanMode::kStandard);
  ASSERT_TRUE(run_scans(2)) << logs();
  apply("health:error:0x0042:sticky");
  ASSERT_TRUE(run_until([&] { return node_->driver().failed(); })) << logs();
  EXPECT_EQ(stats().resets, 1u);
  EXPECT_EQ(stats().health_errors, 2u);
  EXPECT_NE(node_->driver().failure().find("0x0042"), std::string::npos) << node_->driver().failure();
}

TEST_F(RplidarLoop, HealthWarningIsReportedAndScanningGoesOn) {
  start(emu::DeviceModel::kA1, ScanMode::kStandard);
  apply("health:warning:7");
  ASSERT_TRUE(run_scans(3)) << logs();
  EXPECT_EQ(stats().health_warnings, 1u);
  EXPECT_EQ(stats().resets, 0u);
}

}  // namespace
}  // namespace botlab::rplidar
