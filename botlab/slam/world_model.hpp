#pragma once
// What the mapper and the likelihood field assume about where surfaces lie.
//
// Continuous world (the defaults, BotLab's): a real wall's surface lies anywhere in its cells;
// the endpoint's cell is the hit, and the field measures to occupied cell centres.
//
// Grid world (every simulated world: the simulator's walls are whole cells, so every surface is
// a cell side): the mapper's automatic boundary margin (2.5 x the estimated range noise, at most
// half a cell) keeps the free cell in front of a wall face free, and the field measures to the
// observed faces, so that the best place for an endpoint is the wall's face, where the
// simulated lidar puts it, not a cell centre half a cell inside the wall. What that changes, with
// the commands: botlab/slam/README.md, "The endpoint rule and grid worlds" and "Simulated runs".
#include "botlab/slam/action_model.hpp"
#include "botlab/slam/occupancy_mapper.hpp"
#include "botlab/slam/sensor_model.hpp"

namespace botlab::slam {

inline void assume_grid_world(OccupancyMapperOptions& mapper, SensorModelOptions& sensor) {
  mapper.auto_boundary_margin = true;
  sensor.field = LikelihoodFieldKind::kObservedFaces;
}

// The simulator's robot: a grid world, and heading noise while driving (rot_var_per_trans2 0.01:
// the simulated gyro's bias is never learned while the robot keeps moving). `slam --grid-world`
// and `botlab explore` use this; measured in botlab/slam/README.md ("Simulated runs").
inline void assume_simulated_robot(OccupancyMapperOptions& mapper, SensorModelOptions& sensor,
                                   ActionModelOptions& action) {
  assume_grid_world(mapper, sensor);
  action.rot_var_per_trans2 = 0.01;
}

}  // namespace botlab::slam
