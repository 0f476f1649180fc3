#pragma once
// `exploration --lcm-url`: the exploration node on a live LCM (see lcm_node_adapter.hpp).
#include "botlab/explore/node/exploration_node.hpp"
#include "botlab/explore/node/lcm_node_adapter.hpp"

namespace botlab {

using LcmExploration = LcmNodeAdapter<ExplorationNode>;

}  // namespace botlab
