#include "sim/lib/rtr_source.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace botlab::sim {

std::vector<Pose2> square_waypoints(double side_m, int laps) {
  if (!(std::isfinite(side_m) && side_m > 0.0) || laps <= 0) {
    throw std::invalid_argument("square path: side must be > 0 m and laps > 0");
  }
  std::vector<Pose2> out;
  for (int lap = 0; lap < laps; ++lap) {
    out.push_back({side_m, 0.0, 0.5 * kPi});
    out.push_back({side_m, side_m, kPi});
    out.push_back({0.0, side_m, -0.5 * kPi});
    out.push_back({0.0, 0.0, 0.0});
  }
  return out;
}

namespace {
void check_path(const std::vector<Pose2>& waypoints) {
  if (waypoints.empty()) throw std::invalid_argument("RTR path: no waypoints");
  for (const Pose2& w : waypoints) {
    if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.theta)) {
      throw std::invalid_argument("RTR path: waypoints must be finite");
    }
  }
}
}  // namespace

RtrCommandSource::RtrCommandSource(std::vector<Pose2> waypoints, const RtrSourceOptions& options)
    : waypoints_(std::move(waypoints)), options_(options), controller_(options.controller) {
  check_path(waypoints_);
}

void RtrCommandSource::replace_path(std::vector<Pose2> waypoints) {
  check_path(waypoints);
  waypoints_ = std::move(waypoints);
  path_replaced_ = true;
  done_at_us_.reset();
}

void RtrCommandSource::poll(TimestampUs now_us, std::vector<MotorCommand>& arrived) {
  std::size_t delivered = 0;
  while (delivered < pending_.size() && pending_[delivered].utime <= now_us) {
    arrived.push_back(pending_[delivered]);
    ++delivered;
  }
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(delivered));
}

void RtrCommandSource::on_odometry(TimestampUs utime, const Pose2& pose) {
  if (options_.pose_source == RtrPoseSource::kOdometry) on_pose(utime, pose);
}

void RtrCommandSource::on_true_pose(const StampedPose2& pose) {
  if (options_.pose_source == RtrPoseSource::kTruePose) {
    on_pose(pose.utime, options_.start_pose.between(pose.pose));
  }
}

void RtrCommandSource::on_pose(TimestampUs utime, const Pose2& pose) {
  double dt_s = 0.0;
  if (!last_pose_us_ || path_replaced_) {
    // set_path takes the path from the first waypoint not already reached from here.
    controller_.set_path(waypoints_, pose);
    path_replaced_ = false;
  }
  if (last_pose_us_) dt_s = us_to_seconds(utime - *last_pose_us_);
  last_pose_us_ = utime;
  // On the first pose dt is 0: the velocity limiter holds its (zero) output, which still
  // starts the firmware's watchdog clock.
  const VelocityCommand cmd = controller_.update(pose, dt_s);
  if (controller_.done() && !done_at_us_) done_at_us_ = utime;
  pending_.push_back(MotorCommand::body_velocity(utime, cmd.v_mps, cmd.w_radps));
  ++commands_sent_;
}

}  // namespace botlab::sim
