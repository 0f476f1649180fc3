#pragma once
// The BotLab planner test poses format (data/astar/NAME_poses.txt):
//   line 1: N, the number of queries (a non-negative integer)
//   then exactly N lines: start_x start_y goal_x goal_y should_exist
// with finite coordinates [m] and should_exist 0 or 1. Blank lines may follow the N queries,
// nothing else may. Reading is strict: any other content is an InputError "FILE:LINE: message"
// (BotLab's harness read it with operator>> and silently misparsed damaged files).
#include <cstddef>
#include <string>
#include <vector>

#include "botlab/common/pose2.hpp"

namespace botlab::planning {

struct PlanningQuery {
  Point2 start;  // [m]
  Point2 goal;   // [m]
  bool path_should_exist = false;
  int line = 0;  // 1-based line in the poses file
};

struct PosesReadOptions {
  // Files declaring more queries are refused at line 1. Default 1 Mi.
  std::size_t max_queries = std::size_t{1} << 20;
};

std::vector<PlanningQuery> read_poses_file(const std::string& path, const PosesReadOptions& options = {});
// Parses poses text; `source_name` names it in errors.
std::vector<PlanningQuery> parse_poses_text(std::string text, const std::string& source_name,
                                            const PosesReadOptions& options = {});

}  // namespace botlab::planning
