#pragma once
// The pose-graph back end of full SLAM: it keeps every processed scan attached to a node of a
// pose graph (pose_graph.hpp), finds loop closures by matching the newest node's scan against
// the map drawn from an old stretch of the trajectory, optimises the graph when one is found and
// redraws the map from the optimised nodes. The particle filter stays the front end (it gives
// each scan's pose); the back end only corrects the frame it drifted in.
//
// Nodes: a scan becomes a node when the robot has moved node_distance_m or turned
// node_angle_rad since the last node; other scans ride on the last node (their pose relative to
// it is kept, so the redrawn map has every scan). Consecutive nodes are joined by the motion
// between their front-end poses, with the scan match's covariance (or a motion-proportional one
// when there was no usable match); a step the front end took far from the odometry's (it snapped
// onto an old stretch of the map) takes the odometry's translation instead
// (front_end_jump_mahalanobis2).
// Loop closure (after each new node, every search_every_m of travel): candidates are older nodes
// at least min_loop_path_m back along the path and within search_radius_m of the newest node's
// pose; for the nearest few, the scans of the nodes within submap_path_m of the candidate along
// the path (and, with submap_excludes_recent_path, at least min_loop_path_m behind the newest
// node) are drawn into a local map (OccupancyMapper, the front end's rules), and the newest
// scan is matched in it (scan_matcher.hpp: correlative search over a window of +-window_xy_m,
// +-window_theta_rad, then refinement). A match is a closure only when it fits well
// (inlier fraction, RMS distance), is not degenerate, and its covariance is small; it becomes an
// edge with a robust loss and the match's covariance times closure_covariance_inflation. This is
// the scan-to-local-map closure of Karto / slam_toolbox and of Hess et al. 2016 (matching against
// old submaps), with Olson's correlative search.
// Submaps: the local maps are drawn around fixed centres along the path (every
// submap_stride_m; a candidate takes the nearest centre's), in the frame of the node nearest the
// centre (the anchor), and kept with their likelihood fields (least recently used first out,
// within max_submap_cache_mb) for as long as the optimisation leaves the shape of their stretch
// of path unchanged: a robot that returns to a place tries the same submaps again and again.
// The closure edge then joins the anchor to the newest node.
#include <cstddef>
#include <optional>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/slam/local_constraints.hpp"
#include "botlab/slam/occupancy_mapper.hpp"
#include "botlab/slam/parallel_loop.hpp"
#include "botlab/slam/pose_graph.hpp"
#include "botlab/slam/scan_matcher.hpp"
#include "botlab/slam/scan_projection.hpp"
#include "botlab/slam/sensor_model.hpp"

namespace botlab::slam {

// The final optimisation at the end of the input (LoopClosingBackend::finish): where the online
// search matched only the newest node every search_every_m against the nearest old stretches,
// the final one matches every node (every node_spacing_m of path) against the closure submaps (drawn from the optimised graph)
// of the stretches of path that pass near it, before or after, in a small window around the
// graph's pose, and optimises with those closures; repeated `passes` times, each pass drawing its
// submaps from the previous pass's graph and replacing the previous pass's edges. This is the
// batch step a full SLAM system ends with (Cartographer's final optimisation, Hess et al. 2016,
// section V; the scan-to-map constraints of every node of Konolige et al. 2010's SPA graphs).
struct FinalOptimizationOptions {
  // 0: off (the graph stays as the last online closure left it). One pass: a second one, from the
  // first one's graph, gave the same accuracy on every shared log (aces seeds 1-8, csail 1-4,
  // freiburg-079 seed 1, slam README) for 40 % more of the final optimisation's time.
  int passes = 1;
  double search_radius_m = 3.0;          // stretches with a node within this distance of the node
  double min_path_gap_m = 4.0;           // between the node and the nearest end of a submap's stretch
  std::size_t max_submaps_per_node = 3;  // the nearest stretches are tried
  // Nodes matched at least this far apart along the path: where nodes come dense (freiburg-079,
  // 0.3 m) every second is enough (ATE unchanged at half the time); sparse logs match every node.
  double node_spacing_m = 0.6;
  // Correlative window around the graph's pose [m, rad]: after the online closures the graph is
  // consistent to a few centimetres (+-0.3 m / +-0.1 rad measured no better and cost 4x the time).
  double window_xy_m = 0.2;
  double window_theta_rad = 0.07;
  // The closures' covariance, the closure matcher's, is inflated this much more: a node has
  // edges to several submaps whose errors are correlated (drawn from the same graph).
  double covariance_inflation = 1000.0;
  // The node's scan is matched with the endpoints within this many cells of the submap's observed
  // cells at the guess (endpoints_on_observed_cells; -1: all, as the online closures): a submap
  // covers only part of what the scan sees, and the small window keeps the rule safe.
  int observed_radius_cells = 1;

