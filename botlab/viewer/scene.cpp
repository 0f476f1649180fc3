#include "botlab/viewer/scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace botlab::viewer {

const char* to_string(PoseSource source) {
  switch (source) {
    case PoseSource::kSlam: return "SLAM";
    case PoseSource::kOdometry: return "odometry";
    case PoseSource::kTruth: return "truth";
  }
  return "?";
}

void TraceOptions::check() const {
  if (!(min_spacing_m >= 0.0) || !std::isfinite(min_spacing_m)) {
    throw std::invalid_argument("trace min_spacing_m must be finite and >= 0");
  }
  if (max_points < 2) throw std::invalid_argument("trace max_points must be >= 2");
}

bool PoseTrack::add(const StampedPose2& pose, const TraceOptions& options) {
  if (!std::isfinite(pose.pose.x) || !std::isfinite(pose.pose.y) || !std::isfinite(pose.pose.theta)) return false;
  latest = pose;
  ++poses_received;
  const Point2 p{pose.pose.x, pose.pose.y};
  if (!trace.empty() && std::hypot(p.x - trace.back().x, p.y - trace.back().y) < options.min_spacing_m) return true;
  trace.push_back(p);
  if (trace.size() > options.max_points) {
    // Thin the older half to every other point: the trace keeps its whole extent.
    const std::size_t half = trace.size() / 2;
    std::size_t out = 0;
    for (std::size_t i = 0; i < half; i += 2) trace[out++] = trace[i];
    for (std::size_t i = half; i < trace.size(); ++i) trace[out++] = trace[i];
    trace.resize(out);
  }
  return true;
}

std::string exploration_state_name(int state) {
  static const char* const kNames[] = {"INITIALIZING", "EXPLORING_MAP", "RETURNING_HOME", "COMPLETED_EXPLORATION",
                                       "FAILED_EXPLORATION"};
  if (state >= 0 && state < 5) return kNames[state];
  return "state " + std::to_string(state);
}

std::string exploration_status_name(int status) {
  static const char* const kNames[] = {"in progress", "complete", "failed"};
  if (status >= 0 && status < 3) return kNames[status];
  return "status " + std::to_string(status);
}

std::optional<StampedPose2> Scene::best_pose() const {
  for (PoseSource s : {PoseSource::kSlam, PoseSource::kTruth, PoseSource::kOdometry}) {
    if (pose(s).latest) return pose(s).latest;
  }
  return std::nullopt;
}

void WorldBox::add(Point2 p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
  if (empty) {
    min_x = max_x = p.x;
    min_y = max_y = p.y;
    empty = false;
    return;
  }
  min_x = std::min(min_x, p.x);
  max_x = std::max(max_x, p.x);
  min_y = std::min(min_y, p.y);
  max_y = std::max(max_y, p.y);
}

void WorldBox::add(const WorldBox& b) {
  if (b.empty) return;
  add(Point2{b.min_x, b.min_y});
  add(Point2{b.max_x, b.max_y});
}

WorldBox known_cells_box(const OccupancyGrid& map) {
  int min_x = map.width(), min_y = map.height(), max_x = -1, max_y = -1;
  const auto& cells = map.cells();
  for (int y = 0; y < map.height(); ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(map.width());
    for (int x = 0; x < map.width(); ++x) {
      if (cells[row + static_cast<std::size_t>(x)] == 0) continue;
      min_x = std::min(min_x, x);
      max_x = std::max(max_x, x);
      min_y = std::min(min_y, y);
      max_y = std::max(max_y, y);
    }
  }
  WorldBox box;
  if (max_x < 0) return box;
  const double m = map.meters_per_cell();
  box.add(Point2{map.origin().x + min_x * m, map.origin().y + min_y * m});
  box.add(Point2{map.origin().x + (max_x + 1) * m, map.origin().y + (max_y + 1) * m});
  return box;
}

WorldBox content_box(const Scene& scene) {
  WorldBox box;
  if (scene.map) box.add(known_cells_box(*scene.map));
  for (const PoseTrack& track : scene.poses) {
    for (const Point2& p : track.trace) box.add(p);
    if (track.latest) box.add(Point2{track.latest->pose.x, track.latest->pose.y});
  }
  if (scene.particles) {
    for (const Particle& p : *scene.particles) box.add(Point2{p.pose.x, p.pose.y});
  }
  if (scene.path) {
    for (const Pose2& p : *scene.path) box.add(Point2{p.x, p.y});
  }
  if (box.empty && scene.map && scene.map->num_cells() > 0) {
    box.add(scene.map->origin());
    box.add(Point2{scene.map->origin().x + scene.map->width() * scene.map->meters_per_cell(),
                   scene.map->origin().y + scene.map->height() * scene.map->meters_per_cell()});
  }
  return box;
}

}  // namespace botlab::viewer
