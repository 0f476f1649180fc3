#include "botlab/explore/runner/explore_run.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "botlab/common/map_file.hpp"
#include "botlab/explore/runner/run_outputs.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/exploration_node.hpp"
#include "botlab/nodes/message_bus.hpp"
#include "botlab/nodes/path_follower_node.hpp"
#include "botlab/nodes/slam_node.hpp"
#include "botlab/slam/world_model.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "sim/lib/collision.hpp"
#include "sim/node/message_observer.hpp"

namespace botlab::explore {
namespace {

std::string format_point(Point2 p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "(" << p.x << ", " << p.y << ")";
  return s.str();
}

// Motor commands published on the bus, handed to the simulated firmware at its next poll.
class BusCommands : public sim::CommandSource {
 public:
  void add(const sim::MotorCommand& c) { pending_.push_back(c); }
  void poll(TimestampUs now_us, std::vector<sim::MotorCommand>& arrived) override {
    std::size_t used = 0;
    while (used < pending_.size() && pending_[used].utime <= now_us) arrived.push_back(pending_[used++]);
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(used));
  }

 private:
  std::vector<sim::MotorCommand> pending_;
};

// The true trajectory: a point every 0.1 s, the length driven, the last pose.
class TruthRecorder : public sim::SimObserver {
 public:
  void on_true_pose(const StampedPose2& p) override {
    if (last_) driven_m_ += distance(*last_, p.pose);
    last_ = p.pose;
    if (path_.empty() || p.utime >= next_sample_us_) {
      path_.push_back({p.pose.x, p.pose.y});
      next_sample_us_ = p.utime + 100000;
    }
  }
  void on_collision(const sim::CollisionEvent& e) override {
    collisions_.push_back(
        {us_to_seconds(e.utime), e.pose, slam_pose_ ? std::optional<Pose2>(*slam_pose_) : std::nullopt});
  }
  std::vector<Point2> path_;
  std::optional<Pose2> last_;
  const std::optional<Pose2>* slam_pose_ = nullptr;  // the run's last SLAM pose
  std::vector<ExploreReport::CollisionRecord> collisions_;
  double driven_m_ = 0.0;
  TimestampUs next_sample_us_ = 0;
};

// The world with its wall-face cells (free cells with a wall 4-neighbour) made unknown.
OccupancyGrid without_wall_faces(const OccupancyGrid& world) {
  OccupancyGrid out = world;
  for (int y = 0; y < world.height(); ++y) {
    for (int x = 0; x < world.width(); ++x) {
      if (world.log_odds({x, y}) >= 0) continue;
      if (world.log_odds({x + 1, y}) > 0 || world.log_odds({x - 1, y}) > 0 || world.log_odds({x, y + 1}) > 0 ||
          world.log_odds({x, y - 1}) > 0) {
        out.set_log_odds({x, y}, 0);
      }
    }
  }
  return out;
}

}  // namespace

ExploreRunOptions default_run_options() {
  ExploreRunOptions o;
  o.slam.mode = slam::SlamMode::kFullSlam;
  o.slam.ray_timing.mode = slam::RayTimingOptions::Mode::kLogged;
  slam::assume_simulated_robot(o.slam.mapper, o.slam.sensor, o.slam.action);
  o.slam.map_period_s = 0.5;
  o.slam.filter.num_particles = 300;
  o.slam.sensor.ray_stride = 2;
  o.final_distance_threshold_m = 0.01;
  o.controller.kd = 1.5;
  o.controller.kw = 2.5;
  return o;
}

