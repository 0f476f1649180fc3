// Poses file parsing: strict, every error names the file and line.
#include "botlab/planning/poses_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "botlab/common/input_error.hpp"
#include "../../support/test_paths.hpp"

namespace botlab::planning {
namespace {

// Parses `text` and returns the error, failing the test if there is none.
InputError error_of(const std::string& text) {
  try {
    parse_poses_text(text, "p.txt");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", 0, "");
}

void expect_error(const std::string& text, int line, const std::string& fragment) {
  const InputError e = error_of(text);
  EXPECT_EQ(e.file(), "p.txt");
  EXPECT_EQ(e.line(), line) << e.what();
  EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).rfind("p.txt:" + std::to_string(line) + ": ", 0), 0u) << e.what();
}

TEST(PosesFile, ParsesTheBotlabFormat) {
  const auto q = parse_poses_text("2\n-5 0 5 0 1\r\n0.5 -1.25e0 +3 4 0\n\n", "p.txt");
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[0].start.x, -5.0);
  EXPECT_EQ(q[0].goal.x, 5.0);
  EXPECT_TRUE(q[0].path_should_exist);
  EXPECT_EQ(q[0].line, 2);
  EXPECT_EQ(q[1].start.y, -1.25);
  EXPECT_EQ(q[1].goal.x, 3.0);
  EXPECT_FALSE(q[1].path_should_exist);
  EXPECT_EQ(q[1].line, 3);
  EXPECT_TRUE(parse_poses_text("0\n", "p.txt").empty());
}

TEST(PosesFile, WrongCount) {
  expect_error("3\n0 0 1 1 1\n0 0 1 1 1\n", 4, "file ends after 2 of the 3 queries");
  expect_error("1\n0 0 1 1 1\n0 0 1 1 1\n", 3, "unexpected content after the 1 queries");
  expect_error("", 1, "number of queries");
  expect_error("-1\n", 1, "non-negative integer");
  expect_error("2.5\n", 1, "non-negative integer");
  expect_error("2 3\n", 1, "non-negative integer");
  expect_error("99999999999\n", 1, "exceed the limit");
}

TEST(PosesFile, WrongNumberOfValues) {
  // The published astar-w20/convex_poses.txt: its third query has four numbers.
  expect_error("4\n0 0 0 1 1\n0 0 0 3 0\n0.5 0 0 0\n0 3 0 0 0", 4, "query 3 has 4 values; expected 5");
  expect_error("1\n0 0 0 1 1 7\n", 2, "query 1 has 6 values");
  expect_error("1\n\n", 2, "query 1 has 0 values");
}

TEST(PosesFile, NonNumbersAndNan) {
  expect_error("1\n0 x 0 1 1\n", 2, "start_y 'x' is not a finite number");
  expect_error("1\n0 0 nan 1 1\n", 2, "goal_x 'nan' is not a finite number");
  expect_error("1\n0 0 0 inf 1\n", 2, "goal_y 'inf' is not a finite number");
  expect_error("1\n0,5 0 0 1 1\n", 2, "start_x '0,5'");
}

TEST(PosesFile, ShouldExistMustBeZeroOrOne) {
  expect_error("1\n0 0 0 1 2\n", 2, "should_exist '2' is not 0 or 1");
  expect_error("1\n0 0 0 1 1.0\n", 2, "should_exist '1.0' is not 0 or 1");
  expect_error("1\n0 0 0 1 true\n", 2, "should_exist 'true'");
}

TEST(PosesFile, ReadsFilesAndNamesThem) {
  const auto dir = botlab::test::scratch_dir("poses_file");
  const std::string path = (dir / "x_poses.txt").string();
  std::ofstream(path) << "1\n0 0 1 1 1\n";
  EXPECT_EQ(read_poses_file(path).size(), 1u);
  try {
    read_poses_file((dir / "missing.txt").string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "missing.txt").string());
  }
}

}  // namespace
}  // namespace botlab::planning
