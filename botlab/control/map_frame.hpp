#pragma once
// Odometry in the SLAM map frame, as BotLab's motion controller does it: SLAM_POSE arrives at the
// lidar rate (10 Hz) and late (a scan is processed after its last ray), ODOMETRY at 100 Hz in
// its own drifting frame. Each SLAM pose at time t fixes the correction
//     T_map_odom = slam_pose(t) ∘ odometry(t)^-1,
// with odometry(t) interpolated in the recent odometry history, and every later odometry pose is
// moved into the map frame as T_map_odom ∘ odometry(now): map-frame poses at the odometry rate
// with SLAM's accuracy.
#include <cstddef>
#include <deque>
#include <optional>

#include "botlab/common/pose2.hpp"
#include "botlab/common/time.hpp"

namespace botlab {

class MapFrameCorrection {
 public:
  // Keeps odometry poses of the last history_s seconds (must exceed the SLAM latency).
  explicit MapFrameCorrection(double history_s = 3.0);

  // Odometry in time order; older or non-finite poses are ignored (returns false).
  bool add_odometry(const StampedPose2& odometry);
  // A map-frame pose; false (correction unchanged) when there is no odometry yet or the pose is
  // not finite. Times before the history use its oldest pose, after it its newest.
  bool add_map_pose(const StampedPose2& map_pose);

  bool has_correction() const { return correction_.has_value(); }
  // T_map_odom (identity until the first map pose).
  Pose2 correction() const { return correction_.value_or(Pose2{}); }
  // An odometry pose in the map frame; nullopt before the first map pose.
  std::optional<Pose2> to_map(const Pose2& odometry) const;
  // The odometry pose at utime, interpolated; nullopt without history.
  std::optional<Pose2> odometry_at(TimestampUs utime) const;

 private:
  TimestampUs history_us_;
  std::deque<StampedPose2> history_;
  std::optional<Pose2> correction_;
};

}  // namespace botlab
