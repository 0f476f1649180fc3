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
  std::vector<Point2> path_;
  std::optional<Pose2> last_;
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
  }
  return n;
}

ExploreReport run_exploration(const ExploreRunOptions& options, const ProgressFn& progress,
                              ExploreRunArtifacts* artifacts) {
  const auto wall_start = std::chrono::steady_clock::now();
  auto wall_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  const sim::World world = sim::World::from_map_file(options.world_path);
  const OccupancyGrid truth = check_run_inputs(options, world);
  const Pose2 start = options.start.value_or(Pose2{});
  const ReachableSpace reachable =
      reachable_free_space(truth, {start.x, start.y}, options.sim.robot.footprint_radius_m);

  sim::SimOptions sim_options = options.sim;
  sim_options.seed = options.seed;
  sim_options.start_pose = start;
  const ExploreRunNodeOptions node_options = run_node_options(options, truth);
  SlamNode slam_node(node_options.slam_node, node_options.slam);
  ExplorationNode exploration(node_options.exploration, node_options.explorer);
  PathFollowerNode follower(node_options.follower);

  std::unique_ptr<LogWriter> log;
  if (!options.out_dir.empty()) {
    std::filesystem::create_directories(options.out_dir);
    log = std::make_unique<LogWriter>((std::filesystem::path(options.out_dir) / "run.log").string());
  }

  BusCommands commands;
  MessageBus bus;
  std::vector<Point2> slam_path;
  std::optional<Pose2> last_slam_pose;
  if (log) {
    bus.add_sink([&](TimestampUs t, const std::string& channel, const std::vector<uint8_t>& data) {
      log->write(t, channel, data);
    });
  }
  std::vector<double> slam_scan_ms;
  bus.add_sink([&](TimestampUs, const std::string& channel, const std::vector<uint8_t>& data) {
    if (channel != channels::kSlamPose) return;
    for (const slam::ScanOutcome& o : slam_node.last_outcomes()) slam_scan_ms.push_back(o.update_time_ms);
    if (const auto msg = decode_message<lcmtypes::pose_xyt_t>(data)) {
      slam_path.push_back({msg->x, msg->y});
      last_slam_pose = Pose2{msg->x, msg->y, msg->theta};
    }
  });
  // Attached in this order: of two nodes on one channel, SLAM hears ODOMETRY before the
  // follower, and the follower hears SLAM_POSE before the exploration node.
  bus.attach(slam_node);
  bus.attach(follower);
  bus.attach(exploration);
  bus.subscribe(channels::kMotorCommand, [&](TimestampUs t, const std::string&, const std::vector<uint8_t>& data) {
    if (const auto msg = decode_message<lcmtypes::mbot_motor_command_t>(data)) {
      commands.add(sim::MotorCommand::body_velocity(t, msg->trans_v, msg->angular_v));
    }
    return std::vector<NodeMessage>{};
  });

  // The simulator's outputs go onto the bus; the commands it receives are on the bus already.
  sim::MessageObserver observer(
      [&](TimestampUs t, const std::string& channel, const std::vector<uint8_t>& data) {
        bus.publish(t, channel, data);
      },
      sim::MessageObserver::Commands::kSkip);
  TruthRecorder truth_recorder;
  sim::Simulation simulation(world, sim_options, commands);
  simulation.add_observer(observer);
  simulation.add_observer(truth_recorder);

  const double setup_s = wall_s();
  const TimestampUs step_us = 100000;
  const TimestampUs max_us = seconds_to_us(options.max_sim_time_s);
  std::optional<TimestampUs> finished_us;
  bool time_limit = false;
  double next_progress_s = options.progress_period_s;
  const Explorer& explorer = exploration.explorer();
  for (TimestampUs t = step_us;; t += step_us) {
    simulation.run_until(t);
    if (explorer.finished() && !finished_us) finished_us = t;
    if (finished_us && t >= *finished_us + seconds_to_us(options.settle_after_finish_s)) break;
    if (!finished_us && t >= max_us) {
      time_limit = true;
      break;
    }
    if (progress && wall_s() >= next_progress_s) {
      next_progress_s = wall_s() + options.progress_period_s;
      ExploreProgress p;
      p.sim_time_s = us_to_seconds(t);
      p.wall_time_s = wall_s() - setup_s;
      p.state = explorer.state();
      p.frontiers = explorer.frontiers().size();
      p.explored_fraction = explored_coverage(reachable, truth, slam_node.core().map()).fraction();
      progress(p);
    }
  }
  const double loop_end_s = wall_s();
  if (log) log->flush();

  ExploreReport report;
  report.world_path = options.world_path;
  report.start = start;
  report.seed = options.seed;
  report.final_state = explorer.state();
  report.failure_reason = explorer.status().failure_reason;
  report.time_limit_reached = time_limit;
  if (time_limit) {
    report.failure_reason = "simulated time limit of " + std::to_string(options.max_sim_time_s) +
                            " s reached in " + to_string(explorer.state());
  }
  const OccupancyGrid& map = slam_node.core().map();
  report.coverage = explored_coverage(reachable, truth, map);
  double farthest_m = 0.0;
  for (int y = 0; y < reachable.height; ++y) {
    for (int x = 0; x < reachable.width; ++x) {
      if (!reachable.mask[static_cast<std::size_t>(y) * static_cast<std::size_t>(reachable.width) +
                          static_cast<std::size_t>(x)]) {
        continue;
      }
      const bool edge = x == 0 || y == 0 || x == reachable.width - 1 || y == reachable.height - 1;
      if (edge) ++report.open_edge_cells;
      const Point2 c = truth.cell_center({x, y});
      farthest_m = std::max(farthest_m, std::hypot(c.x - start.x, c.y - start.y));
    }
  }
  report.coverage_lower_bound_m = 2.0 * std::max(0.0, farthest_m - sim_options.lidar.max_range_m);
  report.agreement = evaluation::compare_maps(map, truth);
  report.agreement_off_wall_faces = evaluation::compare_maps(map, without_wall_faces(truth));
  const Pose2 true_final = truth_recorder.last_.value_or(start);
  report.final_distance_to_home_m = distance(true_final, start);
  if (last_slam_pose) {
    report.final_estimated_distance_to_home_m = distance(*last_slam_pose, explorer.home().value_or(start));
    report.final_slam_error_m = distance(*last_slam_pose, true_final);
  }
  report.collisions = simulation.stats().collisions;
  report.contact_steps = simulation.stats().contact_steps;
  report.sim_time_s = us_to_seconds(simulation.now_us());
  report.driven_m = truth_recorder.driven_m_;
  for (const StateVisit& v : explorer.status().visits) report.states.push_back({v.state, us_to_seconds(v.utime)});
  report.explorer = explorer.status().counters;
  report.blacklist = explorer.blacklist().entries();
  report.frontiers_left = explorer.frontiers().size();
  report.unreachable_frontiers_left = explorer.status().unreachable_frontiers;
  report.scans_processed = slam_node.core().counters().scans_processed;
  report.paths_followed = follower.counters().paths;
  report.log_messages = bus.delivered();
  report.cycles = explorer.cycles();
  report.slam_scan_ms = std::move(slam_scan_ms);
  report.setup_wall_time_s = setup_s;
  report.wall_time_s = loop_end_s - setup_s;

  ExploreRunArtifacts local;
  ExploreRunArtifacts& out = artifacts ? *artifacts : local;
  out.world = truth;
  out.map = map;
  out.true_path = truth_recorder.path_;
  out.slam_path = slam_path;
  out.frontiers = explorer.frontiers();
  if (!options.out_dir.empty()) {
    const std::filesystem::path dir(options.out_dir);
    write_map_file(map, (dir / "map.map").string());
    write_run_image(out, report, explorer.options(), (dir / "map.png").string());
    write_report_json(report, (dir / "report.json").string());
  }
  return report;
}

}  // namespace botlab::explore
