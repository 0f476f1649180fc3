// The restart policy's decisions, and the supervisor over real child processes (sh, sleep):
// a child that dies is restarted with backoff up to the limit, a finished one is left alone, a
// program that cannot start stops the bring-up, stop_all goes in reverse order with the hook
// before each stop, and a child that ignores SIGTERM is killed.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "botlab/robot/process_table.hpp"
#include "botlab/robot/restart_policy.hpp"

namespace rb = botlab::robot;
namespace fs = std::filesystem;

namespace {

rb::ProgramExit failure(double ran_s, bool first_run = false) {
  rb::ProgramExit e;
  e.code = 1;
  e.ran_s = ran_s;
  e.first_run = first_run;
  return e;
}

rb::ProgramSpec shell(const std::string& name, const std::string& script, const std::string& output = "") {
  return {name, {"/bin/sh", "-c", script}, output};
}

// Polls until done() or the timeout; true if done.
template <class Done>
bool poll_until(rb::Supervisor& s, Done done, double timeout_s = 10.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    s.poll();
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class SupervisorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("botlab_supervisor_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    policy_.restart_delay_s = 0.02;
    policy_.restart_delay_max_s = 0.08;
    policy_.startup_grace_s = 0.0;
    policy_.stop_timeout_s = 0.5;
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  rb::RestartPolicy policy_;
  std::vector<std::string> log_;
  rb::Supervisor::Log logger() {
    return [this](const std::string& line) { log_.push_back(line); };
  }
};

}  // namespace

TEST(RestartPolicy, SuccessFinishesFailureRestartsWithDoublingDelayUpToTheLimit) {
  rb::RestartPolicy p;  // 5 restarts, 1 s doubling to 16 s
  rb::ProgramExit ok;
  ok.ran_s = 3;
  EXPECT_EQ(rb::decide_restart(p, ok, 0).kind, rb::RestartDecision::Kind::kFinished);
  int failures = 0;
  const double expected_delays[] = {1, 2, 4, 8, 16};
  for (double expected : expected_delays) {
    const rb::RestartDecision d = rb::decide_restart(p, failure(5.0), failures);
    ASSERT_EQ(d.kind, rb::RestartDecision::Kind::kRestart);
    EXPECT_DOUBLE_EQ(d.delay_s, expected);
    failures = d.failures;
  }
  const rb::RestartDecision last = rb::decide_restart(p, failure(5.0), failures);
  EXPECT_EQ(last.kind, rb::RestartDecision::Kind::kFatal);
  EXPECT_NE(last.reason.find("gave up after 5 restarts"), std::string::npos) << last.reason;
}

TEST(RestartPolicy, DelayIsCappedAndAStableRunClearsTheCount) {
  rb::RestartPolicy p;
  p.max_restarts = 100;
  p.restart_delay_max_s = 5;
  EXPECT_DOUBLE_EQ(rb::decide_restart(p, failure(1.0), 10).delay_s, 5.0);
  const rb::RestartDecision after_stable = rb::decide_restart(p, failure(p.stable_after_s), 10);
  EXPECT_EQ(after_stable.failures, 1);
  EXPECT_DOUBLE_EQ(after_stable.delay_s, p.restart_delay_s);
}

TEST(RestartPolicy, FailingSoonAfterTheFirstStartIsFatalLaterItIsNot) {
  rb::RestartPolicy p;  // 2 s grace
  EXPECT_EQ(rb::decide_restart(p, failure(0.5, true), 0).kind, rb::RestartDecision::Kind::kFatal);
  EXPECT_EQ(rb::decide_restart(p, failure(2.5, true), 0).kind, rb::RestartDecision::Kind::kRestart);
  EXPECT_EQ(rb::decide_restart(p, failure(0.5, false), 1).kind, rb::RestartDecision::Kind::kRestart);
  rb::ProgramExit crash;
  crash.signaled = true;
  crash.code = SIGSEGV;
  EXPECT_EQ(rb::describe(crash), "killed by SIGSEGV");
}

TEST(RestartPolicy, BadPoliciesAreRejectedNamingTheField) {
  rb::RestartPolicy p;
  p.restart_delay_max_s = 0.5;
  try {
    p.check();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("restart_delay_max_s"), std::string::npos);
  }
}

