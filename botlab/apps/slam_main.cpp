// slam: BotLab's SLAM program. Offline on a log (`slam --log IN.log`) or live on LCM
// (`slam --lcm-url URL`); full SLAM by default, or --mapping-only, --action-only,
// --localization-only MAP. Options for every algorithm on the command line or in --config.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "botlab/apps/slam_node/slam_cli.hpp"
#include "botlab/apps/slam_node/slam_live.hpp"
#include "botlab/apps/slam_node/slam_offline.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/messages/lcm_delivery.hpp"

namespace {

std::atomic<bool> g_stop{false};
void request_stop(int) { g_stop = true; }

void print_summary(const nlohmann::json& r) {
  const auto& s = r["scans"];
  auto ms = [&](const char* key) {  // null without processed scans
    const nlohmann::json& v = r["update_time_ms"][key];
    if (v.is_null()) return std::string("-");
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", v.get<double>());
    return std::string(text);
  };
  std::printf("slam %s: %llu of %llu scans processed in %.2f s (update p50 %s ms, p99 %s ms)\n",
              r["mode"].get<std::string>().c_str(), s["processed"].get<unsigned long long>(),
              s["received"].get<unsigned long long>(), r["wall_time_s"].get<double>(), ms("p50").c_str(),
              ms("p99").c_str());
  if (!r.contains("accuracy")) return;
  for (botlab::evaluation::PoseClock c : botlab::evaluation::kPoseClocks) {
    const char* clock = botlab::evaluation::clock_name(c);
    if (!r["accuracy"].contains(clock)) continue;
    for (const auto& [name, e] : r["accuracy"][clock].items()) {
      std::printf("  vs %s (%s): %-16s rms %.4f m, heading %.4f rad, final %.4f m\n",
                  r["accuracy"]["truth"].get<std::string>().c_str(), clock, name.c_str(),
                  e["rms_distance_m"].get<double>(), e["rms_heading_rad"].get<double>(),
                  e["final_distance_m"].get<double>());
    }
  }
  if (r["accuracy"].contains("map_agreement_with_truth_map")) {
    const nlohmann::json& m = r["accuracy"]["map_agreement_with_truth_map"];
    if (m.contains("agreement")) {
      std::printf(
          "  map vs the map drawn from %s (registered by the best fit): agreement %.4f over %llu cells known in both, "
          "occupied cells %.4f\n",
          m["truth"].get<std::string>().c_str(), m["agreement"].get<double>(),
          m["known_in_both"].get<unsigned long long>(), m["occupied_agreement"].get<double>());
    } else {
      std::printf("  map vs the map drawn from %s: not computed (%s)\n", m["truth"].get<std::string>().c_str(),
                  m["not_computed"].get<std::string>().c_str());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"slam: BotLab SLAM (particle filter localization + occupancy grid mapping) on a log or live LCM"};
  botlab::SlamProgramOptions options;
  botlab::add_slam_options(app, options);
  CLI11_PARSE(app, argc, argv);
  try {
    botlab::resolve_slam_options(options);
    std::optional<botlab::OccupancyGrid> prior;
    if (!options.localization_map.empty()) prior = botlab::read_map_file(options.localization_map);
    if (!options.log_path.empty()) {
      const botlab::OfflineResult result = botlab::run_offline(options.offline, options.node, options.slam, prior);
      print_summary(botlab::to_json(result.report));
      return 0;
    }
    lcm::LCM lcm(options.lcm_url);
    if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + options.lcm_url + "'");
    {  // unsubscribed before the connection is finished below
      botlab::LiveSlam live(lcm, options.node, options.slam, prior);
      std::signal(SIGINT, request_stop);
      std::signal(SIGTERM, request_stop);
      std::cerr << "slam: " << botlab::slam::mode_name(options.slam.mode) << " on " << options.lcm_url
                << " (Ctrl-C to stop)\n";
      if (!botlab::spin_lcm(lcm, [] { return g_stop.load(); })) throw std::runtime_error("LCM handle failed");
      std::cerr << "slam: stopped after " << live.node().core().counters().scans_processed << " scans\n";
    }
    const botlab::LcmDelivery delivery = botlab::finish_lcm_delivery(lcm);
    if (delivery.stream && !delivery.delivered) std::cerr << "slam: warning: " << delivery.problem << "\n";
  } catch (const std::exception& e) {
    std::cerr << "slam: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
