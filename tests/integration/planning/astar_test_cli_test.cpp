// astar_test on the real BotLab problems: every query of astar passes, every query of the
// well-formed astar-w20 files passes, and the malformed astar-w20/convex_poses.txt is reported
// with its line while the other problems still run.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"

namespace {

namespace fs = std::filesystem;

std::pair<int, std::string> run_astar_test(const std::string& args) {
  auto r = botlab::test::run_command(BOTLAB_ASTAR_TEST_EXE, args);
  return {r.exit_code, r.output};
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

const nlohmann::json* problem(const nlohmann::json& report, const std::string& name) {
  for (const auto& p : report["problems"]) {
    if (p["name"] == name) return &p;
  }
  return nullptr;
}

TEST(AstarTestCli, Botlab2017ProblemsAllPass) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = botlab::test::scratch_dir("astar_test_2017");
  const auto json = dir / "report.json";
  const auto paths = dir / "paths.txt";
  const auto [code, out] = run_astar_test("--data-dir " + botlab::test::botlab_data("astar").string() + " --json " +
                                          json.string() + " --paths-out " + paths.string());
  EXPECT_EQ(code, 0) << out;
  const auto report = read_json(json);
  EXPECT_TRUE(report["clean"].get<bool>());
  ASSERT_EQ(report["problems"].size(), 6u);
  std::size_t queries = 0;
  for (const auto& p : report["problems"]) {
    EXPECT_EQ(p["status"], "pass") << p["name"];
    for (const auto& q : p["queries"]) {
      ++queries;
      EXPECT_TRUE(q["passed"].get<bool>()) << p["name"] << " query " << q["index"] << ": " << q["reason"];
      EXPECT_EQ(q["should_exist"].get<bool>(), q["status"] == "path_found");
    }
  }
  EXPECT_EQ(queries, 30u);
  EXPECT_NE(out.find("PASS  maze"), std::string::npos) << out;
  EXPECT_NE(out.find("Planning time, successful plans [us]"), std::string::npos) << out;

  // Paths file: one line per query, "NAME INDEX x y ...", coordinates in pairs.
  std::ifstream in(paths);
  std::string line;
  std::size_t lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    std::istringstream fields(line);
    std::string name;
    int index = 0;
    ASSERT_TRUE(fields >> name >> index) << line;
    std::size_t numbers = 0;
    double v = 0;
    while (fields >> v) ++numbers;
    const auto* p = problem(report, name);
    ASSERT_NE(p, nullptr) << line;
    const auto& q = (*p)["queries"][static_cast<std::size_t>(index - 1)];
    EXPECT_EQ(numbers, 2 * q["path"].size()) << line;
  }
  EXPECT_EQ(lines, 30u);
}

TEST(AstarTestCli, Botlab2020WellFormedProblemsPassAndTheMalformedOneIsReported) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = botlab::test::scratch_dir("astar_test_2020");
  const auto json = dir / "report.json";
  const auto poses = botlab::test::botlab_data("astar-w20/convex_poses.txt").string();
  const auto [code, out] =
      run_astar_test("--data-dir " + botlab::test::botlab_data("astar-w20").string() + " --json " + json.string());
  EXPECT_EQ(code, 1) << out;  // not clean: one input file is malformed
  EXPECT_NE(out.find("ERROR convex"), std::string::npos) << out;
  EXPECT_NE(out.find(poses + ":4: query 3 has 4 values; expected 5"), std::string::npos) << out;
  const auto report = read_json(json);
  EXPECT_FALSE(report["clean"].get<bool>());
  EXPECT_EQ(report["input_errors"], 1);
  EXPECT_EQ(report["problems_failed"], 0);
  ASSERT_EQ(report["problems"].size(), 6u);
  for (const auto& p : report["problems"]) {
    if (p["name"] == "convex") {
      EXPECT_EQ(p["status"], "error");
      EXPECT_NE(p["error"].get<std::string>().find("convex_poses.txt:4:"), std::string::npos);
      continue;
    }
    EXPECT_EQ(p["status"], "pass") << p["name"];
    for (const auto& q : p["queries"]) {
      EXPECT_TRUE(q["passed"].get<bool>()) << p["name"] << " query " << q["index"] << ": " << q["reason"];
    }
  }
  EXPECT_EQ(report["queries_passed"], report["queries_total"]);
  EXPECT_EQ(report["queries_total"], 23);
}

TEST(AstarTestCli, FailingQueryIsReportedAndExitsNonZero) {
  // A self-made problem whose expectation is wrong: the free map has a path, "0" says none.
  const auto dir = botlab::test::scratch_dir("astar_test_wrong");
  {
    std::ofstream map(dir / "tiny.map");
    map << "0 0 10 10 0.05\n";
    for (int y = 0; y < 10; ++y) {
      for (int x = 0; x < 10; ++x) map << "-100 ";
      map << "\n";
    }
    std::ofstream(dir / "tiny_poses.txt") << "2\n0.1 0.1 0.4 0.4 1\n0.1 0.1 0.4 0.1 0\n";
  }
  const auto [code, out] = run_astar_test("--data-dir " + dir.string() + " --repeats 3");
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("FAIL  tiny       1/2 queries passed"), std::string::npos) << out;
  EXPECT_NE(out.find("FAIL query 2 (tiny_poses.txt:3)"), std::string::npos) << out;
  EXPECT_NE(out.find("none expected"), std::string::npos) << out;
}

TEST(AstarTestCli, UsageErrors) {
  auto [code, out] = run_astar_test("--help");
  EXPECT_EQ(code, 0);
  EXPECT_NE(out.find("Exit status"), std::string::npos) << out;
  std::tie(code, out) = run_astar_test("--data-dir /nonexistent/botlab/astar");
  EXPECT_EQ(code, 2) << out;
  std::tie(code, out) = run_astar_test("");
  EXPECT_EQ(code, 2) << out;
  const auto empty = botlab::test::scratch_dir("astar_test_empty");
  std::tie(code, out) = run_astar_test("--data-dir " + empty.string());
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("no NAME.map with NAME_poses.txt"), std::string::npos) << out;
  std::tie(code, out) = run_astar_test("--data-dir " + empty.string() + " --repeats 0");
  EXPECT_EQ(code, 2) << out;
}

}  // namespace
