// botlab-sim: the simulated MBot. Runs a world, the robot and the firmware control core on a
// simulated clock, takes velocity commands from a log, a built-in script or a live LCM, and
// writes what the robot publishes to an LCM log or a live LCM. See sim/README.md.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "botlab/messages/channels.hpp"
#include "botlab/messages/log_file.hpp"
#include "sim/app/cli_options.hpp"
#include "sim/app/run_control.hpp"
#include "sim/lib/rtr_source.hpp"
#include "sim/lib/scripts.hpp"
#include "sim/lib/simulation.hpp"
#include "sim/lib/waypoints_file.hpp"
#include "sim/lib/world.hpp"
#include "sim/node/command_log.hpp"
#include "sim/node/lcm_command_source.hpp"
#include "sim/node/message_observer.hpp"

namespace botlab::sim {
namespace {

constexpr TimestampUs kChunkUs = 10000;  // pacing and progress granularity: 10 ms simulated

// Remembers the latest odometry for the summary.
class LastOdometry : public SimObserver {
 public:
  void on_odometry(TimestampUs, const Pose2& pose) override { pose_ = pose; }
  const Pose2& pose() const { return pose_; }

 private:
  Pose2 pose_;
};

struct CommandSetup {
  std::unique_ptr<CommandSource> source;
  const LcmCommandSource* live = nullptr;  // the source, when commands come from a live LCM
  RtrCommandSource* rtr = nullptr;         // the source, when the RTR controller drives
};

std::unique_ptr<RtrCommandSource> make_rtr_source(const CliSettings& s) {
  std::vector<Pose2> path = s.rtr_waypoints_path.empty() ? square_waypoints(s.rtr_square_side_m, s.rtr_laps)
                                                         : read_waypoints_file(s.rtr_waypoints_path);
  RtrSourceOptions o;
  o.pose_source = s.rtr_pose == "true" ? RtrPoseSource::kTruePose : RtrPoseSource::kOdometry;
  o.start_pose = s.sim.start_pose;
  o.controller = s.rtr;
  return std::make_unique<RtrCommandSource>(std::move(path), o);
}

CommandSetup make_command_source(const CliSettings& s, lcm::LCM* lcm) {
  CommandSetup setup;
  if (!s.cmd_log_path.empty()) {
    CommandLog log = read_command_log(s.cmd_log_path);
    if (!s.quiet) {
      for (const std::string& p : log.problems) {
        std::fprintf(stderr, "botlab-sim: warning: %s: %s\n", s.cmd_log_path.c_str(), p.c_str());
      }
      if (log.undecodable > 0) {
        std::fprintf(stderr, "botlab-sim: warning: %s: %llu %s events do not decode\n", s.cmd_log_path.c_str(),
                     static_cast<unsigned long long>(log.undecodable), channels::kMotorCommand);
      }
    }
    setup.source = std::make_unique<CommandList>(std::move(log.commands));
  } else if (s.rtr_square_side_m > 0.0 || !s.rtr_waypoints_path.empty()) {
    auto rtr = make_rtr_source(s);
    setup.rtr = rtr.get();
    setup.source = std::move(rtr);
  } else if (s.script == "square") {
    setup.source = std::make_unique<CommandList>(square_script(s.square));
  } else if (!s.constant.empty()) {
    setup.source =
        std::make_unique<CommandList>(constant_script(s.constant[0], s.constant[1], s.duration_s, s.command_rate_hz));
  } else if (lcm != nullptr) {
    auto live = std::make_unique<LcmCommandSource>(*lcm, channels::kMotorCommand);
    setup.live = live.get();
    setup.source = std::move(live);
  } else {
    throw std::invalid_argument(
        "no command source: give --cmd-log, --script, --constant, --rtr-square, "
        "--rtr-waypoints or --lcm-url");
  }
  return setup;
}

void print_summary(const Simulation& sim, const LastOdometry& odometry, const CommandSetup& commands, double wall_s) {
  const LcmCommandSource* live = commands.live;
  const SimStats& st = sim.stats();
  const double sim_s = us_to_seconds(sim.now_us());
  std::fprintf(stderr, "botlab-sim: %.2f s simulated in %.2f s wall (%.0fx real time)\n", sim_s, wall_s,
               wall_s > 0.0 ? sim_s / wall_s : 0.0);
  std::fprintf(stderr,
               "botlab-sim: commands accepted %llu, ignored (non-finite or absurd) %llu; "
               "watchdog stops %llu; collisions %llu (%.3f s in contact); lidar scans %llu\n",
               static_cast<unsigned long long>(st.firmware.commands_accepted),
               static_cast<unsigned long long>(st.firmware.commands_rejected),
               static_cast<unsigned long long>(st.firmware.watchdog_stops),
               static_cast<unsigned long long>(st.collisions),
               static_cast<double>(st.contact_steps) / sim.options().physics_rate_hz,
               static_cast<unsigned long long>(st.lidar_scans));
  std::fprintf(stderr, "botlab-sim: gyrodometry took the gyro's heading on %llu of %llu loops\n",
               static_cast<unsigned long long>(st.firmware.gyro_heading_ticks),
               static_cast<unsigned long long>(st.firmware.ticks));
  if (live != nullptr && live->undecodable() > 0) {
    std::fprintf(stderr, "botlab-sim: warning: %llu %s messages did not decode\n",
                 static_cast<unsigned long long>(live->undecodable()), channels::kMotorCommand);
  }
  if (commands.rtr != nullptr) {
    const RtrController& c = commands.rtr->controller();
    if (const auto done_us = commands.rtr->done_at_us()) {
      std::fprintf(stderr, "botlab-sim: RTR path of %zu waypoints done at %.2f s\n", c.num_waypoints(),
                   us_to_seconds(*done_us));
    } else {
      std::fprintf(stderr, "botlab-sim: RTR path not done: %s, waypoint %zu of %zu\n", to_string(c.phase()),
                   c.target_index() + 1, c.num_waypoints());
    }
  }
  const Pose2& t = sim.true_pose();
  const Pose2& o = odometry.pose();
  std::fprintf(stderr, "botlab-sim: final true pose (%.3f, %.3f, %.3f), odometry (%.3f, %.3f, %.3f)\n", t.x, t.y,
               t.theta, o.x, o.y, o.theta);
}

int run(const CliSettings& s) {
  const World world = World::from_map_file(s.world_path);
  if (s.out_path.empty() && s.lcm_url.empty()) {
    throw std::invalid_argument("nothing to write to: give --out FILE.log and/or --lcm-url URL");
  }
  std::optional<lcm::LCM> lcm;
  if (!s.lcm_url.empty()) {
    lcm.emplace(s.lcm_url);
    if (!lcm->good()) throw std::runtime_error("cannot open LCM at " + s.lcm_url);
  }
  CommandSetup commands = make_command_source(s, lcm ? &*lcm : nullptr);
  Simulation sim(world, s.sim, *commands.source);

  std::optional<LogWriter> writer;
  std::optional<MessageObserver> log_out;
  if (!s.out_path.empty()) {
    writer.emplace(s.out_path);
    log_out.emplace(log_publisher(*writer));
    sim.add_observer(*log_out);
  }
  std::optional<MessageObserver> live_out;
  if (lcm) {
    // Commands taken from this LCM are on it already; publishing them again would feed them back.
    live_out.emplace(lcm_publisher(*lcm),
                     commands.live != nullptr ? MessageObserver::Commands::kSkip : MessageObserver::Commands::kPublish);
    sim.add_observer(*live_out);
  }
  LastOdometry odometry;
  sim.add_observer(odometry);
  if (commands.rtr != nullptr) sim.add_observer(*commands.rtr);

  const double factor = s.real_time_factor_given ? s.real_time_factor : (commands.live != nullptr ? 1.0 : 0.0);
  RealTimePacer pacer(factor);
  const TimestampUs end_us = seconds_to_us(s.duration_s);
  ProgressLine progress(stderr, end_us, 2.0);
  while (sim.now_us() < end_us) {
    sim.run_until(std::min(sim.now_us() + kChunkUs, end_us));
    pacer.wait_until(sim.now_us());
    if (!s.quiet) progress.update(sim.now_us());
  }
  if (writer) writer->flush();
  if (!s.quiet) print_summary(sim, odometry, commands, progress.elapsed_wall_s());
  return 0;
}

}  // namespace
}  // namespace botlab::sim

int main(int argc, char** argv) {
  CLI::App app{
      "botlab-sim: simulated MBot (world, robot, sensors, firmware core) on a simulated "
      "clock; writes BotLab LCM channels to a log or a live LCM"};
  botlab::sim::CliSettings settings;
  botlab::sim::add_options(app, settings);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    botlab::sim::finish(app, settings);
    return botlab::sim::run(settings);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "botlab-sim: error: %s\n", e.what());
    return 1;
  }
}
