// SLAM speed on the real sweep_drive_square log (run with the data folder present), with the
// slam program's default options:
//   BM_SlamCoreOverLog/N: the whole log's scans and odometry, decoded beforehand, through a
//     SlamCore with N particles; items = scans, so items_per_second gives the per-scan rate.
//   BM_LocalizationOverLog/N/T: the same against the staff map, the filter on T threads (0: all
//     cores).
//   BM_FilterUpdateOverLog/N/T: the particle filter's sensor update alone (every particle's scan
//     likelihood, normalisation, estimate, resampling), timed around ParticleFilter::update only,
//     in a localization over the log: odometry as the proposal, the staff map's likelihood field.
// All rates are per wall-clock second (UseRealTime): with threads, CPU time is not elapsed time.
//   BM_SlamProgramOverLog: `slam --log` end to end (reading, gyro fusion, output log, report with
//     the truth evaluation), 500 particles.
#include <chrono>
#include <cstdlib>
#include <filesystem>

#include <benchmark/benchmark.h>

#include <CLI/CLI.hpp>

#include "botlab/apps/slam_node/slam_cli.hpp"
#include "botlab/apps/slam_node/slam_offline.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/lidar_conversion.hpp"
#include "botlab/slam/particle_filter.hpp"
#include "botlab/slam/sensor_model.hpp"
#include "lcmtypes/odometry_t.hpp"