  void check() const;  // throws std::invalid_argument naming the field
};

struct FinalOptimizationResult {
  std::size_t matches = 0;        // node-to-submap matches tried, all passes
  std::size_t closures = 0;       // edges of the last pass
  double max_node_shift_m = 0.0;  // the largest move of any node over all passes
};

struct LoopClosureOptions {
  bool enabled = true;
  double node_distance_m = 0.3;
  double node_angle_rad = 0.25;
  double search_every_m = 1.0;
  double min_loop_path_m = 10.0;   // a closure spans at least this much of the path
  double search_radius_m = 4.0;    // candidates within this distance of the newest node
  std::size_t max_candidates = 3;  // the nearest ones are tried
  double submap_path_m = 6.0;      // the local map: nodes within this path length of its centre
  double submap_stride_m = 3.0;    // local map centres lie this far apart along the path
  // A cached local map is redrawn when the optimisation moved one of its nodes, relative to its
  // anchor, by more than this [m] (a turn counted as the move of a point 10 m away).
  double submap_max_change_m = 0.01;
  double max_submap_cache_mb = 256.0;    // cached local maps and their fields, at most
  double submap_meters_per_cell = 0.05;  // the local maps' resolution
  double window_xy_m = 1.5;
  double window_theta_rad = 0.3;
  double min_inlier_fraction = 0.7;
  double max_rms_distance_m = 0.08;
  double max_xy_std_m = 0.05;  // of the closure's covariance
  // An online closure's edge takes the closure matcher's covariance times this. The matcher's own
  // 10x (neighbouring rays are correlated) leaves a closure 15 times stiffer than the sequential
  // edges (the front end's match at 150x), so the graph bends its recent, well-measured shape
  // to a single closure's error. Measured (slam README, "Session 12"), ATE means aces seeds 1-8 /
  // csail 1-4: 1x 0.101 / 0.106 m, 10x 0.096 / 0.108, 30x 0.096 / 0.098, 100x 0.098 / 0.104; on
  // more seeds (aces 1-12 / csail 1-8), 1x 0.113 / 0.104 m and 30x 0.109 / 0.109 m, RPE better on
  // both logs at 30x.
  double closure_covariance_inflation = 30.0;
  // The newest scan is matched with the endpoints within this many cells of the local map's
  // observed cells at the guess pose (scan_matcher.hpp endpoints_on_observed_cells; -1: all).
  // Off by default: with 2 the closures' fits are honest (RMS 2-7 cm where they were 10-30 cm)
  // and three times as many are accepted, but measured on the aces import (seeds 1-3) the
  // optimised trajectory's ATE was 0.21 / 0.52 / 0.21 m against 0.16 / 0.20 / 0.18 m without it,
  // on csail 0.18 against 0.21 m, at twice the time.
  int observed_radius_cells = -1;
  // The map is redrawn after a closure only when the optimisation moved some node by at least
  // this much [m]: smaller corrections leave the map within a cell of the graph, and a redraw
  // costs the whole trajectory's scans.
  double redraw_min_shift_m = 0.05;
  // A closure's local map holds only nodes at least min_loop_path_m of path behind the newest
  // node (closure_submap_nodes), never the newest node's own recent path. Off by default: with
  // the recent path in the local map, a "closure" also finds the front end's own pose again and
  // acts as a stiff edge over the last metres (a closure that confirms the drift: on the aces
  // import with min_loop_path_m 5 such edges were 0.2 m / 2 deg off the truth), yet measured
  // with the default 10 m (seed 1, optimised, scan time) it changed aces not at all, csail seeds
  // 1-4 from a mean ATE 0.156 to 0.151 m, and freiburg-079 from 0.064 to 0.285 m (agreement
  // 0.950 -> 0.926): those edges hold freiburg's dense graph together.
  bool submap_excludes_recent_path = false;
  // The closures' local maps are drawn from the nodes' own scans only, not from the scans
  // between nodes (which still go into the redrawn map): where scans come denser than nodes, a
  // local map costs a fraction (botlab/slam/README.md, "Speed (session 9)").
  bool local_maps_node_scans_only = true;
  // Sequential edges without a usable match: standard deviations per metre and radian of motion.
  double motion_xy_std_per_m = 0.05;
  double motion_theta_std_per_m = 0.05;
  double motion_theta_std_per_rad = 0.05;
  // A front-end step whose translation differs from the odometry's by more than this squared
  // Mahalanobis distance under the motion covariance above (chi-square, 2 dof: 9.21 = 99 %) is
  // the front end snapping onto a stretch of map drawn long before (a loop it closed by itself,
  // in one step), not motion. Its sequential edge takes the odometry's translation (and the
  // front end's heading) with the motion covariance, so that the loop's error is weighed by the
  // closures and spread over the loop by the optimiser instead of being written into one edge as
  // motion the robot never made. 0: off (every edge from the front end). Measured (slam README,
  // "Session 13"): aces seeds 1-12 ATE 0.109 -> 0.103 m, csail 1-8 0.109 -> 0.103 m.
  double front_end_jump_mahalanobis2 = 9.21;
  PoseGraphOptions graph;
  // Intra-submap edges from each node to the anchors of the submaps of its recent path
  // (local_constraints.hpp): the graph's local stiffness.
  LocalConstraintOptions local;
  FinalOptimizationOptions final_optimization;
  ScanMatcherOptions matcher;  // for closures (its window limits are raised to the window above)

