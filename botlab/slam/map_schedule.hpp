#pragma once
// How often SLAM publishes its map (SLAM_MAP), so that the map stream stays proportionate to the
// log whatever the map's size. An occupancy_grid_t carries one int8 per cell (plus a 40-byte
// header, not counted here), so a map of N cells published every T seconds costs N / T bytes per
// second. A map is due when at least
//     map_interval_s = max(map_period_s, map_cells / map_bytes_per_s)
// has passed (robot clock) since the previous one; map_bytes_per_s = 0 means no budget (the
// period alone). Each map after the first is then at least its own size / budget after the one
// before, so the maps of a run spanning S seconds total at most budget x S bytes plus the first
// map (and the final map an offline run always ends with: SlamNode::finish).
//
// With the defaults (SlamOptions: 1 s, 250 kB/s) every map up to 250,000 cells (500 x 500; the
// BotLab arena's is 200 x 200 = 40,000) keeps the 1 s period; a 1,600 x 1,600 building map
// (2.56 MB) is published every 10.2 s, as GMapping and slam_toolbox publish theirs every 5 s
// by default.
#include <cstddef>

namespace botlab::slam {

// The shortest time [s] between two published maps of `map_cells` cells (rule above).
double map_interval_s(double map_period_s, double map_bytes_per_s, std::size_t map_cells);

}  // namespace botlab::slam
