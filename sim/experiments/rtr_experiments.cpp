#include "sim/experiments/rtr_experiments.hpp"

#include <algorithm>
#include <cmath>

namespace botlab::sim::experiments {
namespace {

class Recorder : public SimObserver {
 public:
  Recorder(const Pose2& start, double wheel_base_m, const RtrCommandSource& source)
      : start_(start), wheel_base_m_(wheel_base_m), source_(source) {}
  void on_command(TimestampUs, const MotorCommand& c) override {
    if (c.kind == MotorCommand::Kind::kBodyVelocity) last_command_ = c;
  }
  void on_firmware_tick(const FirmwareTick& tick, const WheelTruth&) override {
    series.t_s.push_back(us_to_seconds(tick.utime));
    series.odometry.push_back(tick.odometry);
    series.command_v_mps.push_back(last_command_.a);
    series.command_w_radps.push_back(last_command_.b);
    series.measured_v_mps.push_back(0.5 * (tick.left.measured_mps + tick.right.measured_mps));
    series.measured_w_radps.push_back((tick.right.measured_mps - tick.left.measured_mps) / wheel_base_m_);
    series.target.push_back(static_cast<int>(source_.controller().target_index()));
  }
  // TRUE_POSE follows each tick at the same time (both 100 Hz).
  void on_true_pose(const StampedPose2& p) override { series.truth.push_back(start_.between(p.pose)); }
  RtrSeries series;

 private:
  Pose2 start_;
  double wheel_base_m_;
  const RtrCommandSource& source_;
  MotorCommand last_command_;
};

RtrRun run_rtr(const RunSetup& setup, const std::vector<Pose2>& path, RtrPoseSource pose_source,
               const RtrOptions& controller, double duration_s, int laps, bool observed, bool lidar) {
  SimOptions o = base_options(setup, {0.0, 0.0, 0.0});
  o.lidar.enabled = lidar;
  RtrSourceOptions ro;
  ro.pose_source = pose_source;
  ro.start_pose = o.start_pose;
  ro.controller = controller;
  RtrCommandSource source(path, ro);
  Simulation sim(open_arena(), o, source);
  // The observers in botlab-sim's order: the log first, then the controller.
  if (observed) {
    for (SimObserver* obs : setup.observers) sim.add_observer(*obs);
  }
  sim.add_observer(source);
  Recorder rec(o.start_pose, o.firmware.drive.wheel_base_m, source);
  sim.add_observer(rec);
  sim.run_until(seconds_to_us(duration_s));

  RtrRun run;
  run.pose_source = pose_source;
  run.done = source.done();
  if (source.done_at_us()) run.done_s = us_to_seconds(*source.done_at_us());
  run.collisions = sim.stats().collisions;
  run.watchdog_stops = sim.stats().firmware.watchdog_stops;
  RtrSeries& s = rec.series;
  const std::size_t n = std::min(s.t_s.size(), s.truth.size());
  double sum2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = distance(s.odometry[i], s.truth[i]);
    sum2 += d * d;
    run.errors.max_position_m = std::max(run.errors.max_position_m, d);
  }
  run.errors.rms_position_m = std::sqrt(sum2 / static_cast<double>(n));
  run.final_truth = s.truth[n - 1];
  run.final_odometry = s.odometry[n - 1];
  run.errors.final_position_m = distance(run.final_odometry, run.final_truth);
  run.errors.final_heading_rad = std::abs(angle_diff(run.final_odometry.theta, run.final_truth.theta));
  // A lap ends when the controller moves on from the lap's last waypoint (or finishes).
  const int per_lap = static_cast<int>(path.size()) / laps;
  for (std::size_t i = 1; i < n; ++i) {
    const bool next_lap = s.target[i] != s.target[i - 1] && (s.target[i - 1] + 1) % per_lap == 0;
    const bool finished = run.done_s >= 0.0 && s.t_s[i - 1] < run.done_s && s.t_s[i] >= run.done_s;
    if (next_lap || (finished && static_cast<int>(run.lap_end_s.size()) < laps)) {
      run.lap_end_s.push_back(s.t_s[i]);
      run.lap_end_truth_distance_m.push_back(std::hypot(s.truth[i].x, s.truth[i].y));
    }
  }
  s.t_s.resize(n);
  run.series = std::move(s);
  return run;
}

std::vector<Pose2> rectangle_waypoints(double w, double h, int laps) {
  std::vector<Pose2> out;
  for (int lap = 0; lap < laps; ++lap) {
    out.push_back({w, 0.0, 0.5 * kPi});
    out.push_back({w, h, kPi});
    out.push_back({0.0, h, -0.5 * kPi});
    out.push_back({0.0, 0.0, 0.0});
  }
  return out;
}

}  // namespace

RectangleResult run_odometry_rectangle_experiment(const RunSetup& setup) {
  RectangleResult r;
  RtrOptions precise;
  precise.distance_threshold_m = 0.01;
  r.run = run_rtr(setup, rectangle_waypoints(r.width_m, r.height_m, r.laps), RtrPoseSource::kOdometry, precise, 90.0,
                  r.laps, true, true);
  return r;
}

SquareResult run_rtr_square_experiment(const RunSetup& setup) {
  SquareResult r;
  const std::vector<Pose2> path = square_waypoints(r.side_m, r.laps);
  r.on_odometry = run_rtr(setup, path, RtrPoseSource::kOdometry, RtrOptions{}, r.duration_s, r.laps, true, true);
  r.on_true_pose = run_rtr(setup, path, RtrPoseSource::kTruePose, RtrOptions{}, r.duration_s, r.laps, false, false);
  return r;
}

}  // namespace botlab::sim::experiments