  void check() const;  // throws std::invalid_argument naming the field
};

struct LoopClosureCounters {
  std::size_t nodes = 0;
  std::size_t searches = 0;
  std::size_t candidates_tried = 0;
  std::size_t closures = 0;
  std::size_t optimizations = 0;
  std::size_t map_redraws = 0;
  std::size_t submaps_drawn = 0;      // local maps drawn (a cache miss, or a stale one redrawn)
  std::size_t submaps_reused = 0;     // candidates matched in a cached local map
  std::size_t local_matches = 0;      // nodes matched in their recent path's submaps
  std::size_t local_constraints = 0;  // intra-submap edges added (local_constraints.hpp)
  std::size_t final_matches = 0;      // the final optimisation's node-to-submap matches
  std::size_t final_closures = 0;     // and its closure edges (last pass)
  std::size_t front_end_jumps = 0;    // sequential edges given the odometry's translation instead
};

// The nodes of a closure's local map: those within submap_path_m of path of the centre
// (centre_index + 0.5) * submap_stride_m and at most max_path_m along the path (the newest node's
// path minus min_loop_path_m), and the anchor, the one nearest the centre. `path_m` holds each
// node's path length from the first (non-decreasing). Empty when no node qualifies.
struct SubmapNodes {
  std::size_t first = 0;
  std::size_t last = 0;
  std::size_t anchor = 0;
  bool empty = true;
};
SubmapNodes closure_submap_nodes(const std::vector<double>& path_m, std::size_t centre_index, double max_path_m,
                                 double submap_stride_m, double submap_path_m);

class LoopClosingBackend {
 public:
  LoopClosingBackend(LoopClosureOptions options, OccupancyMapperOptions mapper, SensorModelOptions sensor);

  // The outcome of one scan: after a closure, `correction` takes the front end's poses (the
  // particles, the estimate) into the optimised frame: corrected = correction ∘ pose.
  struct Result {
    bool new_node = false;
    bool closed_loop = false;
    std::optional<Pose2> correction;
    double max_node_shift_m = 0.0;  // the largest move of any node in the optimisation
  };
  // Adds a processed scan: its front-end pose, its rays in the robot frame, its scored endpoints
  // (robot frame), the front end's scan match covariance, if it had one, and the scan's odometry
  // pose (any frame; nullopt: none, and no step is tested for a jump).
  Result add_scan(const Pose2& pose, const ProjectedScan& robot_rays, const std::vector<Point2>& endpoints,
                  const std::optional<Eigen::Matrix3d>& match_covariance, const std::optional<Pose2>& odometry_pose);

  // End of input: the final optimisation (FinalOptimizationOptions; nothing when loop closure or
  // the final passes are off, or the graph has fewer than two nodes).
  FinalOptimizationResult finish();

