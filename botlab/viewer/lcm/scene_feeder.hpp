#pragma once
// The viewer's edge: LCM messages (live, or events of a log) in, viewer::Scene out. Channels
// and their types are BotLab's (botlab/messages/channels.hpp), each overridable:
//   SLAM_MAP occupancy_grid_t, SLAM_PARTICLES particles_t, SLAM_HYPOTHESES particles_t (global
//   localization's modes: pose, weight), SLAM_POSE / ODOMETRY / TRUE_POSE
//   pose_xyt_t (odometry_t has the same fingerprint), CONTROLLER_PATH robot_path_t,
//   EXPLORATION_STATUS exploration_status_t, LIDAR lidar_t.
// Every event advances the scene's clock (its log or receive time); messages of other channels
// are otherwise ignored. A message that does not decode, or decodes inconsistent (a map whose
// cell count is not width x height, a scan whose arrays differ in length), is counted per channel
// and skipped: never thrown.
//
// Lidar rays: the latest scan is turned into a slam::LidarScan (scan_from_message, with the
// sensor's angle convention: BotLab's lidars turn clockwise), its ray times assigned per
// slam::RayTimingOptions, and projected ray by ray (slam::project_scan, the moving-laser-scan
// projection SLAM uses) from the pose of `scan_pose` at each ray's time, interpolated in that
// channel's recent history. Projection happens when the scene is asked for (scene()), so a scan
// is placed with the SLAM pose computed for it even though that pose is published after it.
// Clocks: SLAM_POSE and ODOMETRY share the LIDAR's robot clock; TRUE_POSE is stamped by the
// logging computer (as in the 2017 BotLab logs), so ray times are moved onto it by the robot
// clock's offset: the median over the last 101 ODOMETRY messages (LIDAR's, without odometry) of
// receive time minus utime.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "botlab/messages/channels.hpp"
#include "botlab/slam/lidar_scan.hpp"
#include "botlab/slam/pose_history.hpp"
#include "botlab/slam/scan_projection.hpp"
#include "botlab/viewer/layers.hpp"
#include "botlab/viewer/scene.hpp"
#include "lcmtypes/robot_path_t.hpp"

namespace botlab::viewer {

struct ViewerChannels {
  std::string map = channels::kSlamMap;
  std::string particles = channels::kSlamParticles;
  std::string hypotheses = channels::kSlamHypotheses;
  std::string slam_pose = channels::kSlamPose;
  std::string odometry = channels::kOdometry;
  std::string true_pose = channels::kTruePose;
  std::string path = channels::kControllerPath;
  std::string exploration = channels::kExplorationStatus;
  std::string tour = channels::kExplorationTour;
  std::string lidar = channels::kLidar;

  const std::string& of(PoseSource source) const;
};

// Whose poses place the lidar rays. kAuto: SLAM's when there are any, else truth's, else odometry's.
enum class ScanPose { kAuto, kSlam, kOdometry, kTruth };

struct FeederOptions {
  ViewerChannels channels;
  TraceOptions traces;
  slam::AngleConvention lidar_convention = slam::AngleConvention::kClockwise;
  // Ray times as logged by default: the simulator logs true per-ray times, and the 2017 logs'
  // 1 us steps place every ray at the scan's time, which is as good as a viewer needs. The slam
  // program's spread timing can be asked for instead (its options, e.g. a -0.05 s offset).
  slam::RayTimingOptions ray_timing{slam::RayTimingOptions::Mode::kLogged, true, true, 0};
  slam::ScanFilterOptions scan_filter;  // SLAM's defaults: rays of 0.12 - 5 m
  Pose2 lidar_pose;                     // the lidar in the robot frame
  ScanPose scan_pose = ScanPose::kAuto;
  bool truth_on_log_clock = true;  // TRUE_POSE utime is the logging computer's clock

  void check() const;  // throws std::invalid_argument naming the bad field
};

struct ChannelCounters {
  uint64_t received = 0;
  uint64_t rejected = 0;   // did not decode, or decoded inconsistent
  std::string last_error;  // why the last rejected one was rejected
};

class SceneFeeder {
 public:
  explicit SceneFeeder(FeederOptions options = {});

  // One event (channel, bytes, log or receive time [us]). Returns true when it is on a channel
  // the viewer draws.
  bool handle(const std::string& channel, const std::vector<uint8_t>& data, TimestampUs time_us);
  // Advances the clock without a message (e.g. to the time of a skipped event).
  void observe_time(TimestampUs time_us);

  // The scene, with the latest scan projected by the poses known now.
  const Scene& scene();
  // Back to an empty scene (counters too).
  void reset();

  const FeederOptions& options() const { return options_; }
  bool is_viewer_channel(const std::string& channel) const;
  // Per viewer channel: messages received and rejected.
  const std::map<std::string, ChannelCounters>& counters() const { return counters_; }
  // Readable lines for channels with rejected messages ("SLAM_MAP: 2 of 24 messages rejected: ...").
  std::vector<std::string> problems() const;
  // Why the lidar layer is empty although scans arrived (no pose to place them), or "".
  const std::string& scan_problem() const { return scan_problem_; }

 private:
  void reject(const std::string& channel, std::string why);
  // The message, or nullopt (counted as rejected) when the bytes do not decode as `type`.
  template <class Message>
  std::optional<Message> decode(const std::string& channel, const std::vector<uint8_t>& data, const char* type);
  void handle_lidar(const std::vector<uint8_t>& data, TimestampUs time_us);
  void project_scan();
  std::optional<TimestampUs> robot_clock_offset_us() const;

  FeederOptions options_;
  Scene scene_;
  std::map<std::string, ChannelCounters> counters_;
  std::array<slam::PoseHistory, kNumPoseSources> histories_;
  std::optional<slam::LidarScan> scan_;  // the latest scan, not yet projected when scan_dirty_
  bool scan_dirty_ = false;
  std::optional<TimestampUs> last_scan_utime_;
  std::deque<TimestampUs> odometry_offsets_us_, lidar_offsets_us_;  // receive time - utime
  std::string scan_problem_;
};

// A path as BotLab's robot_path_t (every waypoint stamped with `utime`).
lcmtypes::robot_path_t to_path_message(const std::vector<Pose2>& path, TimestampUs utime);

// Notes on what cannot be drawn, for the display and the terminal: layers that are shown but
// whose channel has no data yet ("waiting for ...") or, when `channels_in_log` is given, has
// none in the whole log ("not in the log: ... hidden"), scans with no pose to place them, and
// rejected messages.
std::vector<std::string> layer_notes(SceneFeeder& feeder, const LayerVisibility& layers,
                                     const std::set<std::string>* channels_in_log);

}  // namespace botlab::viewer
