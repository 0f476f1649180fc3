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
#include "botlab/common/statistics.hpp"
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

// A percentile of the update times (botlab/common/statistics.hpp); null without processed scans.
nlohmann::json update_time_percentile(const std::vector<double>& times_ms, double fraction) {
  const std::optional<double> p = percentile(times_ms, fraction);
  return p ? nlohmann::json(*p) : nlohmann::json(nullptr);
}

nlohmann::json ray_counts_json(const slam::ScanRayCounts& r) {
  return {{"used", r.used}, {"hits", r.hits}, {"non_finite", r.non_finite}, {"no_return", r.no_return},
          {"too_short", r.too_short}, {"beyond_max", r.beyond_max}};
}

nlohmann::json history_json(const slam::PoseHistoryCounters& c) {
  return {{"messages", c.added}, {"duplicates", c.duplicates}, {"out_of_order", c.out_of_order}, {"gaps", c.gaps}, {"jumps", c.jumps}};
}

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
    const std::optional<Pose2> align = evaluation::truth_alignment(on_log_clock(ours), on_log_clock(*truth),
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

// Our estimates from the `scan`-th (1-based) on against the truth, on every clock, with the
// truth as logged (an alignment fitted to these estimates would hide a wrong convergence), and
// the error of that first estimate.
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
  for (const StampedPose2& p : poses) out << p.utime << ',' << p.pose.x << ',' << p.pose.y << ',' << p.pose.theta << '\n';
  if (!out.flush()) throw std::runtime_error(path + ": write failed");
}

nlohmann::json accuracy_after(const std::vector<LoggedPose>& poses, uint64_t scan, const TruthReference& reference,
                              evaluation::TrajectoryAlignment alignment) {
  const std::vector<LoggedPose> after(poses.begin() + static_cast<std::ptrdiff_t>(std::min<uint64_t>(scan - 1, poses.size())),
                                      poses.end());
  CompareSettings settings;
  settings.alignment = alignment == evaluation::TrajectoryAlignment::kBestFit ? evaluation::TrajectoryAlignment::kNone : alignment;
  nlohmann::json a = {{"from_scan", scan}, {"alignment", alignment_name(settings)}};
  for (PoseClock clock : evaluation::kPoseClocks) {
    if (!has_clock(reference, clock) || after.empty()) continue;
    settings.clock = clock;
    const evaluation::TrajectoryErrors e = pose_errors(after, reference, settings);
    a[clock_name(clock)] = to_json(e);
    if (!e.residuals.empty()) {
      const evaluation::PoseResidual& f = e.residuals.front();
      a[clock_name(clock)]["first_distance_m"] = distance(f.estimate, f.truth);
      a[clock_name(clock)]["first_heading_rad"] = std::abs(angle_diff(f.estimate.theta, f.truth.theta));
    }
  }
  return a;
}

nlohmann::json agreement_json(const evaluation::MapAgreement& m) {
  return {{"agreement", m.agreement()},
          {"occupied_agreement", m.occupied_agreement()},
          {"known_in_both", m.known_in_both},
          {"occupied_in_both", m.occupied_in_both},
          {"free_in_both", m.free_in_both},
          {"occupied_in_slam_free_in_truth", m.a_occupied_b_free},
          {"free_in_slam_occupied_in_truth", m.a_free_b_occupied},
          {"known_only_in_slam", m.known_only_in_a},
          {"known_only_in_truth", m.known_only_in_b}};
}

