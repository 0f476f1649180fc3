#pragma once
// The likelihood-field range-finder model of Probabilistic Robotics, section 6.4 (table 6.3):
// a ray endpoint at distance d from the nearest occupied cell has likelihood
//   p = z_hit * N(d; 0, sigma_hit^2) + z_random / z_max,
// d clipped to max_distance_m, and a scan's log-likelihood is the sum over its hit endpoints.
// Rays that are not hits (no return, too short, beyond max range, NaN) carry no term: the
// scan projection has already dropped them. Distances come from an exact Euclidean distance
// transform of the occupied cells (OpenCV's distanceTransform, DIST_MASK_PRECISE: Felzenszwalb &
// Huttenlocher 2012), recomputed where the samples' sources (obstacle cells, or observed faces)
// changed (LikelihoodField::update).
//
// Where the obstacles' surface is (`field`):
//  - kCellCentres (default, BotLab): the distance is to the nearest occupied cell's centre,
//    sampled at cell centres. Right for a continuous world, where a wall's surface lies anywhere
//    in its cells and a noisy lidar maps it as a band of occupied cells around it.
//  - kObservedFaces: the distance is to the nearest observed face, a cell side between an
//    occupied cell and a free one (log-odds < 0), inside or outside the obstacle, sampled at cell
//    corners (a corner is on a face when its four cells include an occupied and a free one; the
//    distance from a lattice point to the nearest face is its distance to the nearest such
//    corner, exact by the transform) and interpolated between corners. Right for a grid world
//    (every simulated world), whose walls' surfaces are cell sides: there the centre field's
//    best place for an endpoint is half a cell inside the wall, and full SLAM settles with its
//    map and trajectory half a cell off the truth, where the endpoints do land on cell centres
//    (measured: a constant (+2.4, -2.5) cm offset in the 0.5 m maze and on obstacle_slam; README
//    "Simulated runs"). Faces next to unknown cells (a wall's unseen back, the end of a mapped
//    stretch) are not surfaces: a one-cell wall has one minimum, not two 5 cm apart. Pair it
//    with the mapper's boundary margin (occupancy_mapper.hpp), which puts the hits of a face on
//    the wall side; botlab/slam/world_model.hpp sets both.
//
// Neighbouring rays of one scan are far from independent, so the summed log-likelihood is
// multiplied by log_likelihood_scale < 1 before it becomes a particle weight (the usual
// tempering; without it one scan collapses the particle set onto a single pose).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/slam/scan_projection.hpp"

namespace botlab::slam {

enum class LikelihoodFieldKind { kCellCentres, kObservedFaces };

struct SensorModelOptions {
  double sigma_hit_m = 0.05;      // spread of endpoints around walls
  double z_hit = 0.9;             // weight of the Gaussian part
  double z_random = 0.1;          // weight of the uniform part, over [0, z_max_m]
  double z_max_m = 5.0;           // range of the uniform part (the lidar's max range)
  double max_distance_m = 0.5;    // distances beyond this count as this
  int occupied_min_log_odds = 1;  // a cell with log-odds >= this is an obstacle (1..127)
  int ray_stride = 1;             // use every ray_stride-th hit ray (1 = all)
  double log_likelihood_scale = 0.1;
  bool bilinear = true;                                           // interpolate the field between its samples
  LikelihoodFieldKind field = LikelihoodFieldKind::kCellCentres;  // see above

  void check() const;  // throws std::invalid_argument naming the bad value
};

class LikelihoodField {
 public:
  explicit LikelihoodField(const SensorModelOptions& options = {});