TEST_F(SupervisorTest, AChildThatDiesIsRestartedUpToTheLimitThenTheSupervisorFails) {
  policy_.max_restarts = 3;
  const fs::path runs = dir_ / "runs";
  rb::Supervisor s({shell("crasher", "echo run >> " + runs.string() + "; echo 'lost the device' >&2; exit 3",
                          (dir_ / "crasher.log").string())},
                   policy_, logger());
  s.start_all();
  ASSERT_TRUE(poll_until(s, [&] { return s.failed(); }));
  EXPECT_EQ(s.program("crasher").starts, 4);  // the first run and 3 restarts
  EXPECT_EQ(s.program("crasher").state, rb::ProgramState::kFailed);
  EXPECT_EQ(read_file(runs), "run\nrun\nrun\nrun\n");
  EXPECT_NE(s.failure().find("gave up after 3 restarts"), std::string::npos) << s.failure();
  EXPECT_NE(s.failure().find("lost the device"), std::string::npos) << "the program's last words: " << s.failure();
  EXPECT_EQ(s.total_restarts(), 3);
}

TEST_F(SupervisorTest, RestartsWaitTheBackoffDelay) {
  policy_.max_restarts = 2;
  policy_.restart_delay_s = 0.2;
  policy_.restart_delay_max_s = 0.4;
  const fs::path times = dir_ / "times";
  rb::Supervisor s({shell("crasher", "date +%s.%N >> " + times.string() + "; exit 1")}, policy_, logger());
  s.start_all();
  ASSERT_TRUE(poll_until(s, [&] { return s.failed(); }));
  std::ifstream in(times);
  double t0 = 0, t1 = 0, t2 = 0;
  in >> t0 >> t1 >> t2;
  EXPECT_GE(t1 - t0, 0.2);  // first restart after 0.2 s
  EXPECT_GE(t2 - t1, 0.4);  // second after 0.4 s
}