OccupancyGrid check_run_inputs(const ExploreRunOptions& options, const sim::World& world) {
  OccupancyGrid truth = read_map_file(options.world_path);
  if (count_free_cells(truth) == 0) {
    throw std::invalid_argument("world " + options.world_path +
                                " has no free cells (log-odds < 0): there is nothing to explore");
  }
  const Pose2 start = options.start.value_or(Pose2{});
  const Point2 p{start.x, start.y};
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.theta)) {
    throw std::invalid_argument("start pose is not finite");
  }
  if (!world.in_grid(p)) {
    const Point2 hi = world.max_corner();
    throw std::invalid_argument("start " + format_point(p) + " is outside the world's grid, which spans " +
                                format_point(world.origin()) + " to " + format_point(hi));
  }
  const double radius_m = options.sim.robot.footprint_radius_m;
  const sim::FootprintCollider collider(world, radius_m);
  CellIndex wall;
  if (collider.overlaps(p, &wall)) {
    std::ostringstream s;
    s << "start " << format_point(p) << " puts the robot (footprint radius " << radius_m
      << " m) into collision with wall cell (" << wall.x << ", " << wall.y << ") at "
      << format_point(world.cell_center(wall)) << "; choose a free start with --start x,y,theta";
    throw std::invalid_argument(s.str());
  }
  if (reachable_free_space(truth, p, radius_m).cells == 0) {
    std::ostringstream s;
    s << "start " << format_point(p) << " is not on free space (log-odds < 0) at least " << radius_m
      << " m from every wall: no reachable free space to explore; choose a start with --start x,y,theta";
    throw std::invalid_argument(s.str());
  }
  return truth;
}

ExploreRunNodeOptions run_node_options(const ExploreRunOptions& options, const OccupancyGrid& truth) {
  ExploreRunNodeOptions n;
  n.slam = options.slam;
  n.slam.seed = options.seed;
  n.slam.initial_pose = options.start.value_or(Pose2{});
  n.slam.map = {truth.width(), truth.height(), truth.meters_per_cell(), truth.origin()};
  n.slam_node.publish_particles = options.log_particles;
  n.slam_node.use_gyro = options.slam_gyro;
  n.explorer = options.explorer;
  n.follower.rtr = options.controller;
  n.follower.final_distance_threshold_m = options.final_distance_threshold_m;
  if (options.speed_shaping) {
    n.follower.rtr.shape_speed = true;
    n.follower.clearance_map_channel = channels::kSlamMap;
    n.follower.lidar_channel = channels::kLidar;
  }
  return n;
}

namespace {

using SteadyClock = std::chrono::steady_clock;

// One run of `botlab explore`: the world, the three nodes on a bus, the simulator, and what is
// recorded for the report. The steps of run_exploration, in order: wire(), loop(), report(),
// write_outputs().
class ExplorationRun {
 public:
  ExplorationRun(const ExploreRunOptions& options, SteadyClock::time_point wall_start)
      : options_(options),
        wall_start_(wall_start),
        world_(sim::World::from_map_file(options.world_path)),
        truth_(check_run_inputs(options, world_)),
        start_(options.start.value_or(Pose2{})),
        reachable_(reachable_free_space(truth_, {start_.x, start_.y}, options.sim.robot.footprint_radius_m)),
        node_options_(run_node_options(options, truth_)),
        slam_node_(node_options_.slam_node, node_options_.slam),
        exploration_(node_options_.exploration, node_options_.explorer),
        follower_(node_options_.follower),
        sim_options_(simulation_options(options)),
        observer_([this](TimestampUs t, const std::string& channel,
                         const std::vector<uint8_t>& data) { bus_.publish(t, channel, data); },
                  sim::MessageObserver::Commands::kSkip),
        simulation_(world_, sim_options_, commands_) {
    if (!options.out_dir.empty()) {
      std::filesystem::create_directories(options.out_dir);
      log_ = std::make_unique<LogWriter>((std::filesystem::path(options.out_dir) / "run.log").string());
    }
    simulation_.add_observer(observer_);
    simulation_.add_observer(truth_recorder_);
    truth_recorder_.slam_pose_ = &last_slam_pose_;
  }

  double wall_s() const { return std::chrono::duration<double>(SteadyClock::now() - wall_start_).count(); }