// The final map against the map drawn from the truth (evaluation/truth_map.hpp): the truth at
// each processed scan's time on the lidar-offset clock (the scan's utime + the LIDAR clock
// offset), registered by the absolute trajectory error's best fit of the final trajectory (the
// back end's optimised poses when it holds them, which the map was redrawn from; else the
// online estimates); the log's LIDAR read a second time, so no scan is kept during the run.
nlohmann::json truth_map_agreement(const OfflineOptions& options, const SlamNodeOptions& node_options,
                                   const slam::SlamCore& core, const std::vector<LoggedPose>& poses,
                                   const std::vector<LoggedPose>& optimized, const TruthReference& reference) {
  const auto started = std::chrono::steady_clock::now();
  nlohmann::json j = {{"truth", options.truth_channel}, {"clock", clock_name(PoseClock::kLidarOffset)},
                      {"registration", std::string("best-fit of ") + (optimized.empty() ? "slam" : kOptimizedName)}};
  if (!has_clock(reference, PoseClock::kLidarOffset)) {
    j["not_computed"] = "the log has no LIDAR clock offset to put the scans on the truth's clock";
    return j;
  }
  CompareSettings settings;
  settings.clock = PoseClock::kLidarOffset;
  const evaluation::TrajectoryErrors errors = pose_errors(poses, reference, settings);
  const evaluation::AbsoluteTrajectoryError ate = evaluation::absolute_trajectory_error(
      optimized.empty() ? errors.residuals : pose_errors(optimized, reference, settings).residuals);
  if (!ate.enough_poses()) {
    j["not_computed"] = std::to_string(ate.poses) + " scans with a truth pose; the registration needs at least " +
                        std::to_string(evaluation::AbsoluteTrajectoryError::kMinPoses);
    return j;
  }
  std::unordered_map<TimestampUs, Pose2> truth_at_scan;  // by the scan's utime (robot clock)
  for (const evaluation::PoseResidual& p : errors.residuals) truth_at_scan.emplace(p.utime - *reference.lidar_offset_us, p.truth);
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
    if (!scan || slam::check_scan(*scan)) continue;
    truth_map.add_scan(*scan, truth->second);
    truth_at_scan.erase(truth);  // each scan once, as the core takes the first of a repeated utime
  }
  j.update(agreement_json(evaluation::agreement_with_truth_map(core.map(), truth_map)));
  const Pose2& t = ate.truth_to_estimate;
  j["scans_drawn"] = truth_map.scans();
  j["truth_to_estimate"] = {t.x, t.y, t.theta};
  j["time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return j;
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
  const SlamChannels& ch = node_options.channels;
  const std::string input_pose_channel = ch.pose_out + options.input_suffix;
  // First pass: what the log holds, the LIDAR clock offset, and the poses to compare with.
  const LoggedPoses inventory = read_logged_poses(options.log_path, {options.truth_channel, ch.odometry, ch.pose_out},
                                                  ch.lidar);
  check_required_channels(options.log_path, inventory, slam_options.mode, ch);

  // The gyro only when the log has it (else odometry would wait for it before every scan).
  SlamNodeOptions node_opts = node_options;
  node_opts.use_gyro = node_options.use_gyro && inventory.event_counts.count(node_options.imu_channel) > 0 &&
                       slam_options.mode != slam::SlamMode::kMappingOnly;
  SlamNode node(node_opts, slam_options, std::move(prior_map));
  if (inventory.lidar_offset_us) node.set_lidar_clock_offset(*inventory.lidar_offset_us);
  std::unique_ptr<LogWriter> writer;
  if (!options.out_log.empty()) writer = std::make_unique<LogWriter>(options.out_log);

  std::optional<ConfidenceTracker> confidence;  // localization only: confident / lost lines
  if (slam_options.mode == slam::SlamMode::kLocalizationOnly) confidence.emplace(slam_options.confidence);

  OfflineResult result;
  struct Published {
    uint64_t messages = 0;
    uint64_t bytes = 0;
  };
  std::map<std::string, Published> published;  // by channel
  int progress_step = 0;
  LogRunHooks hooks;
  hooks.outputs = [&](TimestampUs timestamp_us, const std::vector<NodeMessage>& messages) {
    for (const NodeMessage& m : messages) {
      if (writer) writer->write(timestamp_us, m.channel, m.data);
      Published& p = published[m.channel];
      ++p.messages;
      p.bytes += m.data.size();
    }
    for (const slam::ScanOutcome& o : node.last_outcomes()) {
      result.poses.push_back({timestamp_us, o.utime, o.pose});
      result.update_time_ms.push_back(o.update_time_ms);
    }
    if (confidence) {
      const std::size_t before = confidence->events().size();
      if (options.progress && std::any_of(node.last_outcomes().begin(), node.last_outcomes().end(), [](const auto& o) {
            return o.confidence && (o.confidence->became_confident || o.confidence->lost_confidence);
          })) {
        std::cerr << "\n";  // off the progress line
      }
      confidence->observe(node.last_outcomes(), &std::cout);
      for (std::size_t i = before; i < confidence->events().size(); ++i) result.confidence_events.push_back(confidence->events()[i]);
    }
  };
  hooks.problem = [&](const LogProblem& problem) {
    std::cerr << "\nslam: warning: " << options.log_path << ": " << describe(problem) << " (continuing)\n";
  };
  hooks.event = [&](const LogEvent& event) {
    if (!writer) return;
    const bool clashes = event.channel == ch.pose_out || event.channel == ch.map_out || event.channel == ch.particles_out;
    writer->write(event.timestamp_us, clashes ? event.channel + options.input_suffix : event.channel, event.data);
  };
  hooks.progress = [&](uint64_t consumed, uint64_t size) {
    if (!options.progress || size == 0) return;
    const int step = static_cast<int>(20 * consumed / size);
    if (step > progress_step) {
      progress_step = step;
      std::cerr << "\rslam: " << 5 * step << "% of " << options.log_path << ", "
                << node.core().counters().scans_processed << " scans" << std::flush;
    }
  };
  const LogRunResult run = run_log(options.log_path, node, hooks);
  if (writer) writer->flush();
  if (options.progress) std::cerr << "\n";

  const slam::SlamCore& core = node.core();
  if (!options.map_out.empty() && core.has_map()) write_map_file(core.map(), options.map_out);
  if (!options.trajectory_out.empty()) write_trajectory(options.trajectory_out, core, result.poses);
  const auto truth = inventory.channels.find(options.truth_channel);
  const std::vector<LoggedPose>* truth_poses = truth != inventory.channels.end() ? &truth->second : nullptr;
  if (!options.png.empty()) {
    const slam::MapGeometry& g = slam_options.map;
    const OccupancyGrid blank(g.width_cells, g.height_cells, g.meters_per_cell, g.origin);
    write_picture(options, core.has_map() ? core.map() : blank, result.poses, truth_poses);
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  // The report.
  const slam::SlamCounters& c = core.counters();
  const SlamNodeCounters& n = node.counters();
  nlohmann::json& r = result.report;
  r["log"] = options.log_path;
  r["mode"] = slam::mode_name(slam_options.mode);
  r["seed"] = slam_options.seed;
  r["num_particles"] = slam_options.filter.num_particles;
  r["scans"] = {{"received", c.scans_received + n.lidar_inconsistent + n.lidar_undecodable},
                {"processed", c.scans_processed},
                {"undecodable", n.lidar_undecodable},
                {"inconsistent", n.lidar_inconsistent + c.scans_inconsistent},
                {"unpaired", c.scans_unpaired},
                {"out_of_order", c.scans_out_of_order}};
  r["rays"] = ray_counts_json(c.rays);
  r["odometry"] = history_json(core.odometry_counters());
  r["odometry"]["undecodable"] = n.odometry_undecodable;
  if (node_opts.use_gyro) {
    const slam::GyroOdometryCounters& g = node.gyro_odometry().counters();
    r["odometry"]["gyro"] = {{"channel", node_opts.imu_channel}, {"samples", g.gyro_samples},
                             {"undecodable", n.imu_undecodable}, {"intervals_gyro", g.intervals_gyro},
                             {"intervals_odometry", g.intervals_odometry}, {"intervals_no_gyro", g.intervals_no_gyro},
                             {"bias_radps", node.gyro_odometry().bias_radps()}};
  }
  if (slam_options.mode == slam::SlamMode::kMappingOnly) {
    r["reference_poses"] = history_json(core.reference_counters());
    r["reference_poses"]["channel"] = ch.reference;
    r["reference_poses"]["undecodable"] = n.reference_undecodable;
  }
  r["filter"] = {{"updates", c.filter_updates}, {"resamples", c.resamples}, {"injected", c.injected_particles},
                 {"degenerate", c.degenerate_updates}, {"field_rebuilds", c.field_rebuilds},
                 {"field_tile_updates", c.field_tile_updates}};
  r["scan_matching"] = {{"enabled", slam_options.matching.enabled}, {"engaged_from_scan", c.sparse_from_scan},
                        {"matched", c.scan_matches},
                        {"used", c.scan_matches_used}, {"degenerate", c.scan_matches_degenerate},
                        {"rejected_outliers", c.scan_matches_rejected}};
  if (const auto& backend = core.backend()) {
    const slam::LoopClosureCounters& l = backend->counters();
    r["loop_closure"] = {{"enabled", slam_options.loop.enabled}, {"nodes", l.nodes}, {"searches", l.searches},
                         {"candidates_tried", l.candidates_tried}, {"closures", l.closures},
                         {"optimizations", l.optimizations}, {"map_redraws", c.map_redraws},
                         {"submaps_drawn", l.submaps_drawn}, {"submaps_reused", l.submaps_reused}};
  }
  r["map_growth"] = {{"growths", c.map_growths}, {"scans_beyond_map", c.scans_beyond_map},
                     {"final_cells", {core.map().width(), core.map().height()}}};
  r["published"] = nlohmann::json::object();  // what the node published (the output log's additions)
  for (const auto& [channel, p] : published) r["published"][channel] = {{"messages", p.messages}, {"bytes", p.bytes}};
  if (core.has_map()) {
    r["map_schedule"] = {{"map_period_s", slam_options.map_period_s},
                         {"map_bytes_per_s", slam_options.map_bytes_per_s},
                         {"final_map_interval_s", slam::map_interval_s(slam_options.map_period_s, slam_options.map_bytes_per_s,
                                                                      core.map().num_cells())}};
  }
  {
    const auto steady = core.steady_scan_period_us();
    r["ray_timing"] = {{"mode", slam::ray_timing_mode_name(slam_options.ray_timing.mode)},
                       {"steady_scan_period_s", steady ? nlohmann::json(us_to_seconds(*steady)) : nlohmann::json(nullptr)},
                       {"median_scan_gap_s", us_to_seconds(core.median_scan_gap_us())},
                       {"scans_logged", c.ray_timing[0]},
                       {"scans_spread", c.ray_timing[1]},
                       {"scans_logged_irregular", c.ray_timing[2]},
                       {"scans_logged_partial_turn", c.ray_timing[3]},
                       {"why", steady ? "scans arrive at a steady sweep rate: logged ray times kept where they span the sweep "
                                        "or the scan is not a full turn, otherwise spread over the sweep"
                                      : "scans arrive irregularly or more than 1 s apart (no sweep period): logged ray times kept"}};
  }
  if (confidence) r["localization_confidence"] = confidence->to_json();
  if (c.residual_rays > 0) {
    r["scan_to_map_residual"] = {{"rays", c.residual_rays},
                                 {"rms_m", std::sqrt(c.residual_sum_sq_m2 / static_cast<double>(c.residual_rays))}};
  }
  r["update_time_ms"] = {{"p50", update_time_percentile(result.update_time_ms, 0.5)},
                         {"p90", update_time_percentile(result.update_time_ms, 0.9)},
                         {"p99", update_time_percentile(result.update_time_ms, 0.99)},
                         {"max", update_time_percentile(result.update_time_ms, 1.0)}};
  r["wall_time_s"] = result.wall_time_s;
  r["log_problems"] = nlohmann::json::array();
  for (const LogProblem& p : run.problems) r["log_problems"].push_back(describe(p));
  if (inventory.lidar_offset_us) r["lidar_clock_offset_s"] = us_to_seconds(*inventory.lidar_offset_us);
  if (truth_poses && !result.poses.empty()) {
    // Ours, the input's odometry and the input's SLAM_POSE against the truth, on every clock
    // the truth can be put on (pose_log_rms.hpp), the same way for all three.
    const auto odometry = inventory.channels.find(ch.odometry);
    const TruthReference reference =
        evaluation::prepare_truth(*truth_poses, odometry != inventory.channels.end() ? &odometry->second : nullptr,
                      inventory.lidar_offset_us);
    r["truth_reference"] = to_json(reference);
    std::vector<LoggedPose> optimized;
    {
      std::unordered_map<TimestampUs, TimestampUs> log_us_of;  // scan utime -> log timestamp
      for (const LoggedPose& p : result.poses) log_us_of.emplace(p.utime, p.log_us);
      for (const StampedPose2& p : core.optimized_trajectory()) {
        const auto it = log_us_of.find(p.utime);
        if (it != log_us_of.end()) optimized.push_back({it->second, p.utime, p.pose});
      }
    }
    auto accuracy = [&](bool at_rotation_centre, evaluation::TrajectoryAlignment alignment) {
      CompareSettings settings;
      settings.alignment = alignment;
      settings.at_rotation_centre = at_rotation_centre;
      nlohmann::json a = {{"truth", options.truth_channel}, {"alignment", alignment_name(settings)}};
      // The retimed truth itself, as an estimate at our scan times: the floor of each clock.
      const std::vector<LoggedPose> perfect =
          retimed_truth_at(result.poses, reference, at_rotation_centre, settings.max_truth_gap_s);
      for (PoseClock clock : evaluation::kPoseClocks) {
        if (!has_clock(reference, clock)) continue;
        settings.clock = clock;
        nlohmann::json& on_clock = a[clock_name(clock)];
        on_clock["slam"] = to_json(pose_errors(result.poses, reference, settings));
        if (!optimized.empty()) on_clock[kOptimizedName] = to_json(pose_errors(optimized, reference, settings));
        if (!perfect.empty()) on_clock[kRetimedTruthName] = to_json(pose_errors(perfect, reference, settings));
        if (odometry != inventory.channels.end()) on_clock[ch.odometry] = to_json(pose_errors(odometry->second, reference, settings));
        if (inventory.channels.count(ch.pose_out)) {
          on_clock[input_pose_channel] = to_json(pose_errors(inventory.channels.at(ch.pose_out), reference, settings));
        }
      }
      return a;
    };
    r["accuracy"] = accuracy(false, options.truth_alignment);
    if (options.truth_map_agreement && core.has_map()) {
      r["accuracy"]["map_agreement_with_truth_map"] = truth_map_agreement(options, node_opts, core, result.poses, optimized, reference);
    }
    if (confidence) {
      if (const std::optional<ConfidenceEvent> first = confidence->first_confident()) {
        r["localization_confidence"]["accuracy_after_confident"] =
            accuracy_after(result.poses, first->scan, reference, options.truth_alignment);
      }
    }
    // The same with the truth moved from its tracked point to the rotation centre, aligned at
    // the first pose, and aligned by the best fit (the frame of a prior map is not the truth's).
    if (reference.tracked_point) {
      for (const auto& [key, alignment] : {std::pair{"accuracy_truth_at_rotation_centre", evaluation::TrajectoryAlignment::kFirstPose},
                                           std::pair{"accuracy_truth_at_rotation_centre_best_fit", evaluation::TrajectoryAlignment::kBestFit}}) {
        r[key] = accuracy(true, alignment);
        r[key]["truth_tracked_point_m"] = {reference.tracked_point->x, reference.tracked_point->y};
      }
    }
  }
  if (!options.compare_map.empty() && core.has_map()) {
    const evaluation::AlignedAgreement m = evaluation::align_maps(core.map(), read_map_file(options.compare_map));
    const Pose2& t = m.a_to_b;
    r["map_agreement"] = {{"map", options.compare_map},
                          {"agreement", m.unaligned.agreement()},
                          {"known_in_both", m.unaligned.known_in_both},
                          {"aligned_agreement", m.agreement.agreement()},
                          {"alignment", {t.x, t.y, t.theta}}};
  }
  if (!result.poses.empty()) {
    std::vector<StampedPose2> ours;
    for (const LoggedPose& p : result.poses) ours.push_back({p.utime, p.pose});
    r["drift_from_first_pose_m"] = evaluation::max_drift_m(ours);
    const Pose2& f = result.poses.back().pose;
    r["final_pose"] = {f.x, f.y, f.theta};
  }
  if (!options.report.empty()) {
    std::ofstream out(options.report);
    out << r.dump(2) << "\n";
    if (!out) throw std::runtime_error(options.report + ": cannot write the report");
  }
  return result;
}

}  // namespace botlab
