#pragma once
// Where the emulated lidar is: one pose, or a trajectory read from a text file of lines
// "t x y theta" (seconds since the emulator started, metres, metres, radians; blank lines and '#'
// comments skipped, times strictly increasing), linearly interpolated between its poses and held
// before the first and after the last. Reading is strict: an InputError "FILE:LINE: message".
#include <string>
#include <vector>

#include "botlab/common/pose2.hpp"

namespace botlab::sim::rplidar {

class PoseTrack {
 public:
  explicit PoseTrack(Pose2 fixed = {});
  static PoseTrack from_file(const std::string& path);
  static PoseTrack from_text(std::string text, const std::string& source_name);

  Pose2 at(double t_s) const;
  bool is_fixed() const { return times_s_.size() <= 1; }

 private:
  std::vector<double> times_s_;
  std::vector<Pose2> poses_;
};

}  // namespace botlab::sim::rplidar
