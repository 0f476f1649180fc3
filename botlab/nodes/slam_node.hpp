#pragma once
// The SLAM node (a Node, node.hpp): LCM messages in, slam::SlamCore in the middle, LCM messages
// out. `slam --log` runs it on a log (run_log), `slam --lcm-url` live (LcmNodeAdapter) and
// `botlab explore` on simulated time (MessageBus).
//
// In:  LIDAR (lidar_t), ODOMETRY (odometry_t) and, with use_gyro, MBOT_IMU (mbot_imu_t); in
//      mapping only LIDAR and the reference pose channel (pose_xyt_t; default SLAM_POSE).
// Out: SLAM_POSE (pose_xyt_t, utime = the scan's utime, robot clock) and SLAM_PARTICLES
//      (particles_t) for every processed scan, SLAM_HYPOTHESES (particles_t) while global
//      localization is unsure, SLAM_MAP (occupancy_grid_t) when a map is due
//      (slam/map_schedule.hpp), and at finish() the final map, stamped with the last scan, when
//      the schedule had not published it yet: an offline run always ends with its last map.
// Clocks: LIDAR and ODOMETRY are paired by utime (both robot clock). A reference channel on the
// logging computer's clock (TRUE_POSE) is moved onto the robot clock by subtracting the LIDAR
// channel's clock offset (receive time - utime): fixed by the caller, or else the running median
// of the last 101 lidar messages.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/nodes/node.hpp"
#include "botlab/slam/gyro_odometry.hpp"
#include "botlab/slam/slam_core.hpp"

namespace botlab {

struct SlamChannels {
  std::string lidar = channels::kLidar;
  std::string odometry = channels::kOdometry;
  std::string reference = channels::kSlamPose;  // mapping only: where the poses come from
  std::string pose_out = channels::kSlamPose;
  std::string map_out = channels::kSlamMap;
  std::string particles_out = channels::kSlamParticles;
  std::string hypotheses_out = channels::kSlamHypotheses;
};

struct SlamNodeOptions {
  SlamChannels channels;
  slam::AngleConvention lidar_convention = slam::AngleConvention::kClockwise;
  bool reference_on_log_clock = false;  // true for TRUE_POSE (OptiTrack, logged on the laptop)
  bool publish_particles = true;
  // Global localization: SLAM_HYPOTHESES (particles_t, one particle per mode: its pose and share
  // of the weight) for every filter update while unsure, then one empty message when it is sure.
  bool publish_hypotheses = true;
  // Odometry's heading changes taken from the gyro (slam::GyroOdometry on the IMU channel):
  // on sweep_drive_square full SLAM's RMS error drops by a fifth (see the SLAM README). Off
  // unless asked; the slam program turns it on.
  bool use_gyro = false;
  std::string imu_channel = channels::kImu;
  slam::GyroOdometryOptions gyro;
};

struct SlamNodeCounters {
  uint64_t lidar_undecodable = 0;
  uint64_t lidar_inconsistent = 0;  // num_ranges disagrees with the arrays
  uint64_t odometry_undecodable = 0;
  uint64_t reference_undecodable = 0;
  uint64_t reference_before_offset = 0;  // log-clock references before any lidar message
  uint64_t imu_undecodable = 0;
};

class SlamNode : public Node {
 public:
  SlamNode(SlamNodeOptions options, slam::SlamOptions slam_options,
           std::optional<OccupancyGrid> prior_map = std::nullopt);

  // LIDAR, then ODOMETRY and (use_gyro) the IMU channel; in mapping only LIDAR and the reference.
  std::vector<std::string> input_channels() const override;
  // One received message; returns what to publish now. Channels the node does not use are
  // ignored. The receive time matters only for a reference on the log clock (see above).
  std::vector<NodeMessage> handle(const std::string& channel, const std::vector<uint8_t>& data,
                                  TimestampUs receive_time_us) override;
  // End of input (offline): processes the scans still waiting, then publishes the final map if the
  // last processed scan's map was not published.
  std::vector<NodeMessage> finish() override;

  // Fixes the LIDAR clock offset [us] used to move a log-clock reference onto the robot clock.
  void set_lidar_clock_offset(TimestampUs offset_us) { fixed_offset_us_ = offset_us; }

  // The scans processed by the last handle() or finish() call.
  const std::vector<slam::ScanOutcome>& last_outcomes() const { return last_outcomes_; }
  const slam::SlamCore& core() const { return core_; }
  const SlamNodeCounters& counters() const { return counters_; }
  const slam::GyroOdometry& gyro_odometry() const { return gyro_; }
  const SlamNodeOptions& options() const { return options_; }

 private:
  std::optional<TimestampUs> lidar_offset_us() const;
  std::vector<NodeMessage> publish(std::vector<slam::ScanOutcome> outcomes);
  // Feeds fused odometry poses to the core; the scans they complete.
  std::vector<slam::ScanOutcome> add_odometry(const std::vector<StampedPose2>& poses);

  SlamNodeOptions options_;
  slam::SlamCore core_;
  slam::GyroOdometry gyro_;
  std::optional<TimestampUs> fixed_offset_us_;
  std::deque<TimestampUs> recent_offsets_us_;
  std::vector<slam::ScanOutcome> last_outcomes_;
  std::optional<TimestampUs> last_scan_utime_;  // the newest processed scan
  bool hypotheses_shown_ = false;               // the last SLAM_HYPOTHESES message was not empty
  std::optional<TimestampUs> last_map_utime_;   // the scan the newest published map is for
  SlamNodeCounters counters_;
};

}  // namespace botlab
