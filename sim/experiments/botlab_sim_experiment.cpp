// botlab-sim-experiment: runs one of the report's experiments on the simulator and writes, into
// --out-dir, NAME.log (the LCM log of its main run: every BotLab channel, readable by
// botlab-log), NAME*.csv (the series its plot shows) and NAME.json (its numbers, also printed).
// scripts/experiments/NAME.sh runs this, then botlab-log and the plot. See sim/README.md.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "botlab/messages/log_file.hpp"
#include "sim/experiments/experiment_outputs.hpp"
#include "sim/experiments/global_localization_experiment.hpp"
#include "sim/experiments/localization_worlds.hpp"
#include "botlab/common/map_file.hpp"
#include "sim/lib/noise_presets.hpp"
#include "sim/node/message_observer.hpp"

namespace {

using botlab::sim::experiments::ExperimentOutput;
using botlab::sim::experiments::RunSetup;

}  // namespace

// global-localization's default worlds: the BotLab arenas from the shared data (when present)
// and two of the project's mazes, relative to the working directory (the project root).
std::vector<std::string> default_localization_worlds() {
  const char* env = std::getenv("BOTLAB_SHARED_DATA");
  const std::filesystem::path shared = env ? env : "../shared/data";
  std::vector<std::string> worlds;
  for (const char* name : {"obstacle_slam_10mx10m_5cm.map", "convex_10mx10m_5cm.map"}) {
    const std::filesystem::path p = shared / "botlab" / "maps" / name;
    if (std::filesystem::exists(p)) {
      worlds.push_back(p.string());
    } else {
      std::fprintf(stderr, "botlab-sim-experiment: %s not found (set BOTLAB_SHARED_DATA), skipped\n", p.c_str());
    }
  }
  for (const char* p : {"data/worlds/mazes/maze_7x7_0p5m.map", "data/worlds/mazes/maze_8x6_0p45m.map"}) {
    worlds.push_back(p);
  }
  return worlds;
}

