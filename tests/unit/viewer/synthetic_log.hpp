#pragma once
// A small log with known contents for the viewer's tests (unit and integration): every layer
// the viewer draws, at places chosen so they do not overlap, 1 s long.
//
//   map      60 x 40 cells of 5 cm, origin (-1, -1): a wall border (log-odds 100), free inside
//            (-100), a box obstacle (cells x 6..9, y 4..7), and an unknown block (cells x 48..58,
//            y 28..38) whose left edge is a frontier. SLAM_MAP at 0.1 s holds only the left half
//            (x < 30; the rest unknown); at 0.5 s the whole map.
//   poses    TRUE_POSE at 100 Hz and SLAM_POSE at 10 Hz drive along y = 0 from x = -0.5 to 0.5
//            heading +x; ODOMETRY at 50 Hz runs 0.1 m to the right of them (y = -0.1).
//   particles SLAM_PARTICLES at 10 Hz: 200 in a 1 cm cluster around (1.2, -0.4).
//   path     CONTROLLER_PATH at 0.3 s: (-0.8, 0.6) -> (1.6, 0.6) -> (1.6, -0.6).
//   lidar    LIDAR at 10 Hz, robot clock = log clock: 91 rays of 0.4 m at CLOCKWISE sensor angles
//            0 .. pi, i.e. robot-frame angles 0 .. -pi: all endpoints on the robot's right
//            (y <= 0 while heading +x).
//   status   EXPLORATION_STATUS at 0.2 s: EXPLORING_MAP, in progress.
// Event timestamps start at kStartUs; message utimes equal event timestamps.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/messages/conversions.hpp"
#include "botlab/messages/log_file.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/particles_t.hpp"
#include "lcmtypes/robot_path_t.hpp"

namespace botlab::test {

struct SyntheticLog {
  static constexpr TimestampUs kStartUs = 1'000'000;
  static constexpr double kDurationS = 1.0;
  static constexpr double kMetersPerCell = 0.05;
  static constexpr int kWidth = 60, kHeight = 40;
  static constexpr double kParticleX = 1.2, kParticleY = -0.4;
  static constexpr double kLidarRange = 0.4;

  // The robot's true pose at time t [s after the start].
  static Pose2 truth_at(double t) { return {-0.5 + t, 0.0, 0.0}; }

  static OccupancyGrid full_map() {
    OccupancyGrid map(kWidth, kHeight, kMetersPerCell, {-1.0, -1.0});
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const bool wall = x == 0 || y == 0 || x == kWidth - 1 || y == kHeight - 1;
        const bool box = x >= 6 && x <= 9 && y >= 4 && y <= 7;
        const bool unknown = x >= 48 && x <= 58 && y >= 28 && y <= 38;
        map.set_log_odds({x, y}, static_cast<CellOdds>(wall || box ? 100 : unknown ? 0 : -100));
      }
    }
    return map;
  }
  static OccupancyGrid half_map() {
    OccupancyGrid map = full_map();
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 30; x < kWidth; ++x) map.set_log_odds({x, y}, 0);
    }
    return map;
  }
  static std::vector<Pose2> path() { return {{-0.8, 0.6, 0.0}, {1.6, 0.6, 0.0}, {1.6, -0.6, -1.5707963}}; }

  static lcmtypes::pose_xyt_t pose_message(TimestampUs utime, const Pose2& p) { return to_pose_message({utime, p}); }

  // Writes the log; `channels` limits it to those channels (empty: all).
  static void write(const std::string& log_path, const std::vector<std::string>& channels = {}) {
    auto wanted = [&](const std::string& c) {
      return channels.empty() || std::find(channels.begin(), channels.end(), c) != channels.end();
    };
    LogWriter w(log_path);
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.01);
    for (int k = 0; k <= 100; ++k) {  // 10 ms steps
      const double t = k * 0.01;
      const TimestampUs ts = kStartUs + static_cast<TimestampUs>(k) * 10'000;
      const Pose2 truth = truth_at(t);
      if (wanted("TRUE_POSE")) w.write_message(ts, "TRUE_POSE", pose_message(ts, truth));
      if (k % 2 == 0 && wanted("ODOMETRY")) w.write_message(ts, "ODOMETRY", pose_message(ts, {truth.x, -0.1, 0.0}));
      if (k == 10 && wanted("SLAM_MAP")) w.write_message(ts, "SLAM_MAP", to_grid_message(half_map(), ts));
      if (k == 50 && wanted("SLAM_MAP")) w.write_message(ts, "SLAM_MAP", to_grid_message(full_map(), ts));
      if (k == 20 && wanted("EXPLORATION_STATUS")) {
        lcmtypes::exploration_status_t s;
        s.utime = ts;
        s.team_number = 7;
        s.state = 1;
        s.status = 0;
        w.write_message(ts, "EXPLORATION_STATUS", s);
      }
      if (k == 30 && wanted("CONTROLLER_PATH")) {
        lcmtypes::robot_path_t p;
        p.utime = ts;
        for (const Pose2& q : path()) p.path.push_back(pose_message(ts, q));
        p.path_length = static_cast<int32_t>(p.path.size());
        w.write_message(ts, "CONTROLLER_PATH", p);
      }
      if (k % 10 == 0) {
        if (wanted("LIDAR")) {
          lcmtypes::lidar_t scan;
          scan.utime = ts;
          scan.num_ranges = 91;
          for (int i = 0; i < 91; ++i) {
            scan.ranges.push_back(static_cast<float>(kLidarRange));
            scan.thetas.push_back(static_cast<float>(3.14159265358979 * i / 90.0));
            scan.times.push_back(ts);
            scan.intensities.push_back(1.0f);
          }
          w.write_message(ts, "LIDAR", scan);
        }
        if (wanted("SLAM_POSE")) w.write_message(ts, "SLAM_POSE", pose_message(ts, truth));
        if (wanted("SLAM_PARTICLES")) {
          lcmtypes::particles_t ps;
          ps.utime = ts;
          for (int i = 0; i < 200; ++i) {
            lcmtypes::particle_t p;
            p.pose = pose_message(ts, {kParticleX + noise(rng), kParticleY + noise(rng), 0.0});
            p.parent_pose = p.pose;
            p.weight = 1.0 / 200;
            ps.particles.push_back(p);
          }
          ps.num_particles = 200;
          w.write_message(ts, "SLAM_PARTICLES", ps);
        }
      }
    }
    w.flush();
  }
};

}  // namespace botlab::test
