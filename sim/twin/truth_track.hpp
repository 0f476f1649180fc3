#pragma once
// The emulated robot's true pose over host time, as the board twin reports it (one sample every
// 10 ms of emulation, stamped with the host clock at which the emulation reached it). Shared
// between the thread that reads the board and the lidar emulator's thread, which asks where the
// robot is at each ray's instant: thread-safe.
//
// at(t): linear interpolation between the samples around t (heading along the shorter arc),
// held at the first sample before it and at the last after it (the lidar asks about "now",
// which the emulation may not have reached yet when it falls behind the wall clock).
#include <mutex>
#include <optional>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/common/time.hpp"

namespace botlab::sim::twin {

class TruthTrack {
 public:
  // Samples must come in increasing time; one that does not is dropped (returns false).
  bool add(TimestampUs utime, const Pose2& pose);
  std::optional<Pose2> at(TimestampUs utime) const;  // nullopt before any sample
  std::vector<StampedPose2> samples() const;
  size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::vector<StampedPose2> samples_;
};

// Interpolates a time-ordered pose sequence the same way (nullopt if empty).
std::optional<Pose2> interpolate(const std::vector<StampedPose2>& samples, TimestampUs utime);

}  // namespace botlab::sim::twin
