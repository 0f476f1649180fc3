// Scan rate and latency of rplidar_driver against the emulated device: reads the driver's LCM
// log (written with --lcm-url file://...?mode=w, whose event timestamps are the publish times)
// and the emulator's truth log (--truth-log), pairs each published scan with the sent
// revolution of the same first ray (first-ray times within 2 ms), and reports as JSON:
//   scan rate [Hz] from the published utimes, rays per scan,
//   latency = publish time - the true time of the scan's last ray [ms] (median, p95, max),
//   the driver's first-ray time error [us] (median, max).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "botlab/common/statistics.hpp"
#include "botlab/messages/log_file.hpp"
#include "lcmtypes/lidar_t.hpp"

namespace {

struct Scan {
  int64_t log_us = 0;
  lcmtypes::lidar_t msg;
};

std::vector<Scan> read(const std::string& path, const std::string& channel) {
  std::vector<Scan> out;
  for (const auto& e : botlab::read_log_file(path)) {
    if (e.channel != channel) continue;
    Scan s;
    s.log_us = e.timestamp_us;
    if (s.msg.decode(e.data.data(), 0, static_cast<int>(e.data.size())) > 0 && s.msg.num_ranges > 0) out.push_back(s);
  }
  return out;
}

// botlab/common/statistics.hpp's percentile; null when there are no values.
nlohmann::json percentile(const std::vector<double>& values, double fraction) {
  const std::optional<double> p = botlab::percentile(values, fraction);
  return p ? nlohmann::json(*p) : nlohmann::json(nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rplidar_latency_report: rplidar_driver's scan rate and latency from its log and the emulator's truth log"};
  std::string driver_log, truth_log, channel = "LIDAR", truth_channel = "LIDAR_TRUTH", label;
  app.add_option("--driver-log", driver_log, "The driver's LCM log")->required()->check(CLI::ExistingFile);
  app.add_option("--truth-log", truth_log, "The emulator's truth log")->required()->check(CLI::ExistingFile);
  app.add_option("--channel", channel)->capture_default_str();
  app.add_option("--truth-channel", truth_channel)->capture_default_str();
  app.add_option("--label", label, "Name of the run in the report");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto scans = read(driver_log, channel);
    const auto truth = read(truth_log, truth_channel);
    std::map<int64_t, const Scan*> truth_by_first;
    for (const auto& t : truth) truth_by_first[t.msg.times.front()] = &t;
    std::vector<double> latency_ms, first_error_us, rays;
    for (const auto& s : scans) {
      rays.push_back(s.msg.num_ranges);
      const int64_t first = s.msg.times.front();
      auto it = truth_by_first.lower_bound(first - 2000);
      if (it == truth_by_first.end() || it->first > first + 2000) continue;
      const auto& t = it->second->msg;
      if (t.num_ranges != s.msg.num_ranges) continue;  // a turn with losses: no like-for-like end
      latency_ms.push_back(static_cast<double>(s.log_us - t.times.back()) / 1000.0);
      first_error_us.push_back(std::abs(static_cast<double>(first - t.times.front())));
    }
    double rate_hz = std::nan("");
    if (scans.size() >= 2) {
      rate_hz = static_cast<double>(scans.size() - 1) /
                (static_cast<double>(scans.back().msg.utime - scans.front().msg.utime) * 1e-6);
    }
    nlohmann::json j;
    j["label"] = label;
    j["scans"] = scans.size();
    j["paired_with_truth"] = latency_ms.size();
    j["scan_rate_hz"] = rate_hz;
    j["rays_per_scan_median"] = percentile(rays, 0.5);
    j["latency_ms"] = {{"median", percentile(latency_ms, 0.5)},
                       {"p95", percentile(latency_ms, 0.95)},
                       {"max", percentile(latency_ms, 1.0)}};
    j["first_ray_time_error_us"] = {{"median", percentile(first_error_us, 0.5)},
                                    {"max", percentile(first_error_us, 1.0)}};
    std::cout << j.dump(2) << "\n";
    return latency_ms.empty() ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "rplidar_latency_report: error: " << e.what() << "\n";
    return 1;
  }
}
