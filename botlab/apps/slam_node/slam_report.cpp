#include "botlab/apps/slam_node/slam_report.hpp"

#include <cmath>

#include "botlab/apps/slam_node/pose_log_rms.hpp"
#include "botlab/common/statistics.hpp"

namespace botlab {

namespace {

// A percentile of the update times (botlab/common/statistics.hpp); null without processed scans.
nlohmann::json update_time_percentile(const std::vector<double>& times_ms, double fraction) {
  const std::optional<double> p = percentile(times_ms, fraction);
  return p ? nlohmann::json(*p) : nlohmann::json(nullptr);
}

nlohmann::json ray_counts_json(const slam::ScanRayCounts& r) {
  return {{"used", r.used},           {"hits", r.hits},           {"non_finite", r.non_finite},
          {"no_return", r.no_return}, {"too_short", r.too_short}, {"beyond_max", r.beyond_max}};
}

nlohmann::json history_json(const slam::PoseHistoryCounters& c) {
  return {{"messages", c.added},
          {"duplicates", c.duplicates},
          {"out_of_order", c.out_of_order},
          {"gaps", c.gaps},
          {"jumps", c.jumps}};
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

nlohmann::json accuracy_json(const AccuracyReport& a) {
  nlohmann::json j = {{"truth", a.truth}, {"alignment", a.alignment}};
  for (const auto& [clock, trajectories] : a.errors) {
    nlohmann::json& on_clock = j[clock];
    for (const auto& [name, errors] : trajectories) on_clock[name] = to_json(errors);
  }
  if (a.truth_tracked_point_m) j["truth_tracked_point_m"] = {a.truth_tracked_point_m->x, a.truth_tracked_point_m->y};
  return j;
}

nlohmann::json truth_map_json(const TruthMapReport& t) {
  nlohmann::json j = {{"truth", t.truth}, {"clock", t.clock}, {"registration", t.registration}};
  if (t.not_computed) {
    j["not_computed"] = *t.not_computed;
    return j;
  }
  j.update(agreement_json(t.agreement));
  j["scans_drawn"] = t.scans_drawn;
  j["truth_to_estimate"] = {t.truth_to_estimate.x, t.truth_to_estimate.y, t.truth_to_estimate.theta};
  j["time_s"] = t.time_s;
  return j;
}

// The errors on each clock, with the distance and heading error of the first estimate.
nlohmann::json after_confident_json(const AfterConfidentReport& a) {
  nlohmann::json j = {{"from_scan", a.from_scan}, {"alignment", a.alignment}};
  for (const auto& [clock, e] : a.errors) {
    j[clock] = to_json(e);
    if (!e.residuals.empty()) {
      const evaluation::PoseResidual& f = e.residuals.front();
      j[clock]["first_distance_m"] = distance(f.estimate, f.truth);
      j[clock]["first_heading_rad"] = std::abs(angle_diff(f.estimate.theta, f.truth.theta));
    }
  }
  return j;
}

// Why kAuto chose what it did (the other modes are the user's choice).
std::string ray_timing_why(const RayTimingReport& t) {
  if (t.mode != slam::RayTimingOptions::Mode::kAuto) return "chosen on the command line";
  return std::string(t.steady_scan_period_us
                         ? "scans arrive at a steady sweep rate: logged ray times kept where they span the sweep "
                           "or the scan is not a full turn, otherwise spread over the sweep"
                         : "scans arrive irregularly or more than 1 s apart (no sweep period): logged ray times kept") +
         "; the first scans, before the arrival rate is known, keep their logged times (no scan waits for the "
         "decision)";
}

nlohmann::json ray_timing_json(const RayTimingReport& t, const slam::SlamCounters& c) {
  const auto& steady = t.steady_scan_period_us;
  return {{"mode", slam::ray_timing_mode_name(t.mode)},
          {"steady_scan_period_s", steady ? nlohmann::json(us_to_seconds(*steady)) : nlohmann::json(nullptr)},
          {"median_scan_gap_s", us_to_seconds(t.median_scan_gap_us)},
          {"scans_logged", c.ray_timing[0]},
          {"scans_spread", c.ray_timing[1]},
          {"scans_logged_irregular", c.ray_timing[2]},
          {"scans_logged_partial_turn", c.ray_timing[3]},
          {"scans_logged_rate_unknown", c.ray_timing[4]},
          {"why", ray_timing_why(t)}};
}

// What was read, processed and published, and what each part of SLAM did.
void add_counts(nlohmann::json& r, const OfflineReport& report) {
  const slam::SlamCounters& c = report.core;
  const SlamNodeCounters& n = report.node;
  r["scans"] = {{"received", c.scans_received + n.lidar_inconsistent + n.lidar_undecodable},
                {"processed", c.scans_processed},
                {"undecodable", n.lidar_undecodable},
                {"inconsistent", n.lidar_inconsistent + c.scans_inconsistent},
                {"unpaired", c.scans_unpaired},
                {"out_of_order", c.scans_out_of_order}};
  r["rays"] = ray_counts_json(c.rays);
  r["odometry"] = history_json(report.odometry);
  r["odometry"]["undecodable"] = n.odometry_undecodable;
  if (const auto& g = report.gyro) {
    r["odometry"]["gyro"] = {{"channel", g->channel},
                             {"samples", g->counters.gyro_samples},
                             {"undecodable", n.imu_undecodable},
                             {"intervals_gyro", g->counters.intervals_gyro},
                             {"intervals_odometry", g->counters.intervals_odometry},
                             {"intervals_no_gyro", g->counters.intervals_no_gyro},
                             {"intervals_gyro_gap", g->counters.intervals_gyro_gap},
                             {"bias_radps", g->bias_radps}};
  }
  if (report.reference_poses) {
    r["reference_poses"] = history_json(*report.reference_poses);
    r["reference_poses"]["channel"] = report.reference_channel;
    r["reference_poses"]["undecodable"] = n.reference_undecodable;
  }
  r["filter"] = {{"updates", c.filter_updates},        {"resamples", c.resamples},
                 {"injected", c.injected_particles},   {"degenerate", c.degenerate_updates},
                 {"field_rebuilds", c.field_rebuilds}, {"field_tile_updates", c.field_tile_updates}};
  r["scan_matching"] = {{"enabled", report.scan_matching_enabled},
                        {"engaged_from_scan", c.sparse_from_scan},
                        {"matched", c.scan_matches},
                        {"used", c.scan_matches_used},
                        {"degenerate", c.scan_matches_degenerate},
                        {"rejected_outliers", c.scan_matches_rejected}};
  if (const auto& loop = report.loop_closure) {
    const slam::LoopClosureCounters& l = loop->counters;
    r["loop_closure"] = {{"enabled", loop->enabled},
                         {"nodes", l.nodes},
                         {"searches", l.searches},
                         {"candidates_tried", l.candidates_tried},
                         {"closures", l.closures},
                         {"optimizations", l.optimizations},
                         {"map_redraws", c.map_redraws},
                         {"submaps_drawn", l.submaps_drawn},
                         {"submaps_reused", l.submaps_reused},
                         {"local_matches", l.local_matches},
                         {"local_constraints", l.local_constraints},
                         {"final_matches", l.final_matches},
                         {"final_closures", l.final_closures},
                         {"front_end_jumps", l.front_end_jumps},
                         {"final_optimization_s", loop->final_optimization_s}};
  }
  r["map_growth"] = {{"growths", c.map_growths},
                     {"scans_beyond_map", c.scans_beyond_map},
                     {"final_cells", {report.final_map_width, report.final_map_height}}};
  r["published"] = nlohmann::json::object();  // what the node published (the output log's additions)
  for (const auto& [channel, p] : report.published)
    r["published"][channel] = {{"messages", p.messages}, {"bytes", p.bytes}};
  if (const auto& s = report.map_schedule) {
    r["map_schedule"] = {{"map_period_s", s->map_period_s},
                         {"map_bytes_per_s", s->map_bytes_per_s},
                         {"final_map_interval_s", s->final_map_interval_s}};
  }
  r["ray_timing"] = ray_timing_json(report.ray_timing, c);
  if (c.residual_rays > 0) {
    r["scan_to_map_residual"] = {{"rays", c.residual_rays},
                                 {"rms_m", std::sqrt(c.residual_sum_sq_m2 / static_cast<double>(c.residual_rays))}};
  }
}

// Against the truth and the --compare-map, and where the run ended.
void add_accuracy(nlohmann::json& r, const OfflineReport& report) {
  if (report.truth_reference) r["truth_reference"] = to_json(*report.truth_reference);
  if (report.accuracy) r["accuracy"] = accuracy_json(*report.accuracy);
  if (report.truth_map) r["accuracy"]["map_agreement_with_truth_map"] = truth_map_json(*report.truth_map);
  if (report.after_confident)
    r["localization_confidence"]["accuracy_after_confident"] = after_confident_json(*report.after_confident);
  if (report.accuracy_at_rotation_centre)
    r["accuracy_truth_at_rotation_centre"] = accuracy_json(*report.accuracy_at_rotation_centre);
  if (report.accuracy_at_rotation_centre_best_fit) {
    r["accuracy_truth_at_rotation_centre_best_fit"] = accuracy_json(*report.accuracy_at_rotation_centre_best_fit);
  }
  if (const auto& m = report.compare_map) {
    const Pose2& t = m->agreement.a_to_b;
    r["map_agreement"] = {{"map", m->map},
                          {"agreement", m->agreement.unaligned.agreement()},
                          {"known_in_both", m->agreement.unaligned.known_in_both},
                          {"aligned_agreement", m->agreement.agreement.agreement()},
                          {"alignment", {t.x, t.y, t.theta}}};
  }
  if (report.drift_from_first_pose_m) r["drift_from_first_pose_m"] = *report.drift_from_first_pose_m;
  if (const auto& f = report.final_pose) r["final_pose"] = {f->x, f->y, f->theta};
}

}  // namespace

nlohmann::json to_json(const OfflineReport& report) {
  nlohmann::json r;
  r["log"] = report.log;
  r["mode"] = slam::mode_name(report.mode);
  r["seed"] = report.seed;
  r["num_particles"] = report.num_particles;
  add_counts(r, report);
  if (report.confidence) r["localization_confidence"] = report.confidence->to_json();
  const std::vector<double>& t = report.update_time_ms;
  r["update_time_ms"] = {{"p50", update_time_percentile(t, 0.5)},
                         {"p90", update_time_percentile(t, 0.9)},
                         {"p99", update_time_percentile(t, 0.99)},
                         {"max", update_time_percentile(t, 1.0)}};
  r["wall_time_s"] = report.wall_time_s;
  r["log_problems"] = nlohmann::json::array();
  for (const LogProblem& p : report.log_problems) r["log_problems"].push_back(describe(p));
  if (report.lidar_clock_offset_us) r["lidar_clock_offset_s"] = us_to_seconds(*report.lidar_clock_offset_us);
  add_accuracy(r, report);
  return r;
}

}  // namespace botlab
