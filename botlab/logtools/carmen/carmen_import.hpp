#pragma once
// `botlab-log import-carmen`: a CARMEN text log (plain or gzip) as a BotLab LCM log.
// Reading and conversion are carmen_log.hpp and carmen_conversion.hpp (no LCM); this writes
// the result through LogWriter on BotLab's channels and types:
//   LIDAR      lidar_t      one per scan: clockwise thetas, every ray's time = the scan's time,
//                           no return as range 0, intensities 0
//   TRUE_POSE  pose_xyt_t   the reference poses (see carmen_conversion.hpp)
//   ODOMETRY   odometry_t   synthesized at every scan's time, or the log's own
// Every event's log timestamp equals its message's utime (one clock). Events are written in
// time order; at one instant TRUE_POSE, then ODOMETRY, then LIDAR, so a scan's odometry is in
// the log before the scan.
#include <cstdint>
#include <map>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "botlab/logtools/carmen/carmen_conversion.hpp"

namespace botlab::carmen {

struct CarmenImportResult {
  ImportSummary summary;
  std::string output;
  uint64_t events = 0;
  std::map<std::string, uint64_t> events_by_channel;
  uint64_t output_bytes = 0;
  double wall_s = 0.0;  // reading, converting and writing
};

// Writes `converted` to `out_path` (created or overwritten; removed again if writing fails).
void write_converted_log(const ConvertedLog& converted, const std::string& out_path, CarmenImportResult& result);

// Reads, converts and writes. Throws InputError for input that stops the import (see
// README.md: unreadable or corrupt files, no scans, --strict problems), std::runtime_error
// when the output cannot be written; nothing is written then.
CarmenImportResult import_carmen_log(const std::string& in_path, const std::string& out_path,
                                     const CarmenImportOptions& options);

nlohmann::json to_json(const CarmenImportResult& result);
// For people: the summary; and the first `max_problems` problems as "warning: FILE:LINE: ..."
// lines (then how many more).
std::string format_import_summary(const CarmenImportResult& result);
std::string format_import_warnings(const ImportSummary& summary, std::size_t max_problems);

}  // namespace botlab::carmen
