#pragma once
// What the viewer shows, in plain domain types (no LCM): the latest map, the three robot poses
// with their traces, particles, the planned path, the latest lidar scan in the map frame and
// the exploration state. The LCM adapter (botlab/viewer/lcm) fills it from messages; the
// renderer draws it. Times are those of the data source: log event time (log playback) or
// receive time (live), in microseconds.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/common/time.hpp"
#include "botlab/slam/scan_projection.hpp"

namespace botlab::viewer {

// The robot poses the viewer draws, each with its own colour and trace.
enum class PoseSource { kSlam = 0, kOdometry = 1, kTruth = 2 };
inline constexpr std::size_t kNumPoseSources = 3;
const char* to_string(PoseSource source);  // "SLAM", "odometry", "truth"

struct TraceOptions {
  // A pose is added to the trace when it is at least this far from the trace's last point [m]
  // (keeps long runs cheap to draw; 1 cm is below a pixel at any useful zoom of a 5 cm map).
  double min_spacing_m = 0.01;
  // At most this many trace points; beyond it the oldest half is thinned to every other point.
  std::size_t max_points = 100000;

  void check() const;  // throws std::invalid_argument naming the bad field
};

struct PoseTrack {
  std::optional<StampedPose2> latest;  // the newest pose received (its utime, in its own clock)
  std::vector<Point2> trace;           // positions since the start [m]
  uint64_t poses_received = 0;

  // Records a pose: it becomes `latest` and extends the trace per `options`. Non-finite poses
  // are ignored (returns false).
  bool add(const StampedPose2& pose, const TraceOptions& options);
};

struct Particle {
  Pose2 pose;
  double weight = 0.0;
};

// BotLab's exploration_status_t, decoded: state 0..4 as in botlab::explore::ExplorationState
// (INITIALIZING .. FAILED_EXPLORATION), status 0 in progress, 1 complete, 2 failed.
struct ExplorationInfo {
  // The message's state codes that end an exploration (its STATE_* constants; the LCM side checks
  // they agree). Codes are kept as received, so unknown ones can be shown as numbers.
  static constexpr int kStateCompleted = 3;  // COMPLETED_EXPLORATION
  static constexpr int kStateFailed = 4;     // FAILED_EXPLORATION

  TimestampUs utime = 0;
  int team_number = 0;
  int state = 0;
  int status = 0;
};
// "EXPLORING_MAP", ..., or "state N" for codes outside BotLab's five.
std::string exploration_state_name(int state);
// "in progress", "complete", "failed", or "status N".
std::string exploration_status_name(int status);

// The latest lidar scan, projected into the map frame ray by ray.
struct SceneScan {
  TimestampUs utime = 0;                       // the scan's utime (robot clock)
  PoseSource pose_source = PoseSource::kSlam;  // whose poses placed it
  std::vector<slam::ScanRay> rays;
};

struct Scene {
  TimestampUs start_us = 0;  // the first event's time (0 until one has arrived)
  TimestampUs now_us = 0;    // the latest event's time
  bool has_events = false;

  std::optional<OccupancyGrid> map;
  TimestampUs map_utime = 0;
  uint64_t map_version = 0;  // increases with every new map (caches of derived layers key on it)

  std::array<PoseTrack, kNumPoseSources> poses;
  const PoseTrack& pose(PoseSource s) const { return poses[static_cast<std::size_t>(s)]; }
  PoseTrack& pose(PoseSource s) { return poses[static_cast<std::size_t>(s)]; }

  std::optional<std::vector<Particle>> particles;  // nullopt until a particles message
  TimestampUs particles_utime = 0;

  // Global localization's hypotheses (the particle set's modes, weight = share of the set's
  // weight) while the filter is unsure; empty once it is confident. nullopt until a message.
  std::optional<std::vector<Particle>> hypotheses;
  TimestampUs hypotheses_utime = 0;

  std::optional<std::vector<Pose2>> path;  // the latest planned path (may be empty: "stop")
  TimestampUs path_utime = 0;

  std::optional<SceneScan> scan;
  std::optional<ExplorationInfo> exploration;
  // The explorer's frontier tour (EXPLORATION_TOUR): its targets in order, then home.
  std::optional<std::vector<Point2>> tour;

  // Seconds of data since the first event.
  double elapsed_s() const { return has_events ? us_to_seconds(now_us - start_us) : 0.0; }
  // The pose the robot is at by the best estimate present: SLAM, else truth, else odometry.
  std::optional<StampedPose2> best_pose() const;
};

// An axis-aligned world rectangle [m]; empty until a point is added.
struct WorldBox {
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  bool empty = true;

  void add(Point2 p);  // non-finite points are ignored
  void add(const WorldBox& b);
  double width() const { return empty ? 0.0 : max_x - min_x; }
  double height() const { return empty ? 0.0 : max_y - min_y; }
};

// The part of a map that holds information: the cells with non-zero log-odds (empty box for an
// all-unknown map).
WorldBox known_cells_box(const OccupancyGrid& map);

// What a view should show of a scene: the map's known cells, every trace, the particles and the
// path; the whole map when nothing else is known.
WorldBox content_box(const Scene& scene);

}  // namespace botlab::viewer