  // Every scan drawn into `map` (cleared first; grown as needed within max_cells_per_side) from
  // the optimised node poses, with the front end's mapper rules.
  void redraw(OccupancyGrid& map, int max_cells_per_side) const;

  const PoseGraph& graph() const { return graph_; }
  // The local submap the front end may track in (LocalConstraintBuilder::tracking_submap).
  std::optional<LocalConstraintBuilder::TrackingSubmap> tracking_submap(std::size_t min_nodes) {
    return local_.tracking_submap(min_nodes);
  }
  const LoopClosureCounters& counters() const { return counters_; }
  const LocalConstraintCounters& local_counters() const { return local_.counters(); }
  const LoopClosureOptions& options() const { return options_; }
  // The optimised pose of every scan, in input order.
  std::vector<Pose2> scan_poses() const;

 private:
  struct StoredScan {
    std::size_t node = 0;
    Pose2 relative;  // the scan's pose in its node's frame
    ProjectedScan rays;
  };
  // A local map for closures: the scans of nodes [first_node, last_node] drawn in the frame of
  // `anchor` with the poses `relative` (anchor to node) they had then, and its field.
  struct Submap {
    std::size_t centre_index = 0;  // centre at (centre_index + 0.5) * submap_stride_m of path
    std::size_t anchor = 0;
    std::size_t first_node = 0;
    std::size_t last_node = 0;
    std::size_t scan_end = 0;  // one past the last scan drawn
    std::vector<Pose2> relative;
    OccupancyGrid map{1, 1, 0.05, {0.0, 0.0}};
    LikelihoodField field;
    std::size_t bytes = 0;
    std::size_t last_used = 0;
  };
  std::optional<PoseGraphEdge> find_closure(std::size_t newest, const std::vector<Point2>& endpoints);
  // A closure edge and the search log-likelihood of its match (which ranks candidates).
  struct ClosureMatch {
    PoseGraphEdge edge;
    double score = 0.0;
  };
  // The match of `node`'s scan in `submap` around the graph's pose within the window (with the
  // endpoints near the submap's observed cells, or all for a radius of -1), as a closure edge
  // anchor -> node with the match's covariance times `covariance_inflation` when it passes the
  // closure tests.
  std::optional<ClosureMatch> match_in_submap(const Submap& submap, std::size_t node,
                                              const std::vector<Point2>& endpoints, const ScanMatchWindow& window,
                                              int observed_radius_cells, double covariance_inflation) const;
  // The final pass's submap centres for `node`: the nearest max_submaps_per_node stretches.
  std::vector<std::size_t> final_centres(std::size_t node) const;
  // One final pass: closures for every node, then the optimisation; the edges it added.
  std::size_t final_pass(std::size_t online_edges, FinalOptimizationResult& result);
  // The local map around centre `centre_index` with the nodes no later along the path than
  // `max_path_m`: from the cache when it holds those nodes in the shape of the graph, drawn (and
  // cached) otherwise.
  const Submap& submap_at(std::size_t centre_index, double max_path_m);
  // One past the last scan of `node` in scans_.
  std::size_t scan_end(std::size_t node) const;
  // Draws the submap of `nodes` around the given centre from the current graph.
  Submap draw_submap(std::size_t centre_index, const SubmapNodes& nodes) const;
  bool still_valid(const Submap& submap) const;

  LoopClosureOptions options_;
  OccupancyMapperOptions mapper_options_;
  SensorModelOptions sensor_options_;
  ScanMatcher closure_matcher_;
  ParallelLoop parallel_;  // the final passes' matches, on the matcher's thread count
  PoseGraph graph_;
  LocalConstraintBuilder local_;
  std::vector<double> path_m_;                       // per node: path length from the first node
  std::vector<std::size_t> first_scan_;              // per node: index of its first scan in scans_
  std::vector<Pose2> front_end_pose_;                // per node: the front end's pose when it was added
  std::optional<Pose2> last_node_odometry_;          // the newest node's scan's odometry pose, if given
  std::vector<std::vector<Point2>> node_endpoints_;  // per node: its scan's scored endpoints (robot frame)
  std::vector<StoredScan> scans_;
  double path_at_last_search_m_ = 0.0;
  std::vector<Submap> submaps_;  // the cache
  std::size_t submap_uses_ = 0;  // use clock of the cache
  LoopClosureCounters counters_;
};

}  // namespace botlab::slam
