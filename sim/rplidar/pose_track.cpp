#include "sim/rplidar/pose_track.hpp"

#include <algorithm>

#include "botlab/common/input_error.hpp"
#include "botlab/common/text_scan.hpp"

namespace botlab::sim::rplidar {

PoseTrack::PoseTrack(Pose2 fixed) : times_s_{0.0}, poses_{fixed} {}

PoseTrack PoseTrack::from_file(const std::string& path) { return from_text(read_text_file(path, 64u << 20), path); }

PoseTrack PoseTrack::from_text(std::string text, const std::string& source) {
  PoseTrack track;
  track.times_s_.clear();
  track.poses_.clear();
  const TextLines lines(std::move(text));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto line = lines.line(i);
    const int line_no = static_cast<int>(i + 1);
    if (is_blank(line)) continue;
    const auto tokens = split_tokens(line);
    if (!tokens.empty() && tokens[0].front() == '#') continue;
    if (tokens.size() != 4) {
      throw InputError(source, line_no,
                       "expected 4 numbers 't x y theta', found " + std::to_string(tokens.size()) + " tokens");
    }
    double v[4];
    for (int k = 0; k < 4; ++k) {
      if (!parse_double(tokens[static_cast<std::size_t>(k)], v[k])) {
        throw InputError(source, line_no, "not a finite number: " + quoted(tokens[static_cast<std::size_t>(k)]));
      }
    }
    if (!track.times_s_.empty() && v[0] <= track.times_s_.back()) {
      throw InputError(
          source, line_no,
          "times must increase (" + quoted(tokens[0]) + " after " + format_shortest(track.times_s_.back()) + ")");
    }
    track.times_s_.push_back(v[0]);
    track.poses_.push_back({v[1], v[2], v[3]});
  }
  if (track.poses_.empty()) throw InputError(source, 0, "no pose in the file");
  return track;
}

Pose2 PoseTrack::at(double t_s) const {
  if (t_s <= times_s_.front()) return poses_.front();
  if (t_s >= times_s_.back()) return poses_.back();
  const auto it = std::upper_bound(times_s_.begin(), times_s_.end(), t_s);
  const std::size_t j = static_cast<std::size_t>(it - times_s_.begin());
  const double f = (t_s - times_s_[j - 1]) / (times_s_[j] - times_s_[j - 1]);
  return interpolate(poses_[j - 1], poses_[j], f);
}

}  // namespace botlab::sim::rplidar