  // Recomputes the field for `map`.
  void rebuild(const OccupancyGrid& map);
  // What update() did.
  enum class Update {
    kUnchanged,  // no cell the field depends on changed: nothing recomputed
    kTiles,      // the touched tiles were recomputed
    kRebuilt,    // the whole field was recomputed (rebuild)
  };
  // Brings the field up to date after cells of `map` changed state since the last rebuild or
  // update. `changed` must list at least every cell whose state (free: log-odds < 0; unknown;
  // obstacle: >= occupied_min_log_odds) changed, as OccupancyMapper lists them in
  // MapUpdateStats::state_flips; more is fine (a listed cell whose state did not change costs a
  // comparison), as are repeats and cells outside the map. The field keeps the samples' inputs
  // (the obstacle mask; for kObservedFaces also the corner mask, a corner on a face or not) and
  // finds the samples whose input really changed: for kCellCentres a cell whose obstacle state
  // changed, for kObservedFaces a corner of a listed cell that went on or off a face (a cell
  // seen free for the first time in open space changes no corner). Distances are clipped at
  // max_distance_m = R, so such a sample moves only the samples within R of it, and those depend
  // only on the samples within 2R; the changed samples are grouped by tiles of kUpdateTileCells x
  // kUpdateTileCells samples, and each row run of touched tiles is recomputed exactly from the
  // mask around the box of its changed samples (grown by R, read from it grown by 2R). The cost
  // depends on how many samples changed and where, not on the map's size, and the result equals
  // rebuild(map) sample for sample. Falls back to rebuild when the map's geometry changed (it
  // grew or moved) and when the changed samples touch more than half the tiles.
  Update update(const OccupancyGrid& map, const std::vector<CellIndex>& changed);
  static constexpr int kUpdateTileCells = 32;
  bool empty() const { return width_ == 0; }

  // Per-ray log-likelihood of an endpoint at a world point (the far value outside the map).
  double log_likelihood_at(Point2 world) const;
  // Log-likelihood of an endpoint at least max_distance_m from every obstacle.
  double far_log_likelihood() const { return far_; }
  // Clipped distance [m] from a world point's cell to the nearest obstacle cell (centre to
  // centre, whatever the field kind: a clearance).
  double distance_at(Point2 world) const;
  // The distance log_likelihood_at scores [m], clipped, interpolated as it is.
  double interpolated_distance_m(Point2 world) const;
  // The sum of log_likelihood_at over endpoints given in the frame of `pose` (the inner loop of
  // every particle's weight: one transform and one interpolation per endpoint).
  // On x86-64, four endpoints go through the arithmetic at once (AVX2, checked at run time; two
  // with SSE2 otherwise); the result is bit-identical to sum_log_likelihood_scalar, the plain
  // loop over log_likelihood_at's lookup (same operations, same order, the terms added one at a
  // time in endpoint order). Both only read the field: safe from several threads at once.
  double sum_log_likelihood(const std::vector<Point2>& endpoints, const Pose2& pose) const;
  double sum_log_likelihood_scalar(const std::vector<Point2>& endpoints, const Pose2& pose) const;
  // The sums for a square of translations at one heading, the inner loop of a correlative search
  // (Olson, ICRA 2009, section III: a scan rotated once is slid over the table): scores[(iy + half)
  // * (2 half + 1) + (ix + half)] is sum_log_likelihood(endpoints, {centre.x + ix * step_cells *
  // cell, centre.y + iy * step_cells * cell, centre.theta}) for ix, iy in [-half, half], up to
  // rounding: each endpoint is transformed once, and a shift by whole cells moves only its sample
  // index, not its interpolation weights (the terms are still added in endpoint order). Only
  // reads the field.
  void sum_log_likelihood_shifts(const std::vector<Point2>& endpoints, const Pose2& centre, int half, int step_cells,
                                 std::vector<double>& scores) const;

  // The scored distance table as a lattice, for interpolation elsewhere (the scan matcher's
  // bicubic refinement): `values` is row-major, cols x rows samples including a one-sample
  // border holding `outside` (the clip distance); sample (col, row) lies at world
  // origin + ((col - offset), (row - offset)) * meters_per_cell. Valid until the next rebuild.
  struct Lattice {
    const float* values = nullptr;
    int cols = 0;
    int rows = 0;
    double offset = 0.0;
    double meters_per_cell = 0.05;
    Point2 origin;
    double outside = 0.0;
  };
  Lattice distance_lattice() const;
  const SensorModelOptions& options() const { return options_; }

