// The particle filter's thread count changes no output: the slam program's output log (poses,
// particles, maps) is byte for byte the same with 1 and 2 filter threads, in localization (with a
// known start and globally) and in full SLAM, on the real square log.
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "tests/integration/slam/slam_test_support.hpp"

namespace botlab::test {
namespace {

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expect_same_output_for_one_and_two_threads(const std::string& name, std::vector<std::string> args) {
  const auto dir = scratch_dir("slam_threads_" + name);
  auto run = [&](const std::string& threads) {
    const std::string out = (dir / (threads + ".log")).string();
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--log", real_log("sweep_drive_square_10mx10m_5cm"), "--out", out, "--threads", threads});
    run_slam(a);
    return bytes_of(out);
  };
  const std::string one = run("1"), two = run("2");
  ASSERT_GT(one.size(), 1000u) << name;
  EXPECT_TRUE(one == two) << name << ": the output log differs between 1 and 2 threads";
}

TEST(SlamThreads, LocalizationOutputIsTheSameWithOneAndTwoThreads) {
  BOTLAB_REQUIRE_SHARED_DATA();
  expect_same_output_for_one_and_two_threads(
      "localization", {"--localization-only", real_map("drive_square_10mx10m_5cm"), "--num-particles", "1000"});
}

TEST(SlamThreads, GlobalLocalizationOutputIsTheSameWithOneAndTwoThreads) {
  BOTLAB_REQUIRE_SHARED_DATA();
  expect_same_output_for_one_and_two_threads(
      "global", {"--localization-only", real_map("drive_square_10mx10m_5cm"), "--global-localization"});
}

TEST(SlamThreads, FullSlamOutputIsTheSameWithOneAndTwoThreads) {
  BOTLAB_REQUIRE_SHARED_DATA();
  expect_same_output_for_one_and_two_threads("full", {"--num-particles", "500"});
}

}  // namespace
}  // namespace botlab::test
