#pragma once
// The files a `botlab explore` run leaves: report.json and map.png (run.log and map.map are
// written by the run itself).
#include <string>

#include <nlohmann/json.hpp>

#include "botlab/explore/runner/explore_run.hpp"

namespace botlab::explore {

// The report as JSON (every field of ExploreReport; times in seconds, lengths in metres) with
// a "targets" object judging it against the targets: explored >= 0.95, agreement >=
// 0.95, home within 0.05 m, no collision, at least 20x faster than real time.
nlohmann::json report_to_json(const ExploreReport& report);
void write_report_json(const ExploreReport& report, const std::string& path);

// The final SLAM map (4 pixels per cell) with the true path driven (green), SLAM's path (blue),
// the frontiers left (red), blacklisted targets (magenta rings, blacklist radius), home (cyan)
// and where collisions began (red rings, 0.3 m). Throws std::runtime_error when the file cannot be written.
void write_run_image(const ExploreRunArtifacts& artifacts, const ExploreReport& report, const ExplorerOptions& explorer,
                     const std::string& path);

}  // namespace botlab::explore
