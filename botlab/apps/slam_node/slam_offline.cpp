#include "botlab/apps/slam_node/slam_offline.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "botlab/common/grid_image.hpp"
#include "botlab/common/input_error.hpp"
#include "botlab/apps/slam_node/localization_status.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/evaluation/map_agreement.hpp"
#include "botlab/evaluation/trajectory_metrics.hpp"
#include "botlab/evaluation/truth_map.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/lidar_conversion.hpp"
#include "botlab/nodes/log_runner.hpp"
#include "lcmtypes/lidar_t.hpp"

namespace botlab {

using evaluation::CompareSettings;
using evaluation::LoggedPose;
using evaluation::PoseClock;
using evaluation::TruthReference;

namespace {

constexpr char kRetimedTruthName[] = "TRUTH_RETIMED";
// The back end's final, optimised trajectory (full SLAM): each scan at its pose in the graph
// after the last loop closure, written with the timestamp its online pose was written with.
constexpr char kOptimizedName[] = "slam_optimized";

std::vector<StampedPose2> on_log_clock(const std::vector<LoggedPose>& poses) {
  std::vector<StampedPose2> out;
  for (const LoggedPose& p : poses) out.push_back({p.log_us, p.pose});
  return out;
}

void draw_trajectory(cv::Mat& image, const OccupancyGrid& grid, const std::vector<Pose2>& poses,
                     const cv::Scalar& colour, int pixels_per_cell) {
  std::vector<cv::Point> points;
  for (const Pose2& p : poses) points.push_back(world_to_pixel(grid, {p.x, p.y}, {pixels_per_cell}));
  if (points.size() > 1) cv::polylines(image, points, false, colour, 1, cv::LINE_AA);
}

void write_picture(const OfflineOptions& options, const OccupancyGrid& grid, const std::vector<LoggedPose>& ours,
                   const std::vector<LoggedPose>* truth) {
  cv::Mat image = render_grid(grid, {options.png_pixels_per_cell});
  int legend_y = 16;
  auto legend = [&](const std::string& text, const cv::Scalar& colour) {
    cv::putText(image, text, {6, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
    legend_y += 16;
  };
  if (truth && !truth->empty()) {
    const std::optional<Pose2> align = evaluation::truth_alignment(
        on_log_clock(ours), on_log_clock(*truth),
        {evaluation::TrajectoryCompareOptions{}.max_truth_gap_s, options.truth_alignment, {}});
    std::vector<Pose2> poses;
    for (const LoggedPose& p : *truth) poses.push_back(align.value_or(Pose2{}).compose(p.pose));
    draw_trajectory(image, grid, poses, {0, 150, 0}, options.png_pixels_per_cell);
    legend(options.truth_channel, {0, 150, 0});
  }
  std::vector<Pose2> poses;
  for (const LoggedPose& p : ours) poses.push_back(p.pose);
  draw_trajectory(image, grid, poses, {0, 0, 220}, options.png_pixels_per_cell);
  legend("slam", {0, 0, 220});
  write_png(image, options.png);
}

// The final trajectory as CSV: optimised poses where the back end holds them, else online ones.
void write_trajectory(const std::string& path, const slam::SlamCore& core, const std::vector<LoggedPose>& online) {
  std::vector<StampedPose2> poses = core.optimized_trajectory();
  if (poses.empty()) {
    for (const LoggedPose& p : online) poses.push_back({p.utime, p.pose});
  }
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing the trajectory");
  out << "utime,x_m,y_m,theta_rad\n";
  out.precision(9);
  for (const StampedPose2& p : poses)
    out << p.utime << ',' << p.pose.x << ',' << p.pose.y << ',' << p.pose.theta << '\n';
  if (!out.flush()) throw std::runtime_error(path + ": write failed");
}

// Our estimates from the `scan`-th (1-based) on against the truth, on every clock, with the
// truth as logged (an alignment fitted to these estimates would hide a wrong convergence).
AfterConfidentReport accuracy_after(const std::vector<LoggedPose>& poses, uint64_t scan,
                                    const TruthReference& reference, evaluation::TrajectoryAlignment alignment) {
  const std::vector<LoggedPose> after(
      poses.begin() + static_cast<std::ptrdiff_t>(std::min<uint64_t>(scan - 1, poses.size())), poses.end());
  CompareSettings settings;
  settings.alignment =
      alignment == evaluation::TrajectoryAlignment::kBestFit ? evaluation::TrajectoryAlignment::kNone : alignment;
  AfterConfidentReport a;
  a.from_scan = scan;
  a.alignment = alignment_name(settings);
  for (PoseClock clock : evaluation::kPoseClocks) {
    if (!has_clock(reference, clock) || after.empty()) continue;
    settings.clock = clock;
    a.errors[clock_name(clock)] = pose_errors(after, reference, settings);
  }
  return a;
}

// The final map against the map drawn from the truth (evaluation/truth_map.hpp): the truth at
// each processed scan's time on the lidar-offset clock (the scan's utime + the LIDAR clock
// offset), registered by the absolute trajectory error's best fit of the final trajectory (the
// back end's optimised poses when it holds them, which the map was redrawn from; else the
// online estimates); the log's LIDAR read a second time, so no scan is kept during the run.
TruthMapReport truth_map_agreement(const OfflineOptions& options, const SlamNodeOptions& node_options,
                                   const slam::SlamCore& core, const std::vector<LoggedPose>& poses,
                                   const std::vector<LoggedPose>& optimized, const TruthReference& reference) {
  const auto started = std::chrono::steady_clock::now();
  TruthMapReport t;
  t.truth = options.truth_channel;
  t.clock = clock_name(PoseClock::kLidarOffset);
  t.registration = std::string("best-fit of ") + (optimized.empty() ? "slam" : kOptimizedName);
  if (!has_clock(reference, PoseClock::kLidarOffset)) {
    t.not_computed = "the log has no LIDAR clock offset to put the scans on the truth's clock";
    return t;
  }
  CompareSettings settings;
  settings.clock = PoseClock::kLidarOffset;
  const evaluation::TrajectoryErrors errors = pose_errors(poses, reference, settings);
  const evaluation::AbsoluteTrajectoryError ate = evaluation::absolute_trajectory_error(
      optimized.empty() ? errors.residuals : pose_errors(optimized, reference, settings).residuals);
  if (!ate.enough_poses()) {
    t.not_computed = std::to_string(ate.poses) + " scans with a truth pose; the registration needs at least " +
                     std::to_string(evaluation::AbsoluteTrajectoryError::kMinPoses);
    return t;
  }
  std::unordered_map<TimestampUs, Pose2> truth_at_scan;  // by the scan's utime (robot clock)
  for (const evaluation::PoseResidual& p : errors.residuals)
    truth_at_scan.emplace(p.utime - *reference.lidar_offset_us, p.truth);
  evaluation::TruthMapOptions o;
  o.scan = core.options().scan;
  o.scan.max_range_m = core.max_range_m();
  o.mapper = core.options().mapper;
  o.lidar_pose = core.options().lidar_pose;
  evaluation::TruthMap truth_map(core.map(), ate.truth_to_estimate, o);
  LogReader reader(options.log_path);
  while (const std::optional<LogEvent> event = reader.next()) {
    if (event->channel != node_options.channels.lidar) continue;
    const auto msg = decode_message<lcmtypes::lidar_t>(event->data);
    if (!msg) continue;
    const auto truth = truth_at_scan.find(msg->utime);
    if (truth == truth_at_scan.end()) continue;
    const std::optional<slam::LidarScan> scan = scan_from_message(*msg, node_options.lidar_convention);
    if (!scan || slam::scan_problem(*scan)) continue;
    truth_map.add_scan(*scan, truth->second);
    truth_at_scan.erase(truth);  // each scan once, as the core takes the first of a repeated utime
  }
  t.agreement = evaluation::agreement_with_truth_map(core.map(), truth_map);
  t.scans_drawn = truth_map.scans();
  t.truth_to_estimate = ate.truth_to_estimate;
  t.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return t;
}

// The log read once before the run: what it holds, the LIDAR clock offset, the poses to compare.
struct LogInventory {
  LoggedPoses logged;
  const std::vector<LoggedPose>* truth = nullptr;       // the truth channel's poses; null without
  const std::vector<LoggedPose>* odometry = nullptr;    // the odometry channel's
  const std::vector<LoggedPose>* input_pose = nullptr;  // the log's own pose_out channel (SLAM_POSE)
};

LogInventory read_inventory(const OfflineOptions& options, const SlamChannels& ch) {
  LogInventory inventory;
  inventory.logged = read_logged_poses(options.log_path, {options.truth_channel, ch.odometry, ch.pose_out}, ch.lidar);
  auto find = [&](const std::string& channel) -> const std::vector<LoggedPose>* {
    const auto it = inventory.logged.channels.find(channel);
    return it != inventory.logged.channels.end() ? &it->second : nullptr;
  };
  inventory.truth = find(options.truth_channel);
  inventory.odometry = find(ch.odometry);
  inventory.input_pose = find(ch.pose_out);
  return inventory;
}

// What the replay collected as it went.
struct Replay {
  std::vector<LoggedPose> poses;  // ours; log_us is the timestamp they were written with
  std::vector<double> update_time_ms;
  std::vector<ConfidenceEvent> confidence_events;
  std::map<std::string, PublishedCount> published;  // by channel
  std::vector<LogProblem> problems;
};

// "slam: 45% of LOG, 120 scans" on stderr at every 5 % of the file read.
class ProgressLine {
 public:
  ProgressLine(const OfflineOptions& options, const SlamNode& node) : options_(options), node_(node) {}
  void update(uint64_t consumed, uint64_t size) {
    if (!options_.progress || size == 0) return;
    const int step = static_cast<int>(20 * consumed / size);
    if (step <= step_) return;
    step_ = step;
    std::cerr << "\rslam: " << 5 * step << "% of " << options_.log_path << ", "
              << node_.core().counters().scans_processed << " scans" << std::flush;
  }

 private:
  const OfflineOptions& options_;
  const SlamNode& node_;
  int step_ = 0;
};

// Localization only: the confident / lost lines on stdout (off the progress line), and the events.
void observe_confidence(const OfflineOptions& options, const SlamNode& node, ConfidenceTracker& confidence,
                        std::vector<ConfidenceEvent>& events) {
  const std::size_t before = confidence.events().size();
  if (options.progress && std::any_of(node.last_outcomes().begin(), node.last_outcomes().end(), [](const auto& o) {
        return o.confidence && (o.confidence->became_confident || o.confidence->lost_confidence);
      })) {
    std::cerr << "\n";  // off the progress line
  }
  confidence.observe(node.last_outcomes(), &std::cout);
  for (std::size_t i = before; i < confidence.events().size(); ++i) events.push_back(confidence.events()[i]);
}

// Runs the node over the log: the output log written as it goes, our poses and update times
// collected, damage reported on stderr, progress shown.
Replay replay_log(const OfflineOptions& options, SlamNode& node, std::optional<ConfidenceTracker>& confidence) {
  const SlamChannels& ch = node.options().channels;
  std::unique_ptr<LogWriter> writer;
  if (!options.out_log.empty()) writer = std::make_unique<LogWriter>(options.out_log);
  Replay replay;
  ProgressLine progress(options, node);
  LogRunHooks hooks;
  hooks.outputs = [&](TimestampUs timestamp_us, const std::vector<NodeMessage>& messages) {
    for (const NodeMessage& m : messages) {
      if (writer) writer->write(timestamp_us, m.channel, m.data);
      PublishedCount& p = replay.published[m.channel];
      ++p.messages;
      p.bytes += m.data.size();
    }
    for (const slam::ScanOutcome& o : node.last_outcomes()) {
      replay.poses.push_back({timestamp_us, o.utime, o.pose});
      replay.update_time_ms.push_back(o.update_time_ms);
    }
    if (confidence) observe_confidence(options, node, *confidence, replay.confidence_events);
  };
  hooks.problem = [&](const LogProblem& problem) {
    std::cerr << "\nslam: warning: " << options.log_path << ": " << describe(problem) << " (continuing)\n";
  };
  hooks.event = [&](const LogEvent& event) {
    if (!writer) return;
    const bool clashes =
        event.channel == ch.pose_out || event.channel == ch.map_out || event.channel == ch.particles_out;
    writer->write(event.timestamp_us, clashes ? event.channel + options.input_suffix : event.channel, event.data);
  };
  hooks.progress = [&](uint64_t consumed, uint64_t size) { progress.update(consumed, size); };
  replay.problems = run_log(options.log_path, node, hooks).problems;
  if (writer) writer->flush();
  if (options.progress) std::cerr << "\n";
  return replay;
}

// The final map (.map), trajectory (CSV) and picture (PNG) that the options ask for.
void write_outputs(const OfflineOptions& options, const slam::SlamOptions& slam_options, const slam::SlamCore& core,
                   const std::vector<LoggedPose>& poses, const std::vector<LoggedPose>* truth) {
  if (!options.map_out.empty() && core.has_map()) write_map_file(core.map(), options.map_out);
  if (!options.trajectory_out.empty()) write_trajectory(options.trajectory_out, core, poses);
  if (!options.png.empty()) {
    const slam::MapGeometry& g = slam_options.map;
    const OccupancyGrid blank(g.width_cells, g.height_cells, g.meters_per_cell, g.origin);
    write_picture(options, core.has_map() ? core.map() : blank, poses, truth);
  }
}

// What ran and what each part of SLAM did.
OfflineReport run_report(const OfflineOptions& options, const SlamNode& node, const slam::SlamOptions& slam_options,
                         const Replay& replay, const std::optional<ConfidenceTracker>& confidence) {
  const slam::SlamCore& core = node.core();
  OfflineReport r;
  r.log = options.log_path;
  r.mode = slam_options.mode;
  r.seed = slam_options.seed;
  r.num_particles = slam_options.filter.num_particles;
  r.core = core.counters();
  r.node = node.counters();
  r.odometry = core.odometry_counters();
  if (node.options().use_gyro) {
    r.gyro = GyroReport{node.options().imu_channel, node.gyro_odometry().counters(), node.gyro_odometry().bias_radps()};
  }
  if (slam_options.mode == slam::SlamMode::kMappingOnly) {
    r.reference_poses = core.reference_counters();
    r.reference_channel = node.options().channels.reference;
  }
  r.scan_matching_enabled = slam_options.matching.enabled;
  if (const auto& backend = core.backend())
    r.loop_closure =
        LoopClosureReport{slam_options.loop.enabled, backend->counters(), core.final_optimization_ms() / 1e3};
  r.final_map_width = core.map().width();
  r.final_map_height = core.map().height();
  r.published = replay.published;
  if (core.has_map()) {
    r.map_schedule = MapScheduleReport{
        slam_options.map_period_s, slam_options.map_bytes_per_s,
        slam::map_interval_s(slam_options.map_period_s, slam_options.map_bytes_per_s, core.map().num_cells())};
  }
  r.ray_timing = {slam_options.ray_timing.mode, core.steady_scan_period_us(), core.median_scan_gap_us()};
  r.confidence = confidence;
  r.update_time_ms = replay.update_time_ms;
  r.log_problems = replay.problems;
  return r;
}

// The back end's optimised trajectory, each pose with the log timestamp of its online pose.
std::vector<LoggedPose> optimized_poses(const slam::SlamCore& core, const std::vector<LoggedPose>& online) {
  std::unordered_map<TimestampUs, TimestampUs> log_us_of;  // scan utime -> log timestamp
  for (const LoggedPose& p : online) log_us_of.emplace(p.utime, p.log_us);
  std::vector<LoggedPose> optimized;
  for (const StampedPose2& p : core.optimized_trajectory()) {
    const auto it = log_us_of.find(p.utime);
    if (it != log_us_of.end()) optimized.push_back({it->second, p.utime, p.pose});
  }
  return optimized;
}

// The trajectories to compare with the truth, by their names in the report.
struct Compared {
  const std::vector<LoggedPose>& online;
  const std::vector<LoggedPose>& optimized;
  const LogInventory& inventory;
};

// Ours (online and optimised), the retimed truth, the input's odometry and the input's pose
// channel against the truth, on every clock the truth can be put on (pose_log_rms.hpp), the
// same way for all.
AccuracyReport accuracy_of(const OfflineOptions& options, const SlamChannels& ch, const Compared& c,
                           const TruthReference& reference, bool at_rotation_centre,
                           evaluation::TrajectoryAlignment alignment) {
  CompareSettings settings;
  settings.alignment = alignment;
  settings.at_rotation_centre = at_rotation_centre;
  AccuracyReport a;
  a.truth = options.truth_channel;
  a.alignment = alignment_name(settings);
  // The retimed truth itself, as an estimate at our scan times: the floor of each clock.
  const std::vector<LoggedPose> perfect =
      retimed_truth_at(c.online, reference, at_rotation_centre, settings.max_truth_gap_s);
  for (PoseClock clock : evaluation::kPoseClocks) {
    if (!has_clock(reference, clock)) continue;
    settings.clock = clock;
    std::map<std::string, evaluation::TrajectoryErrors>& on_clock = a.errors[clock_name(clock)];
    on_clock["slam"] = pose_errors(c.online, reference, settings);
    if (!c.optimized.empty()) on_clock[kOptimizedName] = pose_errors(c.optimized, reference, settings);
    if (!perfect.empty()) on_clock[kRetimedTruthName] = pose_errors(perfect, reference, settings);
    if (c.inventory.odometry) on_clock[ch.odometry] = pose_errors(*c.inventory.odometry, reference, settings);
    if (c.inventory.input_pose) {
      on_clock[ch.pose_out + options.input_suffix] = pose_errors(*c.inventory.input_pose, reference, settings);
    }
  }
  return a;
}

// With a truth channel: every accuracy section of the report.
void add_truth_accuracy(OfflineReport& r, const OfflineOptions& options, const SlamNode& node,
                        const LogInventory& inventory, const Replay& replay,
                        const std::optional<ConfidenceTracker>& confidence) {
  const slam::SlamCore& core = node.core();
  const SlamChannels& ch = node.options().channels;
  const TruthReference reference =
      evaluation::prepare_truth(*inventory.truth, inventory.odometry, inventory.logged.lidar_offset_us);
  r.truth_reference = reference;
  const std::vector<LoggedPose> optimized = optimized_poses(core, replay.poses);
  const Compared compared{replay.poses, optimized, inventory};
  r.accuracy = accuracy_of(options, ch, compared, reference, false, options.truth_alignment);
  if (options.truth_map_agreement && core.has_map()) {
    r.truth_map = truth_map_agreement(options, node.options(), core, replay.poses, optimized, reference);
  }
  if (confidence) {
    if (const std::optional<ConfidenceEvent> first = confidence->first_confident()) {
      r.after_confident = accuracy_after(replay.poses, first->scan, reference, options.truth_alignment);
    }
  }
  // The same with the truth moved from its tracked point to the rotation centre, aligned at
  // the first pose, and aligned by the best fit (the frame of a prior map is not the truth's).
  if (reference.tracked_point) {
    using evaluation::TrajectoryAlignment;
    r.accuracy_at_rotation_centre =
        accuracy_of(options, ch, compared, reference, true, TrajectoryAlignment::kFirstPose);
    r.accuracy_at_rotation_centre_best_fit =
        accuracy_of(options, ch, compared, reference, true, TrajectoryAlignment::kBestFit);
    r.accuracy_at_rotation_centre->truth_tracked_point_m = *reference.tracked_point;
    r.accuracy_at_rotation_centre_best_fit->truth_tracked_point_m = *reference.tracked_point;
  }
}

// Where the run ended, and the final map against --compare-map.
void add_final_state(OfflineReport& r, const OfflineOptions& options, const slam::SlamCore& core,
                     const std::vector<LoggedPose>& poses) {
  if (!options.compare_map.empty() && core.has_map()) {
    r.compare_map =
        CompareMapReport{options.compare_map, evaluation::align_maps(core.map(), read_map_file(options.compare_map))};
  }
  if (poses.empty()) return;
  std::vector<StampedPose2> ours;
  for (const LoggedPose& p : poses) ours.push_back({p.utime, p.pose});
  r.drift_from_first_pose_m = evaluation::max_drift_m(ours);
  r.final_pose = poses.back().pose;
}

void write_report(const std::string& path, const OfflineReport& report) {
  std::ofstream out(path);
  out << to_json(report).dump(2) << "\n";
  if (!out) throw std::runtime_error(path + ": cannot write the report");
}

}  // namespace

void check_required_channels(const std::string& log_path, const LoggedPoses& inventory, slam::SlamMode mode,
                             const SlamChannels& channels) {
  auto require = [&](const std::string& channel, const std::string& why) {
    if (inventory.event_counts.count(channel)) return;
    std::string present;
    for (const auto& [name, count] : inventory.event_counts) present += (present.empty() ? "" : ", ") + name;
    throw InputError(log_path, 0,
                     "no messages on channel '" + channel + "': " + slam::mode_name(mode) + " needs " + why +
                         " (channels in the log: " + (present.empty() ? "none" : present) + ")");
  };
  require(channels.lidar, "lidar scans (lidar_t)");
  if (mode == slam::SlamMode::kMappingOnly) {
    require(channels.reference, "the poses to map from (pose_xyt_t); choose another with --pose-channel");
  } else {
    require(channels.odometry, "odometry (odometry_t) for the action model");
  }
}

OfflineResult run_offline(const OfflineOptions& options, const SlamNodeOptions& node_options,
                          const slam::SlamOptions& slam_options, std::optional<OccupancyGrid> prior_map) {
  const auto started = std::chrono::steady_clock::now();
  const LogInventory inventory = read_inventory(options, node_options.channels);
  check_required_channels(options.log_path, inventory.logged, slam_options.mode, node_options.channels);

  // The gyro only when the log has it (else odometry would wait for it before every scan).
  SlamNodeOptions node_opts = node_options;
  node_opts.use_gyro = node_options.use_gyro && inventory.logged.event_counts.count(node_options.imu_channel) > 0 &&
                       slam_options.mode != slam::SlamMode::kMappingOnly;
  SlamNode node(node_opts, slam_options, std::move(prior_map));
  if (inventory.logged.lidar_offset_us) node.set_lidar_clock_offset(*inventory.logged.lidar_offset_us);
  std::optional<ConfidenceTracker> confidence;  // localization only: confident / lost lines
  if (slam_options.mode == slam::SlamMode::kLocalizationOnly) confidence.emplace(slam_options.confidence);

  Replay replay = replay_log(options, node, confidence);
  write_outputs(options, slam_options, node.core(), replay.poses, inventory.truth);

  OfflineResult result;
  OfflineReport& r = result.report;
  r = run_report(options, node, slam_options, replay, confidence);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  r.lidar_clock_offset_us = inventory.logged.lidar_offset_us;
  if (inventory.truth && !replay.poses.empty()) add_truth_accuracy(r, options, node, inventory, replay, confidence);
  add_final_state(r, options, node.core(), replay.poses);
  if (!options.report.empty()) write_report(options.report, r);
  result.poses = std::move(replay.poses);
  result.confidence_events = std::move(replay.confidence_events);
  return result;
}

}  // namespace botlab