namespace {

// ../shared/data from the source root, or BOTLAB_SHARED_DATA (as the tests read it).
const std::string kData =
    std::getenv("BOTLAB_SHARED_DATA") ? std::getenv("BOTLAB_SHARED_DATA") : BOTLAB_SHARED_DATA_DIR;
const std::string kLog = kData + "/botlab/logs/sweep_drive_square_10mx10m_5cm.log";
const std::string kMap = kData + "/botlab/maps/drive_square_10mx10m_5cm.map";

struct Input {
  bool is_scan = false;
  botlab::slam::LidarScan scan;
  botlab::StampedPose2 odometry;
};

// The slam program's options for `args` (its defaults, unless the args change them).
botlab::SlamProgramOptions program_options(std::vector<std::string> args) {
  CLI::App app;
  botlab::SlamProgramOptions o;
  botlab::add_slam_options(app, o);
  args.insert(args.begin(), {"slam", "--log", kLog, "--quiet"});
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  botlab::resolve_slam_options(o);
  return o;
}

const std::vector<Input>& inputs() {
  static const std::vector<Input> all = [] {
    std::vector<Input> out;
    for (const botlab::LogEvent& e : botlab::read_log_file(kLog)) {
      if (e.channel == "LIDAR") {
        if (auto msg = botlab::decode_message<lcmtypes::lidar_t>(e.data)) {
          out.push_back({true, *botlab::scan_from_message(*msg, botlab::slam::AngleConvention::kClockwise), {}});
        }
      } else if (e.channel == "ODOMETRY") {
        if (auto msg = botlab::decode_message<lcmtypes::odometry_t>(e.data)) {
          out.push_back({false, {}, {msg->utime, {msg->x, msg->y, msg->theta}}});
        }
      }
    }
    return out;
  }();
  return all;
}

void run_core(benchmark::State& state, botlab::slam::SlamMode mode) {
  if (!std::filesystem::exists(kLog)) {
    state.SkipWithError("real BotLab data not found");
    return;
  }
  const bool localizing = mode == botlab::slam::SlamMode::kLocalizationOnly;
  std::vector<std::string> args{"--num-particles", std::to_string(state.range(0))};
  if (localizing) args.insert(args.end(), {"--threads", std::to_string(state.range(1)), "--localization-only", kMap});
  const botlab::slam::SlamOptions options = program_options(args).slam;
  std::optional<botlab::OccupancyGrid> map;
  if (localizing) map = botlab::read_map_file(kMap);
  const std::vector<Input>& in = inputs();
  int64_t scans = 0;
  for (auto _ : state) {
    botlab::slam::SlamCore core(options, map);
    for (const Input& i : in) {
      if (i.is_scan) {
        benchmark::DoNotOptimize(core.add_scan(i.scan));
      } else {
        benchmark::DoNotOptimize(core.add_odometry(i.odometry));
      }
    }
    core.finish();
    scans += static_cast<int64_t>(core.counters().scans_processed);
  }
  state.SetItemsProcessed(scans);
}

void BM_SlamCoreOverLog(benchmark::State& state) { run_core(state, botlab::slam::SlamMode::kFullSlam); }
void BM_LocalizationOverLog(benchmark::State& state) { run_core(state, botlab::slam::SlamMode::kLocalizationOnly); }

void BM_FilterUpdateOverLog(benchmark::State& state) {
  namespace slam = botlab::slam;
  if (!std::filesystem::exists(kLog)) {
    state.SkipWithError("real BotLab data not found");
    return;
  }
  const slam::SlamOptions options = program_options({"--num-particles", std::to_string(state.range(0)), "--threads",
                                                     std::to_string(state.range(1)), "--localization-only", kMap})
                                        .slam;
  slam::LikelihoodField field(options.sensor);
  field.rebuild(botlab::read_map_file(kMap));
  const slam::SensorModel sensor(options.sensor);
  const slam::OdometryActionModel action(options.action);
  const std::vector<Input>& in = inputs();
  int64_t scans = 0, endpoint_count = 0;
  for (auto _ : state) {
    slam::ParticleFilter filter(options.filter, options.seed);
    filter.initialize_gaussian(options.initial_pose, options.initial_x_std_m, options.initial_y_std_m,
                               options.initial_theta_std_rad);
    std::optional<botlab::Pose2> odometry, last_odometry;
    double seconds = 0.0;
    for (const Input& i : in) {
      if (!i.is_scan) {
        odometry = i.odometry.pose;
        continue;
      }
      if (!odometry) continue;
      if (last_odometry) {
        filter.predict(slam::decompose_motion(*last_odometry, *odometry, options.action.min_trans_for_heading_m),
                       action);
      }
      last_odometry = odometry;
      const std::vector<botlab::Point2> endpoints = sensor.select_endpoints(
          slam::project_scan(i.scan, options.scan, [&](botlab::TimestampUs) { return options.lidar_pose; }));
      if (endpoints.empty()) continue;
      const double normalizer = options.sensor.log_likelihood_scale * static_cast<double>(endpoints.size());
      const auto started = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(filter.update(
          [&](const botlab::Pose2& pose) { return sensor.log_weight(field, endpoints, pose); }, normalizer, nullptr));
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      ++scans;
      endpoint_count += static_cast<int64_t>(endpoints.size());
    }
    state.SetIterationTime(seconds);
  }
  state.SetItemsProcessed(scans);
  state.counters["rays_per_scan"] = scans > 0 ? static_cast<double>(endpoint_count) / static_cast<double>(scans) : 0.0;
}

void BM_SlamProgramOverLog(benchmark::State& state) {
  if (!std::filesystem::exists(kLog)) {
    state.SkipWithError("real BotLab data not found");
    return;
  }
  const std::string out = (std::filesystem::temp_directory_path() / "slam_benchmark_out.log").string();
  botlab::SlamProgramOptions o = program_options({"--out", out});
  for (auto _ : state) {
    benchmark::DoNotOptimize(botlab::run_offline(o.offline, o.node, o.slam, std::nullopt));
  }
  std::filesystem::remove(out);
}

BENCHMARK(BM_SlamCoreOverLog)  // Arg: particles; the filter on all cores (the default)
    ->Arg(100)
    ->Arg(300)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(3000)
    ->Arg(10000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
// Args: particles, filter threads (0: all cores).
BENCHMARK(BM_LocalizationOverLog)
    ->ArgsProduct({{100, 300, 1000, 10000}, {1, 0}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FilterUpdateOverLog)
    ->ArgsProduct({{100, 1000, 10000}, {1, 0}})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SlamProgramOverLog)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
