// mbot-pil-sil-drive: the simulator's own run of what a PIL scenario does, its reference.
// botlab::sim::Simulation (the same motor, slip, body, encoder and IMU models and seeding as the
// plant, with the firmware's drive loop linked in as software in the loop) on the plant's open
// floor.
//   --segment v,w,s ...: the velocity commands a PIL scenario sends, each segment's command
//     repeated every --command-period-s from --start-s on. Compares the firmware's odometry with
//     the ground truth at every 10 ms tick, as the PIL odometry scenario does, and prints
//       sil max_position_error_m=<e> max_heading_error_rad=<e> final_position_error_m=<e>
//           final_heading_error_rad=<e> path_m=<distance driven>             (one line)
//   --calibrate: starts the firmware's calibration mode at --start-s (its own sweep parameters)
//     and runs until the sweep ends; prints
//       sil state=<done|failed|aborted> left_fit=<fs>,<fi>,<bs>,<bi> right_fit=<same>
//     (forward slope, intercept, backward slope, intercept, as the PIL plant's hello line).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "botlab/common/pose2.hpp"
#include "open_floor.hpp"
#include "sim/lib/noise_presets.hpp"
#include "sim/lib/simulation.hpp"

namespace {

using botlab::Pose2;
using botlab::TimestampUs;

class ErrorTracker : public botlab::sim::SimObserver {
 public:
  void on_odometry(TimestampUs t_us, const Pose2& pose) override { odometry_[t_us] = pose; }
  void on_true_pose(const botlab::StampedPose2& truth) override {
    if (have_truth_) path_m_ += std::hypot(truth.pose.x - last_.x, truth.pose.y - last_.y);
    last_ = truth.pose;
    have_truth_ = true;
    const auto it = odometry_.find(truth.utime);
    if (it == odometry_.end()) return;
    position_m_ = std::hypot(it->second.x - truth.pose.x, it->second.y - truth.pose.y);
    heading_rad_ = std::abs(botlab::wrap_angle(it->second.theta - truth.pose.theta));
    max_position_m_ = std::max(max_position_m_, position_m_);
    max_heading_rad_ = std::max(max_heading_rad_, heading_rad_);
    odometry_.erase(odometry_.begin(), std::next(it));
  }
  void print() const {
    std::printf(
        "sil max_position_error_m=%.9g max_heading_error_rad=%.9g "
        "final_position_error_m=%.9g final_heading_error_rad=%.9g path_m=%.9g\n",
        max_position_m_, max_heading_rad_, position_m_, heading_rad_, path_m_);
  }

 private:
  std::map<TimestampUs, Pose2> odometry_;
  Pose2 last_;
  bool have_truth_ = false;
  double path_m_ = 0.0;
  double position_m_ = 0.0;
  double heading_rad_ = 0.0;
  double max_position_m_ = 0.0;
  double max_heading_rad_ = 0.0;
};

std::string fit_text(const mbot_wheel_calib_t& w) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g", w.forward.slope, w.forward.intercept_mps, w.backward.slope,
                w.backward.intercept_mps);
  return buf;
}

int run_calibration(const botlab::sim::SimOptions& options, double start_s) {
  try {
    const botlab::sim::World world = botlab::pil::open_floor_world();
    botlab::sim::CommandList source({botlab::sim::MotorCommand::calibration_run(botlab::seconds_to_us(start_s))});
    botlab::sim::Simulation sim(world, options, source);
    const TimestampUs limit_us = botlab::seconds_to_us(start_s + 60.0);
    auto state = [&] { return sim.firmware().calibration_sweep().state; };
    while (sim.now_us() < limit_us &&
           (sim.now_us() <= botlab::seconds_to_us(start_s) || state() == MBOT_CALIB_SWEEP_RUNNING)) {
      sim.run_until(sim.now_us() + 10000);
    }
    const mbot_calib_sweep_t& sweep = sim.firmware().calibration_sweep();
    const char* name = sweep.state == MBOT_CALIB_SWEEP_DONE     ? "done"
                       : sweep.state == MBOT_CALIB_SWEEP_FAILED ? "failed"
                                                                : "aborted";
    std::printf("sil state=%s left_fit=%s right_fit=%s\n", name, fit_text(sweep.result.left).c_str(),
                fit_text(sweep.result.right).c_str());
    return sweep.state == MBOT_CALIB_SWEEP_DONE ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mbot-pil-sil-drive: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mbot-pil-sil-drive: the simulator's software-in-the-loop run of a PIL drive "
      "script; prints its odometry error against the ground truth"};
  botlab::sim::SimOptions options;
  std::string noise = "realistic";
  std::vector<std::string> segment_texts;
  double start_s = 0.1;
  double period_s = 0.1;
  app.add_option("--seed", options.seed, "Seed of every noise stream")->capture_default_str();
  app.add_option("--noise", noise, "Noise preset: ideal or realistic")
      ->capture_default_str()
      ->check(CLI::IsMember({"ideal", "realistic"}));
  bool calibrate = false;
  auto* segments = app.add_option("--segment", segment_texts, "v_mps,w_radps,seconds (repeat, in order)");
  app.add_flag("--calibrate", calibrate, "Run the firmware's calibration sweep instead")->excludes(segments);
  app.add_option("--start-s", start_s, "Time of the first command")->capture_default_str();
  app.add_option("--command-period-s", period_s, "Seconds between commands")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  botlab::sim::apply_noise_preset(*botlab::sim::parse_noise_preset(noise), options);
  options.lidar.enabled = false;

  if (calibrate) return run_calibration(options, start_s);
  if (segment_texts.empty()) {
    std::fprintf(stderr, "mbot-pil-sil-drive: --segment or --calibrate is required\n");
    return 2;
  }

  std::vector<botlab::sim::MotorCommand> commands;
  double t_s = start_s;
  for (const std::string& text : segment_texts) {
    std::istringstream in(text);
    double v = 0.0;
    double w = 0.0;
    double seconds = 0.0;
    char c1 = 0;
    char c2 = 0;
    if (!(in >> v >> c1 >> w >> c2 >> seconds) || c1 != ',' || c2 != ',' || seconds <= 0.0) {
      std::fprintf(stderr, "mbot-pil-sil-drive: bad segment %s (v,w,seconds)\n", text.c_str());
      return 2;
    }
    const long count = std::lround(seconds / period_s);
    for (long i = 0; i < count; ++i, t_s += period_s) {
      commands.push_back(botlab::sim::MotorCommand::body_velocity(botlab::seconds_to_us(t_s), v, w));
    }
  }
  try {
    const botlab::sim::World world = botlab::pil::open_floor_world();
    botlab::sim::CommandList source(commands);
    botlab::sim::Simulation sim(world, options, source);
    ErrorTracker tracker;
    sim.add_observer(tracker);
    sim.run_until(botlab::seconds_to_us(t_s));
    tracker.print();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mbot-pil-sil-drive: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