TEST_F(SupervisorTest, AFinishedChildIsNotRestartedAndTheOthersRunOn) {
  rb::Supervisor s({shell("oneshot", "exit 0"), {"sleeper", {"sleep", "30"}, ""}}, policy_, logger());
  s.start_all();
  ASSERT_TRUE(poll_until(s, [&] { return s.program("oneshot").state == rb::ProgramState::kFinished; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  s.poll();
  EXPECT_EQ(s.program("oneshot").starts, 1);
  EXPECT_EQ(s.program("sleeper").state, rb::ProgramState::kRunning);
  EXPECT_FALSE(s.failed());
  EXPECT_FALSE(s.all_finished());
  EXPECT_EQ(s.stop_all(), (std::vector<std::string>{"sleeper"}));
}

TEST_F(SupervisorTest, AProgramThatFailsAtItsFirstStartStopsTheBringUp) {
  policy_.startup_grace_s = 5.0;
  rb::Supervisor s({{"missing", {(dir_ / "no_such_program").string()}, ""}, shell("bad_option", "exit 2")}, policy_,
                   logger());
  s.start_all();
  ASSERT_TRUE(poll_until(s, [&] { return s.failed(); }));
  EXPECT_NE(s.failure().find("failed at start (exit 127"), std::string::npos) << s.failure();
  bool said_why = false;
  for (const auto& line : log_)
    said_why |= line.find("cannot run") != std::string::npos && line.find("No such file") != std::string::npos;
  EXPECT_TRUE(said_why) << "the log says the program could not be run";
  s.poll();
  EXPECT_EQ(s.program("missing").starts, 1);
}

TEST_F(SupervisorTest, StopAllGoesInReverseOrderCallingTheHookBeforeEachStop) {
  const fs::path record = dir_ / "record";
  std::vector<rb::ProgramSpec> specs;
  for (const std::string name : {"bridge", "lidar", "slam", "motion_controller"}) {
    specs.push_back(shell(name, "trap 'echo stop " + name + " >> " + record.string() + "; exit 0' TERM; echo start " +
                                    name + " >> " + record.string() + "; while :; do sleep 0.01; done"));
  }
  rb::Supervisor s(std::move(specs), policy_, logger());
  s.start_all();
  // Every child has written its start line (the trap is set before it).
  ASSERT_TRUE(poll_until(s, [&] {
    const std::string text = read_file(record);
    return std::count(text.begin(), text.end(), '\n') == 4;
  }));
  std::vector<std::string> hooks;
  const auto order = s.stop_all([&](const std::string& name) {
    hooks.push_back(name);
    std::ofstream(record, std::ios::app) << "hook " << name << "\n";
  });
  const std::vector<std::string> expected{"motion_controller", "slam", "lidar", "bridge"};
  EXPECT_EQ(order, expected);
  EXPECT_EQ(hooks, expected);
  const std::string text = read_file(record);
  const std::string tail = text.substr(text.find("hook"));
  EXPECT_EQ(tail,
            "hook motion_controller\nstop motion_controller\nhook slam\nstop slam\nhook lidar\nstop lidar\n"
            "hook bridge\nstop bridge\n");
  for (const auto& p : s.programs()) EXPECT_EQ(p.state, rb::ProgramState::kStopped);
}

TEST_F(SupervisorTest, ChildrenAreInTheirOwnProcessGroupsSoCtrlCReachesOnlyTheSupervisor) {
  rb::Supervisor s({{"sleeper", {"sleep", "30"}, ""}}, policy_, logger());
  s.start_all();
  const pid_t pid = s.program("sleeper").pid;
  EXPECT_EQ(getpgid(pid), pid);
  EXPECT_NE(getpgid(pid), getpgrp());
  s.stop_all();
}

TEST_F(SupervisorTest, AChildIgnoringSigtermIsKilledAfterTheTimeout) {
  policy_.stop_timeout_s = 0.3;
  const fs::path ready = dir_ / "ready";
  rb::Supervisor s({shell("stubborn", "trap '' TERM; touch " + ready.string() + "; while :; do sleep 0.01; done")},
                   policy_, logger());
  s.start_all();
  ASSERT_TRUE(poll_until(s, [&] { return fs::exists(ready); }));
  const auto t0 = std::chrono::steady_clock::now();
  s.stop_all();
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(took_s, 0.3);
  EXPECT_EQ(s.program("stubborn").last_exit, "killed by SIGKILL");
}

TEST_F(SupervisorTest, AStoppedSupervisorStartsNothingWaitingToRestart) {
  policy_.restart_delay_s = 5.0;
  policy_.restart_delay_max_s = 5.0;
  rb::Supervisor s({shell("crasher", "exit 1")}, policy_, logger());
  s.start_all();
  ASSERT_TRUE(poll_until(s, [&] { return s.program("crasher").state == rb::ProgramState::kWaitingToRestart; }));
  EXPECT_TRUE(s.stop_all().empty());
  EXPECT_EQ(s.program("crasher").state, rb::ProgramState::kStopped);
  s.poll();
  EXPECT_EQ(s.program("crasher").starts, 1);
}

TEST(SupervisorOutput, LastOutputLineIsTheLastNonEmptyLine) {
  const fs::path p = fs::temp_directory_path() / ("botlab_last_line_" + std::to_string(getpid()));
  std::ofstream(p) << "first\nsecond line\n\n";
  EXPECT_EQ(rb::Supervisor::last_output_line(p.string()), "second line");
  fs::remove(p);
  EXPECT_EQ(rb::Supervisor::last_output_line(p.string()), "");
}

TEST_F(SupervisorTest, ChildrenRunWithTheirNiceIncrement) {
  const fs::path niceness = dir_ / "nice";
  rb::ProgramSpec spec = shell("nicer", "nice > " + niceness.string());
  spec.nice_increment = 4;
  rb::Supervisor s({spec}, policy_, logger());
  s.start_all();
  ASSERT_TRUE(poll_until(s, [&] { return s.program("nicer").state == rb::ProgramState::kFinished; }));
  EXPECT_EQ(std::stoi(read_file(niceness)), nice(0) + 4);
}
