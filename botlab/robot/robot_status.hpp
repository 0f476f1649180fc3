#pragma once
// The robot's status line, once a period: what the robot's channels carry, gathered from the
// messages a supervisor hears on the robot's LCM (the program feeds it; no LCM here).
//
//   botlab robot 12.0 s | odom 100 Hz imu 100 enc 100 cmd 20 | lidar 10.0 Hz 200 rays | slam 10.0 Hz
//     lag 14 ms map 1.0 Hz | explore: exploring | 5/5 up, 0 restarts
//
// Rates are messages received in the last period divided by its length. "slam lag" is the
// median, over the period, of the wall time from a LIDAR message's arrival to the arrival of the
// SLAM_POSE with the same utime (SLAM stamps its pose with the scan's): SLAM's update time plus
// two LCM hops, the delay the rest of the robot sees.
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

namespace botlab::robot {

struct ProgramsUp {
  int running = 0;
  int configured = 0;
  int restarts = 0;
};

class RobotStatus {
 public:
  // Any message on `channel` that arrived at wall time now_s.
  void on_message(const std::string& channel, double now_s);
  void on_lidar(int64_t utime, int rays, double now_s);
  void on_slam_pose(int64_t utime, double now_s);
  void on_exploration_state(const std::string& state);

  // The line for the period since the last call (or since the first message), and starts the
  // next period. elapsed_s: since the robot was brought up.
  std::string take_line(double now_s, double elapsed_s, const ProgramsUp& programs);

  // Totals since the start (for reports).
  uint64_t total(const std::string& channel) const;
  const std::vector<double>& slam_lags_s() const { return all_lags_s_; }
  const std::string& exploration_state() const { return exploration_state_; }

 private:
  double rate(const std::string& channel, double period_s) const;

  std::map<std::string, uint64_t> period_counts_;
  std::map<std::string, uint64_t> totals_;
  std::deque<std::pair<int64_t, double>> lidar_arrivals_;  // utime, arrival; the last few
  int last_rays_ = 0;
  std::vector<double> period_lags_s_;
  std::vector<double> all_lags_s_;
  std::string exploration_state_;
  double period_start_s_ = -1.0;
};

}  // namespace botlab::robot