  // The bus: the run log, SLAM's pose and scan times for the report, the nodes, and the motor
  // commands to the simulated firmware.
  void wire() {
    if (log_) {
      bus_.add_sink([this](TimestampUs t, const std::string& channel, const std::vector<uint8_t>& data) {
        log_->write(t, channel, data);
      });
    }
    bus_.add_sink([this](TimestampUs, const std::string& channel, const std::vector<uint8_t>& data) {
      if (channel != channels::kSlamPose) return;
      for (const slam::ScanOutcome& o : slam_node_.last_outcomes()) slam_scan_ms_.push_back(o.update_time_ms);
      if (const auto msg = decode_message<lcmtypes::pose_xyt_t>(data)) {
        slam_path_.push_back({msg->x, msg->y});
        last_slam_pose_ = Pose2{msg->x, msg->y, msg->theta};
      }
    });
    // Attached in this order: of two nodes on one channel, SLAM hears ODOMETRY before the
    // follower, and the follower hears SLAM_POSE before the exploration node.
    bus_.attach(slam_node_);
    bus_.attach(follower_);
    bus_.attach(exploration_);
    bus_.subscribe(channels::kMotorCommand,
                   [this](TimestampUs t, const std::string&, const std::vector<uint8_t>& data) {
                     if (const auto msg = decode_message<lcmtypes::mbot_motor_command_t>(data)) {
                       commands_.add(sim::MotorCommand::body_velocity(t, msg->trans_v, msg->angular_v));
                     }
                     return std::vector<NodeMessage>{};
                   });
    setup_s_ = wall_s();
  }

  // Simulated time in 0.1 s steps to COMPLETED / FAILED (and settle_after_finish_s more) or the
  // time limit, with a progress call every progress_period_s of wall time.
  void loop(const ProgressFn& progress) {
    const TimestampUs step_us = 100000;
    const TimestampUs max_us = seconds_to_us(options_.max_sim_time_s);
    std::optional<TimestampUs> finished_us;
    double next_progress_s = options_.progress_period_s;
    const Explorer& explorer = exploration_.explorer();
    for (TimestampUs t = step_us;; t += step_us) {
      simulation_.run_until(t);
      if (explorer.finished() && !finished_us) finished_us = t;
      if (finished_us && t >= *finished_us + seconds_to_us(options_.settle_after_finish_s)) break;
      if (!finished_us && t >= max_us) {
        time_limit_ = true;
        break;
      }
      if (progress && wall_s() >= next_progress_s) {
        next_progress_s = wall_s() + options_.progress_period_s;
        ExploreProgress p;
        p.sim_time_s = us_to_seconds(t);
        p.wall_time_s = wall_s() - setup_s_;
        p.state = explorer.state();
        p.frontiers = explorer.frontiers().size();
        p.explored_fraction = explored_coverage(reachable_, truth_, slam_node_.core().map()).fraction();
        progress(p);
      }
    }
    loop_end_s_ = wall_s();
    if (log_) log_->flush();
  }

  ExploreReport report() {
    const Explorer& explorer = exploration_.explorer();
    ExploreReport r;
    r.world_path = options_.world_path;
    r.start = start_;
    r.seed = options_.seed;
    r.final_state = explorer.state();
    r.failure_reason = explorer.status().failure_reason;
    r.time_limit_reached = time_limit_;
    if (time_limit_) {
      r.failure_reason = "simulated time limit of " + std::to_string(options_.max_sim_time_s) + " s reached in " +
                         to_string(explorer.state());
    }
    const OccupancyGrid& map = slam_node_.core().map();
    r.coverage = explored_coverage(reachable_, truth_, map);
    r.open_edge_cells = open_edge_cells(reachable_);
    const CoverageLowerBounds bounds =
        coverage_lower_bounds(reachable_, truth_, {start_.x, start_.y}, sim_options_.lidar.max_range_m);
    r.coverage_lower_bound_m = bounds.straight_m;
    r.coverage_geodesic_lower_bound_m = bounds.geodesic_m;
    r.agreement = evaluation::compare_maps(map, truth_);
    r.agreement_off_wall_faces = evaluation::compare_maps(map, without_wall_faces(truth_));
    const Pose2 true_final = truth_recorder_.last_.value_or(start_);
    r.final_distance_to_home_m = distance(true_final, start_);
    if (last_slam_pose_) {
      r.final_estimated_distance_to_home_m = distance(*last_slam_pose_, explorer.home().value_or(start_));
      r.final_slam_error_m = distance(*last_slam_pose_, true_final);
    }
    r.collisions = simulation_.stats().collisions;
    r.contact_steps = simulation_.stats().contact_steps;
    r.collision_events = truth_recorder_.collisions_;
    r.sim_time_s = us_to_seconds(simulation_.now_us());
    r.driven_m = truth_recorder_.driven_m_;
    for (const StateVisit& v : explorer.status().visits) r.states.push_back({v.state, us_to_seconds(v.utime)});
    r.explorer = explorer.status().counters;
    r.blacklist = explorer.blacklist().entries();
    r.frontiers_left = explorer.frontiers().size();
    r.unreachable_frontiers_left = explorer.status().unreachable_frontiers;
    r.scans_processed = slam_node_.core().counters().scans_processed;
    r.paths_followed = follower_.counters().paths;
    r.log_messages = bus_.delivered();
    r.cycles = explorer.cycles();
    r.slam_scan_ms = slam_scan_ms_;
    r.setup_wall_time_s = setup_s_;
    r.wall_time_s = loop_end_s_ - setup_s_;
    return r;
  }

