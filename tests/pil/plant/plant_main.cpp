// mbot-pil-plant: the simulator's robot as the PIL harness's plant, stepped over stdin/stdout in
// lock-step with the emulated firmware. Protocol: plant_protocol.hpp. Options: --seed (every
// noise stream, as botlab-sim --seed) and --noise (botlab-sim's presets; default realistic, the
// simulator's default robot); --world W.map --start x,y,theta put the robot in a world (its
// walls stop it; truth in the world's frame) instead of on open floor (botlab twin).
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "plant_protocol.hpp"
#include "robot_plant.hpp"
#include "sim/lib/noise_presets.hpp"

namespace {

void reply(const std::string& line) {
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mbot-pil-plant: the simulated MBot (motors, slip, body, encoders, IMU) stepped by "
      "the PIL harness over stdin/stdout (tests/pil/plant/plant_protocol.hpp)"};
  botlab::sim::SimOptions options;
  std::string noise = "realistic";
  app.add_option("--seed", options.seed, "Seed of every noise stream")->capture_default_str();
  app.add_option("--noise", noise, "Noise preset: ideal or realistic")
      ->capture_default_str()
      ->check(CLI::IsMember({"ideal", "realistic"}));
  std::string world_path;
  std::vector<double> start;
  app.add_option("--world", world_path, "World: a BotLab .map (default: open floor)")->check(CLI::ExistingFile);
  app.add_option("--start", start, "Start pose x,y,theta in the world [m, m, rad]")->delimiter(',')->expected(3);
  CLI11_PARSE(app, argc, argv);
  botlab::sim::apply_noise_preset(*botlab::sim::parse_noise_preset(noise), options);
  if (!start.empty()) options.start_pose = botlab::Pose2{start[0], start[1], start[2]};

  try {
    botlab::pil::RobotPlant plant =
        world_path.empty() ? botlab::pil::RobotPlant(options)
                           : botlab::pil::RobotPlant(options, botlab::sim::World::from_map_file(world_path));
    reply(botlab::pil::format_hello({options.seed, noise, options.encoders.ticks_per_wheel_rev(),
                                     botlab::sim::kNominalWheelRadiusM, botlab::sim::kNominalTrackWidthM,
                                     options.motors.left, options.motors.right}));
    std::string line;
    while (std::getline(std::cin, line)) {
      std::string error;
      const auto request = botlab::pil::parse_request(line, &error);
      if (!request) {
        reply("error " + error);
        return 2;
      }
      switch (request->kind) {
        case botlab::pil::RequestKind::kStep: {
          const auto& edges = plant.step(request->dt_us, request->m0_duty, request->m1_duty);
          reply(botlab::pil::format_edges(plant.now_us(), edges));
          break;
        }
        case botlab::pil::RequestKind::kImu: reply(botlab::pil::format_imu(plant.read_imu())); break;
        case botlab::pil::RequestKind::kTruth: reply(botlab::pil::format_truth(plant.truth())); break;
        case botlab::pil::RequestKind::kQuit: return 0;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "mbot-pil-plant: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