namespace {

namespace ex = botlab::sim::experiments;

// The command line besides the experiments' own options.
struct CommandLine {
  std::string name;
  std::string out_dir;
  std::string noise = "realistic";
  uint64_t seed = 1;
  std::vector<std::string> maze_specs;  // global-localization --maze
  bool symmetric_room = false;          // global-localization --symmetric-room
};

void add_common_options(CLI::App& app, const std::vector<std::string>& names, CommandLine& cl) {
  app.add_option("experiment", cl.name, "Experiment")->required()->check(CLI::IsMember(names));
  app.add_option("--out-dir", cl.out_dir, "Directory for the outputs (created)")->required();
  app.add_option("--seed", cl.seed, "Seed of every noise source")->capture_default_str();
  app.add_option("--noise", cl.noise, "Noise preset (sim/lib/noise_presets.hpp)")
      ->capture_default_str()
      ->check(CLI::IsMember({"ideal", "realistic"}));
}

// global-localization: the worlds and the trials.
void add_localization_run_options(CLI::App& app, ex::GlobalLocalizationExperimentOptions& localization,
                                  CommandLine& cl) {
  app.add_option("--world", localization.world_paths,
                 "global-localization: a world .map (repeat; default: obstacle_slam and convex from the shared "
                 "data, the 7x7 and 8x6 mazes)")
      ->check(CLI::ExistingFile)
      ->group("global-localization");
  app.add_option("--maze", cl.maze_specs,
                 "global-localization: a generated maze world, COLUMNSxROWS:CORRIDOR_M:SEED[:LOOP_FRACTION] (repeat; "
                 "written to OUT_DIR/worlds/NAME.map and added to the worlds)")
      ->group("global-localization");
  app.add_flag("--symmetric-room", cl.symmetric_room,
               "global-localization: add the room mirror-symmetric about both axes (every pose has a twin)")
      ->group("global-localization");
  app.add_option("--trials", localization.trials_per_world, "global-localization: random starts per world")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group("global-localization");
  app.add_option(
         "--first-trial", localization.first_trial,
         "global-localization: index of the first trial (trial t of world w has seed SEED * 1000003 + w * 1000 + t)")
      ->check(CLI::Range(0, 999))
      ->capture_default_str()
      ->group("global-localization");
  app.add_option("--duration", localization.duration_s, "global-localization: simulated seconds per trial")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group("global-localization");
}

// global-localization: the filter, the records and active disambiguation.
void add_localization_filter_options(CLI::App& app, ex::GlobalLocalizationExperimentOptions& localization) {
  botlab::slam::SlamOptions& gl = localization.slam;
  app.add_option("--global-particles", gl.global.initial_particles,
                 "global-localization: particles of the initial spread")
      ->capture_default_str()
      ->group("global-localization");
  app.add_option("--num-particles", gl.filter.num_particles, "global-localization: least particles (KLD-sampling)")
      ->capture_default_str()
      ->group("global-localization");
  app.add_option("--global-min-ess", gl.global.min_effective_particles, "global-localization: tempering's ESS target")
      ->capture_default_str()
      ->group("global-localization");
  app.add_option("--global-max-ess-fraction", gl.global.max_ess_fraction, "global-localization: tempering's ESS cap")
      ->capture_default_str()
      ->group("global-localization");
  app.add_flag("--all-records", localization.all_records, "global-localization: per-scan CSV rows of every trial")
      ->group("global-localization");
  app.add_flag("--disambiguate", localization.disambiguate,
               "global-localization: while SLAM is ambiguous, drive to where the look-alike places' expected scans "
               "differ most (active disambiguation)")
      ->group("global-localization");
  app.add_option("--viewpoint-max-travel", localization.viewpoint.max_travel_m,
                 "global-localization --disambiguate: viewpoints within this path length [m]")
      ->capture_default_str()
      ->group("global-localization");
  app.add_option(
         "--viewpoint-radius", localization.viewpoint.robot_radius_m,
         "global-localization --disambiguate: viewpoints and their paths this clear of walls at every place [m]")
      ->capture_default_str()
      ->group("global-localization");
  app.add_option("--viewpoint-min-difference", localization.viewpoint.min_difference,
                 "global-localization --disambiguate: a useful viewpoint: this fraction of the expected rays differ")
      ->capture_default_str()
      ->group("global-localization");
  app.add_option("--roughen-xy", gl.global.roughen_xy_m, "global-localization: roughening [m]")
      ->capture_default_str()
      ->group("global-localization");
  app.add_option("--roughen-theta", gl.global.roughen_theta_rad, "global-localization: roughening [rad]")
      ->capture_default_str()
      ->group("global-localization");
  app.add_option("--look-alike-evidence", gl.hypotheses.look_alikes.distinct_evidence_nats,
                 "global-localization: a look-alike is told apart when the recent scans' tempered log-likelihood there "
                 "is this far below the winner's [nats] (0: never), unless the filter believed in it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group("global-localization");
  app.add_option("--look-alike-min-deficit", gl.hypotheses.look_alikes.distinct_min_mean_deficit,
                 "global-localization: ... and its score at least this far below (log-likelihood per endpoint)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group("global-localization");
}

// global-localization's worlds: the generated ones (--maze, --symmetric-room), written to
// OUT_DIR/worlds, after those given (--world), or the default worlds when neither was given.
void choose_localization_worlds(const CommandLine& cl, ex::GlobalLocalizationExperimentOptions& localization) {
  std::vector<ex::LocalizationWorld> generated;
  for (const std::string& spec : cl.maze_specs) generated.push_back(ex::generated_maze(spec));
  if (cl.symmetric_room) generated.push_back(ex::symmetric_room());
  if (cl.name == "global-localization" && localization.world_paths.empty() && generated.empty()) {
    localization.world_paths = default_localization_worlds();
  }
  for (const ex::LocalizationWorld& w : generated) {
    const std::filesystem::path dir = std::filesystem::path(cl.out_dir) / "worlds";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / (w.name + ".map")).string();
    botlab::write_map_file(w.grid, path);
    std::printf("%s: %s\n", path.c_str(), w.description.c_str());
    localization.world_paths.push_back(path);
  }
}

// Runs the experiment with its main run logged to STEM.log; writes STEM*.csv and STEM.json and
// prints the summary. Returns the exit status: 0, or 2 when the run's claim does not hold.
int run_and_write(const std::function<ExperimentOutput(const RunSetup&)>& experiment, const CommandLine& cl) {
  const std::string stem = (std::filesystem::path(cl.out_dir) / cl.name).string();
  RunSetup setup;
  setup.seed = cl.seed;
  setup.noise = *botlab::sim::parse_noise_preset(cl.noise);
  botlab::LogWriter writer(stem + ".log");
  botlab::sim::MessageObserver log(botlab::sim::log_publisher(writer));
  setup.observers.push_back(&log);
  const ExperimentOutput out = experiment(setup);
  writer.flush();
  for (const auto& [suffix, table] : out.tables) table.write(stem + suffix + ".csv");
  nlohmann::json json = out.numbers;
  json["experiment"] = cl.name;
  json["seed"] = cl.seed;
  json["noise"] = cl.noise;
  std::ofstream(stem + ".json") << json.dump(2) << '\n';
  std::printf("%s\n", out.summary.c_str());
  std::printf("wrote %s.log, %s.json and %zu CSV files\n", stem.c_str(), stem.c_str(), out.tables.size());
  return out.claims_hold ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  ex::GlobalLocalizationExperimentOptions localization = ex::default_global_localization_experiment();
  const std::map<std::string, std::function<ExperimentOutput(const RunSetup&)>> experiments = {
      {"calibration", ex::calibration_output},
      {"wheel-steps", ex::wheel_steps_output},
      {"odometry-rectangle", ex::odometry_rectangle_output},
      {"gyrodometry", ex::gyrodometry_output},
      {"body-steps", ex::body_steps_output},
      {"rtr-square", ex::rtr_square_output},
      {"global-localization",
       [&localization](const RunSetup& s) { return ex::global_localization_output(s, localization); }},
  };
  CLI::App app{
      "botlab-sim-experiment: run one of the report's experiments on the simulator; "
      "writes NAME.log, NAME*.csv and NAME.json into --out-dir"};
  CommandLine cl;
  std::vector<std::string> names;
  for (const auto& e : experiments) names.push_back(e.first);
  add_common_options(app, names, cl);
  add_localization_run_options(app, localization, cl);
  add_localization_filter_options(app, localization);
  CLI11_PARSE(app, argc, argv);
  botlab::slam::SlamOptions& gl = localization.slam;
  gl.filter.kld.max_particles = std::max(gl.filter.kld.max_particles, gl.global.initial_particles);
  try {
    std::filesystem::create_directories(cl.out_dir);
    choose_localization_worlds(cl, localization);
    return run_and_write(experiments.at(cl.name), cl);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "botlab-sim-experiment: error: %s\n", e.what());
    return 1;
  }
}