 private:
  // A table of samples on a lattice (cell centres or cell corners) with a one-sample border of
  // the far value, row-major, so that bilinear interpolation needs one range check: padded
  // sample (x + 1, y + 1) is lattice sample (x, y).
  struct PaddedTable {
    std::vector<float> values;
    double outside = 0.0;
    int width = 0;  // padded
    int height = 0;
  };
  // The table at padded-lattice coordinates (u, v) (samples at integers), interpolated as the
  // options say.
  double lookup(const PaddedTable& table, double u, double v) const;
  // sum + the log_lik_ lookups of endpoints[first..] for the pose transform (u0, v0, c, s) in
  // padded-lattice units.
  double sum_log_likelihood_from(const std::vector<Point2>& endpoints, std::size_t first, double sum, double u0,
                                 double v0, double c, double s) const;
  // ... at a world point; `offset` is the padded coordinate of the map's origin corner.
  double lookup(const PaddedTable& table, double offset, Point2 world) const;
  // Writes the tables' samples [x0, x1) x [y0, y1) of the lattice (cells or corners) from
  // distances [cells] given for the box starting at (bx, by) with row length `stride`.
  void write_cells(const float* distances, int bx, int by, int stride, int x0, int y0, int x1, int y1,
                   bool has_obstacle);
  // Fills distance_m_ and log_lik_ from lattice distances [samples] (cols x rows).
  void fill_tables(const float* distance_samples, int cols, int rows, bool has_obstacle);

  SensorModelOptions options_;
  int width_ = 0;  // of the map
  int height_ = 0;
  double meters_per_cell_ = 0.05;
  Point2 origin_;
  double far_ = 0.0;
  // Padded coordinate of the map's origin corner in the scored tables: 0.5 with samples at cell
  // centres (the centre of cell 0 is padded sample 1), 1 with samples at corners.
  double offset_ = 0.5;
  std::vector<float> log_lik_by_k_;  // per-ray log-likelihood at sqrt(k) samples, k up to the clip
  PaddedTable distance_m_;           // the scored distance, clipped to max_distance_m
  PaddedTable log_lik_;
  // kObservedFaces: centre to nearest occupied centre (distance_at), computed on first use.
  const PaddedTable& centre_distances() const;
  mutable PaddedTable centre_distance_m_;
  // The samples' inputs, row-major: per cell 0 obstacle, 1 not; kObservedFaces, per corner
  // ((width_ + 1) x (height_ + 1)) 0 on an observed face, 1 not.
  std::vector<uint8_t> free_mask_;
  std::vector<uint8_t> corner_mask_;
  std::size_t obstacle_cells_ = 0;  // zeros in free_mask_
  bool has_obstacle_ = false;       // obstacle_cells_ > 0
  std::vector<uint8_t> window_;     // update's scratch: the mask around the samples it recomputes
  // kObservedFaces: whether corner (x, y) lies on an observed face of `map` (its up to four
  // cells include an obstacle and a free cell).
  bool corner_on_face(const OccupancyGrid& map, int x, int y) const;
  // Recomputes samples [x0, x1) x [y0, y1) of the lattice (cols x rows) from `mask` (0 at the
  // sources: obstacles or faces) read over the box grown by the clip reach.
  void recompute_samples(const std::vector<uint8_t>& mask, int cols, int rows, int x0, int y0, int x1, int y1);
  // update's steps: the lattice samples whose mask flipped, grouped by tile (returns whether an
  // obstacle appeared or vanished), then the row runs of touched tiles recomputed.
  struct DirtyTiles;
  bool mark_changed_samples(const OccupancyGrid& map, const std::vector<CellIndex>& changed, DirtyTiles& dirty);
  void recompute_dirty_runs(const DirtyTiles& dirty);
};

class SensorModel {
 public:
  explicit SensorModel(SensorModelOptions options = {});

  // The endpoints the model scores: every ray_stride-th hit ray's end, in the scan's frame.
  std::vector<Point2> select_endpoints(const ProjectedScan& scan) const;

  // Tempered log-likelihood (log_likelihood_scale * sum of per-ray terms) of endpoints given in
  // the robot frame, for the robot at `pose` in the field's map.
  double log_weight(const LikelihoodField& field, const std::vector<Point2>& endpoints_robot, const Pose2& pose) const;

  const SensorModelOptions& options() const { return options_; }

 private:
  SensorModelOptions options_;
};

}  // namespace botlab::slam