  void artifacts(ExploreRunArtifacts& out) const {
    out.world = truth_;
    out.map = slam_node_.core().map();
    out.true_path = truth_recorder_.path_;
    out.slam_path = slam_path_;
    out.frontiers = exploration_.explorer().frontiers();
    out.targets = exploration_.explorer().target_history();
  }

  void write_outputs(const ExploreRunArtifacts& out, const ExploreReport& r) const {
    if (options_.out_dir.empty()) return;
    const std::filesystem::path dir(options_.out_dir);
    write_map_file(out.map, (dir / "map.map").string());
    write_run_image(out, r, exploration_.explorer().options(), (dir / "map.png").string());
    write_report_json(r, (dir / "report.json").string());
  }

 private:
  static sim::SimOptions simulation_options(const ExploreRunOptions& options) {
    sim::SimOptions o = options.sim;
    o.seed = options.seed;
    o.start_pose = options.start.value_or(Pose2{});
    return o;
  }
  static std::size_t open_edge_cells(const ReachableSpace& reachable) {
    std::size_t n = 0;
    for (int y = 0; y < reachable.height; ++y) {
      for (int x = 0; x < reachable.width; ++x) {
        const bool edge = x == 0 || y == 0 || x == reachable.width - 1 || y == reachable.height - 1;
        if (edge && reachable.mask[static_cast<std::size_t>(y) * static_cast<std::size_t>(reachable.width) +
                                   static_cast<std::size_t>(x)]) {
          ++n;
        }
      }
    }
    return n;
  }

  const ExploreRunOptions& options_;
  SteadyClock::time_point wall_start_;
  const sim::World world_;
  const OccupancyGrid truth_;
  const Pose2 start_;
  const ReachableSpace reachable_;
  const ExploreRunNodeOptions node_options_;
  SlamNode slam_node_;
  ExplorationNode exploration_;
  PathFollowerNode follower_;
  const sim::SimOptions sim_options_;
  std::unique_ptr<LogWriter> log_;
  BusCommands commands_;
  MessageBus bus_;
  sim::MessageObserver observer_;
  TruthRecorder truth_recorder_;
  sim::Simulation simulation_;
  std::vector<Point2> slam_path_;
  std::optional<Pose2> last_slam_pose_;
  std::vector<double> slam_scan_ms_;
  double setup_s_ = 0.0;
  double loop_end_s_ = 0.0;
  bool time_limit_ = false;
};

}  // namespace

ExploreReport run_exploration(const ExploreRunOptions& options, const ProgressFn& progress,
                              ExploreRunArtifacts* artifacts) {
  ExplorationRun run(options, SteadyClock::now());
  run.wire();
  run.loop(progress);
  const ExploreReport report = run.report();
  ExploreRunArtifacts local;
  ExploreRunArtifacts& out = artifacts ? *artifacts : local;
  run.artifacts(out);
  run.write_outputs(out, report);
  return report;
}

}  // namespace botlab::explore
