#pragma once
// Local stiffness for the pose graph: intra-submap constraints in the manner of Cartographer
// (W. Hess, D. Kohler, H. Rapp, D. Andor, "Real-time loop closure in 2D LIDAR SLAM", ICRA 2016,
// sections IV-V). The recent path is drawn into small rigid local maps ("submaps"), each in the
// frame of its anchor, the first node inserted into it. A new submap starts every
// submap_path_m / 2 of path and takes the scans of the next submap_path_m of path, so that at
// any time two overlap and every node but the first few falls into two. Each new node's scan is
// matched (scan_matcher.hpp: correlative search in a small window around the graph's pose, then
// Levenberg-Marquardt) in every active submap BEFORE its own scans are inserted, and each usable
// match becomes an edge from the submap's anchor to the node, with the matcher's covariance.
// These edges tie every node to the nodes of the last few metres (its own recent path, seen
// rigidly), which the chain of sequential edges alone does not: a pulled loop closure then
// bends the trajectory over many metres instead of at its weakest joint.
//
// The submaps are built incrementally (OccupancyMapper with the front end's rules, likelihood
// field updated by tiles) and dropped once full: loop closure (loop_closure.hpp) matches old
// stretches of path in its own local maps.
#include <cstddef>
#include <optional>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/slam/occupancy_mapper.hpp"
#include "botlab/slam/pose_graph.hpp"
#include "botlab/slam/scan_matcher.hpp"
#include "botlab/slam/scan_projection.hpp"
#include "botlab/slam/sensor_model.hpp"

namespace botlab::slam {

// Defaults: the best measured on the Radish imports (botlab/slam/README.md, "Local stiffness",
// where the numbers are); on by default, engaged with the loop-closing back end (sparse scans).
struct LocalConstraintOptions {
  bool enabled = true;
  // Path inserted into one submap [m]; a new one starts every half of it (two overlap).
  double submap_path_m = 8.0;
  // A submap is matched against only once it holds at least this many nodes.
  std::size_t min_submap_nodes = 1;
  double submap_meters_per_cell = 0.05;
  // Correlative window around the graph's pose of the node in the anchor's frame [m, rad]: the
  // front end's error relative to its own last metres is a few centimetres.
  double window_xy_m = 0.15;
  double window_theta_rad = 0.05;
  // The matcher's covariance is inflated this much for the correlation of a scan's rays (the
  // front end's sequential edges use 150, closures 10). At 150 the local matches' per-scan noise
  // became the graph's (RPE d=1 on aces 0.025 -> 0.032 m, freiburg-079 0.007 -> 0.010 m).
  double covariance_inflation = 1000.0;
  // The scan is matched with the endpoints within this many cells of the submap's observed cells
  // at the guess (endpoints_on_observed_cells, as the front end; -1: all): a submap covers only
  // part of what the newest scan sees, and never-seen space would pull the match back.
  int observed_radius_cells = 1;
  // The edge measures the front end's pose relative to the anchor (the graph's pose, what the
  // particle filter said) with the match's covariance, instead of the match's own pose: the
  // stiffness without the match's per-scan jitter.
  bool front_end_measurement = false;
  // Only the nodes' own scans go into the submaps (add_scan then inserts nothing), as the
  // closures' local maps are drawn (loop_closure.hpp). Off: cheaper where scans are dense, but
  // less accurate there (botlab/slam/README.md, "Speed (session 9)").
  bool node_scans_only = false;
  bool skip_degenerate = true;  // no edge from a match along a featureless corridor
  double min_inlier_fraction = 0.7;
  ScanMatcherOptions matcher;  // its window limits and inflation are set from the fields above

  void check() const;  // throws std::invalid_argument naming the field
};

struct LocalConstraintCounters {
  std::size_t submaps = 0;      // submaps started
  std::size_t matches = 0;      // node-to-submap matches tried
  std::size_t constraints = 0;  // edges given
  std::size_t rejected = 0;     // matches not usable, degenerate or with too few inliers
  std::size_t field_rebuilds = 0;
};

class LocalConstraintBuilder {
 public:
  LocalConstraintBuilder(LocalConstraintOptions options, OccupancyMapperOptions mapper, SensorModelOptions sensor);

  // A new node of `graph` (already added, at graph.pose(node)), `path_m` along the path from the
  // first node: its scan is matched in the active submaps (before insertion) and the edges
  // anchor -> node returned (not added); then its rays (robot frame) are inserted, a submap
  // started or retired as the path says. `endpoints` are the scan's scored endpoints (robot
  // frame).
  std::vector<PoseGraphEdge> add_node(const PoseGraph& graph, std::size_t node, double path_m,
                                      const ProjectedScan& robot_rays, const std::vector<Point2>& endpoints);
  // A scan that rides on the newest node, at `pose` in the graph's frame: inserted only (nothing
  // with node_scans_only).
  void add_scan(const PoseGraph& graph, const Pose2& pose, const ProjectedScan& robot_rays);

  // The submap a front end can track the robot in (Cartographer's local SLAM, scan-to-submap
  // matching: Hess et al. 2016, section IV): the active one with the most path behind it, once it
  // holds at least `min_nodes` nodes, with its likelihood field brought up to date; nullopt when
  // there is none. The pointers hold until the next add_node or add_scan.
  struct TrackingSubmap {
    const OccupancyGrid* map = nullptr;  // in the anchor's frame
    const LikelihoodField* field = nullptr;
    std::size_t anchor = 0;  // the node whose frame the submap is in
  };
  std::optional<TrackingSubmap> tracking_submap(std::size_t min_nodes);

  const LocalConstraintCounters& counters() const { return counters_; }
  const LocalConstraintOptions& options() const { return options_; }
  std::size_t active_submaps() const { return submaps_.size(); }

 private:
  struct Submap {
    std::size_t anchor = 0;
    double start_path_m = 0.0;
    std::size_t nodes = 0;
    OccupancyGrid map{1, 1, 0.05, {0.0, 0.0}};
    LikelihoodField field;
    OccupancyMapper mapper;
    std::vector<CellIndex> pending_flips;  // state flips not yet in the field
    bool drawn = false;                    // holds at least one scan
  };
  void insert(Submap& submap, const Pose2& anchor_pose, const Pose2& pose, const ProjectedScan& robot_rays);
  void refresh_field(Submap& submap);  // the field follows the submap's pending state flips

  LocalConstraintOptions options_;
  OccupancyMapperOptions mapper_options_;
  SensorModelOptions sensor_options_;
  ScanMatcher matcher_;
  std::vector<Submap> submaps_;  // active, oldest first
  LocalConstraintCounters counters_;
};

}  // namespace botlab::slam
