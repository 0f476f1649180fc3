// `botlab-log export` of the array types: robot_path_t (one row per waypoint) and particles_t
// (one row per particle), on logs written here. Every value must read back exactly, and an empty
// array must still give its message a row.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "botlab/common/input_error.hpp"
#include "botlab/logtools/csv_export.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/particles_t.hpp"
#include "lcmtypes/robot_path_t.hpp"
#include "../../support/test_paths.hpp"

namespace botlab {
namespace {

// Splits a CSV line on commas, keeping empty fields (also a trailing one).
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) out.push_back(line);
  return out;
}

lcmtypes::pose_xyt_t pose(int64_t utime, float x, float y, float theta) {
  lcmtypes::pose_xyt_t p;
  p.utime = utime;
  p.x = x;
  p.y = y;
  p.theta = theta;
  return p;
}

lcmtypes::robot_path_t path(int64_t utime, std::vector<lcmtypes::pose_xyt_t> waypoints) {
  lcmtypes::robot_path_t m;
  m.utime = utime;
  m.path_length = static_cast<int32_t>(waypoints.size());
  m.path = std::move(waypoints);
  return m;
}

struct Export {
  CsvExportResult result;
  std::vector<std::string> lines;
};

Export export_log(const std::string& log, const std::string& channel) {
  std::ostringstream out;
  Export e;
  e.result = export_channel_csv(log, channel, out);
  e.lines = lines(out.str());
  return e;
}

TEST(CsvExport, PathsAndParticlesAreExportable) {
  const auto types = exportable_types();
  EXPECT_NE(std::find(types.begin(), types.end(), "robot_path_t"), types.end());
  EXPECT_NE(std::find(types.begin(), types.end(), "particles_t"), types.end());
}

TEST(CsvExport, PathHasOneRowPerWaypointAndEmptyPathsKeepTheirRow) {
  const auto log = (test::scratch_dir("export_path") / "path.log").string();
  {
    LogWriter writer(log);
    writer.write_message(1'000'000, "CONTROLLER_PATH",
                         path(999'000, {pose(1, 0.1f, -1.25f, 3.14159274f), pose(2, 1e-7f, 2.5f, -0.5f),
                                        pose(3, -0.333333343f, 0.0f, 1.0f)}));
    writer.write_message(2'000'000, "CONTROLLER_PATH", path(1'999'000, {}));  // BotLab's "stop"
    writer.write_message(3'000'000, "CONTROLLER_PATH", path(2'999'000, {pose(4, 7.0f, 8.0f, 0.25f)}));
  }
  const Export e = export_log(log, "CONTROLLER_PATH");
  EXPECT_EQ(e.result.type, "robot_path_t");
  EXPECT_EQ(e.result.messages, 3u);
  EXPECT_EQ(e.result.rows, 5u);
  EXPECT_EQ(e.result.skipped, 0u);
  ASSERT_EQ(e.lines.size(), 6u);
  EXPECT_EQ(e.lines[0], "log_timestamp_us,utime,path_length,index,x,y,theta,pose_utime");
  const auto first = fields(e.lines[1]);
  ASSERT_EQ(first.size(), 8u) << e.lines[1];
  EXPECT_EQ(first[0], "1000000");
  EXPECT_EQ(first[1], "999000");
  EXPECT_EQ(first[2], "3");
  EXPECT_EQ(first[3], "0");
  EXPECT_EQ(std::stof(first[4]), 0.1f);
  EXPECT_EQ(std::stof(first[5]), -1.25f);
  EXPECT_EQ(std::stof(first[6]), 3.14159274f);
  EXPECT_EQ(first[7], "1");
  // Floats are written shortest, and read back exactly.
  const auto second = fields(e.lines[2]);
  EXPECT_EQ(second[3], "1");
  EXPECT_EQ(second[4], "1e-07");
  EXPECT_EQ(std::stof(fields(e.lines[3])[4]), -0.333333343f);
  EXPECT_EQ(fields(e.lines[3])[3], "2");
  // The empty path: its own fields, every waypoint column present and empty.
  const auto stop = fields(e.lines[4]);
  ASSERT_EQ(stop.size(), 8u) << e.lines[4];
  EXPECT_EQ(stop[0], "2000000");
  EXPECT_EQ(stop[1], "1999000");
  EXPECT_EQ(stop[2], "0");
  for (std::size_t i = 3; i < stop.size(); ++i) EXPECT_EQ(stop[i], "") << i;
  const auto last = fields(e.lines[5]);
  EXPECT_EQ(last[2], "1");
  EXPECT_EQ(last[3], "0");
  EXPECT_EQ(last[7], "4");
}

