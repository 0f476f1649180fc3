#pragma once
// How far two occupancy grids agree. A cell is "known" when its log-odds is not 0; two known
// cells agree when they have the same sign (both occupied > 0 or both free < 0). The agreement
// is the fraction of cells known in both maps that agree. Grids may differ in placement and
// size: every cell of `a` is compared with the cell of `b` containing its centre (moved by
// `a_to_b` when given: the rigid motion from a's world frame to b's).
//
// Maps made in different frames (a SLAM frame is fixed by the robot's first pose; a map made
// from another run or another estimator has its own) can be registered first: align_maps
// searches a grid of rigid motions (translations and rotations about b's world origin) for the
// one of highest agreement, first coarsely, then refined around the best with a finer step.
#include <cstdint>
#include <string>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"

namespace botlab::evaluation {

struct MapAgreement {
  uint64_t known_in_both = 0;
  uint64_t occupied_in_both = 0;
  uint64_t free_in_both = 0;
  uint64_t a_occupied_b_free = 0;
  uint64_t a_free_b_occupied = 0;
  uint64_t known_only_in_a = 0;
  uint64_t known_only_in_b = 0;  // among the cells of b that some cell of a lands in

  // Fraction of cells known in both that agree; 0 when none is known in both.
  double agreement() const {
    return known_in_both ? static_cast<double>(occupied_in_both + free_in_both) / static_cast<double>(known_in_both)
                         : 0.0;
  }
  // Of the cells known in both and occupied in at least one, the fraction occupied in both (the
  // Jaccard index of the occupied cells): the walls' agreement, which the far more numerous free
  // cells cannot dilute; 0 when no such cell.
  double occupied_agreement() const {
    const uint64_t occupied_in_either = occupied_in_both + a_occupied_b_free + a_free_b_occupied;
    return occupied_in_either ? static_cast<double>(occupied_in_both) / static_cast<double>(occupied_in_either) : 0.0;
  }
};

MapAgreement compare_maps(const OccupancyGrid& a, const OccupancyGrid& b, const Pose2& a_to_b = {});

struct MapAlignmentOptions {
  double max_shift_m = 0.1;        // translations searched in [-max, max] on each axis
  double shift_step_m = 0.0125;    // coarse step (a quarter cell at 5 cm)
  double max_rotation_rad = 0.03;  // rotations searched in [-max, max]
  double rotation_step_rad = 0.005;
  int refinements = 2;  // each halves both steps around the best so far

  void check() const;  // throws std::invalid_argument
};

struct AlignedAgreement {
  Pose2 a_to_b;            // the best rigid motion found
  MapAgreement agreement;  // at a_to_b
  MapAgreement unaligned;  // at the identity
};

AlignedAgreement align_maps(const OccupancyGrid& a, const OccupancyGrid& b, const MapAlignmentOptions& options = {});

// One paragraph for people: the agreement and the counts behind it.
std::string describe(const MapAgreement& m);

}  // namespace botlab::evaluation
