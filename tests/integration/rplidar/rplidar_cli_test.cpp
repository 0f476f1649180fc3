// rplidar_emulator and rplidar_driver as a user runs them: two processes, the device a symlink
// to the emulator's pseudo-terminal, the driver's LCM on file:// (a log), compared with the
// emulator's truth log; faults scheduled with --fault; exit codes and messages checked.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <thread>

#include "botlab/messages/log_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/test_paths.hpp"
#include "truth_match.hpp"

extern char** environ;

namespace botlab::rplidar {
namespace {

// Runs the emulator in the background for the test's lifetime.
class EmulatorProcess {
 public:
  explicit EmulatorProcess(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    std::string exe = RPLIDAR_EMULATOR_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~EmulatorProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
};

bool wait_for(const std::filesystem::path& p) {
  for (int i = 0; i < 200 && !std::filesystem::exists(p); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return std::filesystem::exists(p);
}

std::vector<lcmtypes::lidar_t> read_scans(const std::string& path, const std::string& channel) {
  std::vector<lcmtypes::lidar_t> out;
  for (const auto& e : read_log_file(path)) {
    if (e.channel != channel) continue;
    lcmtypes::lidar_t m;
    if (m.decode(e.data.data(), 0, static_cast<int>(e.data.size())) > 0) out.push_back(m);
  }
  return out;
}

class RplidarCli : public ::testing::Test {
 public:
  void SetUp() override {
    dir_ = test::scratch_dir("rplidar_cli");
    world_ = (test::source_dir() / "data/worlds/room_boxes_5mx4m_5cm.map").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
  std::string world_;
};

void run_and_compare(
    const std::string& mode, const std::string& model, const std::string& baud, const std::vector<std::string>& faults,
    const RplidarCli& t,
    const std::function<void(const test::CommandResult&, const testing::MatchReport&, size_t)>& check) {
  const std::string dev = t.path("ttyRPLIDAR_" + mode);
  std::vector<std::string> args{
      "--world", "",       "--pose", "0.3,0.1,1.0", "--model", model,         "--baud",
      baud,      "--link", dev,      "--duration",  "6",       "--truth-log", t.path("truth_" + mode + ".log")};
  args[1] = (test::source_dir() / "data/worlds/room_boxes_5mx4m_5cm.map").string();
  for (const auto& f : faults) {
    args.push_back("--fault");
    args.push_back(f);
  }
  EmulatorProcess emulator(args);
  ASSERT_TRUE(emulator.started());
  ASSERT_TRUE(wait_for(dev));
  const std::string out_log = t.path("driver_" + mode + ".log");
  const auto result = test::run_command(
      RPLIDAR_DRIVER_EXE, "--device " + dev + " --baud " + baud + " --mode " + mode +
                              " --duration 4.5 --reconnect-max 0.2 --lcm-url 'file://" + out_log + "?mode=w'");
  EXPECT_EQ(emulator.wait(), 0);
  const auto scans = read_scans(out_log, "LIDAR");
  testing::TruthRays truth;
  for (const auto& m : read_scans(t.path("truth_" + mode + ".log"), "LIDAR_TRUTH")) truth.add(m, mode == "express");
  testing::MatchReport report;
  for (const auto& s : scans) {
    truth.check(s, mode == "express" ? testing::express_tolerance() : testing::standard_tolerance(), report);
  }
  check(result, report, scans.size());
}

TEST_F(RplidarCli, BothModesOverTheProgramsMatchTheTruthLog) {
  for (const std::string mode : {"standard", "express"}) {
    SCOPED_TRACE(mode);
    run_and_compare(mode, mode == "express" ? "a2" : "a1", mode == "express" ? "256000" : "115200", {}, *this,
                    [](const test::CommandResult& r, const testing::MatchReport& report, size_t n) {
                      EXPECT_EQ(r.exit_code, 0) << r.output;
                      EXPECT_GE(n, 30u) << r.output;
                      EXPECT_TRUE(report.first_problem.empty()) << report.first_problem << "\n" << r.output;
                      EXPECT_EQ(report.matched, report.rays);
                      EXPECT_NE(r.output.find("device: model"), std::string::npos) << r.output;
                      EXPECT_NE(r.output.find("rev/s"), std::string::npos) << r.output;
                    });
  }
}

TEST_F(RplidarCli, ScheduledFaultsAreSurvivedAndCounted) {
  run_and_compare("standard", "a1", "115200", {"1.0=garbage:700", "1.5=drop:3", "2.0=unplug:0.5", "3.2=stall:1.2"},
                  *this, [](const test::CommandResult& r, const testing::MatchReport& report, size_t n) {
                    EXPECT_EQ(r.exit_code, 0) << r.output;
                    EXPECT_GE(n, 15u) << r.output;
                    EXPECT_TRUE(report.first_problem.empty()) << report.first_problem << "\n" << r.output;
                    EXPECT_NE(r.output.find("lost "), std::string::npos) << r.output;
                    EXPECT_NE(r.output.find("(reconnect 1)"), std::string::npos) << r.output;
                    EXPECT_NE(r.output.find("no revolution for"), std::string::npos) << r.output;
                  });
}

TEST_F(RplidarCli, PersistentHealthErrorExitsNonZeroNamingTheCode) {
  const std::string dev = path("ttyRPLIDAR_health");
  EmulatorProcess emulator(
      {"--world", world_, "--link", dev, "--duration", "5", "--fault", "0=health:error:0x1234:sticky"});
  ASSERT_TRUE(emulator.started());
  ASSERT_TRUE(wait_for(dev));
  const auto r = test::run_command(RPLIDAR_DRIVER_EXE, "--device " + dev + " --duration 8 --lcm-url memq://");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("code 0x1234"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sending RESET"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("again after a reset"), std::string::npos) << r.output;
}

TEST_F(RplidarCli, BadArgumentsAreRefused) {
  auto r = test::run_command(RPLIDAR_DRIVER_EXE, "--device /dev/null --mode fast");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--mode"), std::string::npos) << r.output;
  r = test::run_command(RPLIDAR_EMULATOR_EXE, "--world " + world_ + " --duration 1 --fault 1=explode:3");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("unknown fault 'explode:3'"), std::string::npos) << r.output;
  r = test::run_command(RPLIDAR_EMULATOR_EXE, "--world " + world_ + " --duration 1 --standard-sample-us 300");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("standard_sample_us"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace botlab::rplidar