TEST(CsvExport, ParticlesHaveOneRowPerParticleWithExactWeights) {
  const auto log = (test::scratch_dir("export_particles") / "particles.log").string();
  lcmtypes::particles_t m;
  m.utime = 5'000'000;
  for (int i = 0; i < 3; ++i) {
    lcmtypes::particle_t p;
    p.pose = pose(5'000'000, 0.5f * static_cast<float>(i), -0.1f, 0.01f * static_cast<float>(i));
    p.parent_pose = pose(4'900'000, 0.5f * static_cast<float>(i) - 0.01f, -0.1f, 0.0f);
    p.weight = (i + 1) / 6.0;  // 1/6, 2/6, 3/6: not short in binary
    m.particles.push_back(p);
  }
  m.num_particles = 3;
  lcmtypes::particles_t none;
  none.utime = 5'100'000;
  none.num_particles = 0;
  {
    LogWriter writer(log);
    writer.write_message(5'000'100, "SLAM_PARTICLES", m);
    writer.write_message(5'100'100, "SLAM_PARTICLES", none);
  }
  const Export e = export_log(log, "SLAM_PARTICLES");
  EXPECT_EQ(e.result.type, "particles_t");
  EXPECT_EQ(e.result.messages, 2u);
  EXPECT_EQ(e.result.rows, 4u);
  ASSERT_EQ(e.lines.size(), 5u);
  EXPECT_EQ(e.lines[0], "log_timestamp_us,utime,num_particles,index,x,y,theta,parent_x,parent_y,parent_theta,weight");
  for (int i = 0; i < 3; ++i) {
    const auto f = fields(e.lines[static_cast<std::size_t>(i) + 1]);
    ASSERT_EQ(f.size(), 11u) << e.lines[static_cast<std::size_t>(i) + 1];
    EXPECT_EQ(f[0], "5000100");
    EXPECT_EQ(f[1], "5000000");
    EXPECT_EQ(f[2], "3");
    EXPECT_EQ(f[3], std::to_string(i));
    const auto& p = m.particles[static_cast<std::size_t>(i)];
    EXPECT_EQ(std::stof(f[4]), p.pose.x);
    EXPECT_EQ(std::stof(f[5]), p.pose.y);
    EXPECT_EQ(std::stof(f[6]), p.pose.theta);
    EXPECT_EQ(std::stof(f[7]), p.parent_pose.x);
    EXPECT_EQ(std::stof(f[8]), p.parent_pose.y);
    EXPECT_EQ(std::stof(f[9]), p.parent_pose.theta);
    EXPECT_EQ(std::stod(f[10]), p.weight);  // the double, not rounded to float
  }
  const auto empty = fields(e.lines[4]);
  ASSERT_EQ(empty.size(), 11u) << e.lines[4];
  EXPECT_EQ(empty[2], "0");
  for (std::size_t i = 3; i < empty.size(); ++i) EXPECT_EQ(empty[i], "") << i;
}

TEST(CsvExport, UndecodablePathIsSkippedAndCounted) {
  const auto log = (test::scratch_dir("export_bad_path") / "bad.log").string();
  const auto good = path(10, {pose(1, 1.0f, 2.0f, 0.0f)});
  auto cut = encode_message(path(20, {pose(2, 3.0f, 4.0f, 0.0f), pose(3, 5.0f, 6.0f, 0.0f)}));
  cut.resize(cut.size() - 8);  // right fingerprint, path_length says 2, one waypoint of data
  {
    LogWriter writer(log);
    writer.write_message(100, "CONTROLLER_PATH", good);
    writer.write(200, "CONTROLLER_PATH", cut);
    writer.write_message(300, "CONTROLLER_PATH", good);
  }
  const Export e = export_log(log, "CONTROLLER_PATH");
  EXPECT_EQ(e.result.messages, 3u);
  EXPECT_EQ(e.result.skipped, 1u);
  EXPECT_EQ(e.result.rows, 2u);
  ASSERT_EQ(e.lines.size(), 3u);
  EXPECT_EQ(fields(e.lines[1])[0], "100");
  EXPECT_EQ(fields(e.lines[2])[0], "300");
}

}  // namespace
}  // namespace botlab
