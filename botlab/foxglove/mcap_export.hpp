#pragma once
// `botlab-log export FILE.log --mcap OUT.mcap`: the log read with the project's one log reader
// (damage reported, damaged events dropped, as every tool does), then written as MCAP with
// Foxglove's well-known schemas by export_mcap.py (Foxglove's own SDK, in the project's Python
// environment .venv/, which scripts/setup.sh makes). README.md beside this file has the mapping.
#include <string>
#include <vector>

#include "botlab/messages/log_file.hpp"

namespace botlab {

struct McapExportOptions {
  std::string log_path;
  std::string mcap_path;
  std::string lidar_convention = "clockwise";  // or "counterclockwise" (a current MBot's driver)
  std::string report_path;                     // JSON summary; "" for none
};

struct McapExportResult {
  int exit_code = 0;                 // the exporter's; 0 on success
  std::vector<LogProblem> problems;  // log damage skipped before exporting
};

// The Python interpreter that runs the exporter: $BOTLAB_PYTHON, else the project's .venv.
std::string foxglove_python();

// Throws InputError when the log cannot be opened, std::runtime_error when the Python
// environment is missing (naming scripts/setup.sh) or the exporter cannot be started.
McapExportResult export_mcap(const McapExportOptions& options);

}  // namespace botlab
