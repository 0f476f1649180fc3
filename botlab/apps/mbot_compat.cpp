// mbot_compat: translates between the current MBot's messages (mbot_lcm_msgs: MBOT_ODOMETRY,
// MBOT_VEL_CMD, the 3-slot MBOT_ENCODERS, the new MBOT_IMU layout, ...) and BotLab's, live on an
// LCM or offline on a log. The rules are botlab/compat's (README there); this program is the
// LCM edge: MbotCompatNode behind the node layer's LcmNodeAdapter or log runner.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "botlab/compat/channel_map.hpp"
#include "botlab/messages/lcm_delivery.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/nodes/lcm_node_adapter.hpp"
#include "botlab/nodes/log_runner.hpp"
#include "botlab/nodes/mbot_compat_node.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

void print_channel_table() {
  std::printf("%-20s %-24s %-20s %-22s %s\n", "current MBot", "type", "BotLab", "type", "how");
  for (const botlab::compat::ChannelPair& p : botlab::compat::channel_pairs()) {
    std::printf("%-20s %-24s %-20s %-22s %s%s%s\n", p.mbot_channel.c_str(), p.mbot_type.c_str(),
                p.botlab_channel.c_str(), p.botlab_type.c_str(), botlab::compat::to_string(p.correspondence),
                p.note.empty() ? "" : ": ", p.note.c_str());
  }
}

void print_summary(const botlab::MbotCompatNode& node) {
  const botlab::CompatNodeCounters& c = node.counters();
  std::fprintf(stderr, "mbot_compat: %llu received, %llu own echoes dropped, %llu of other types\n",
               static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.echoes_dropped),
               static_cast<unsigned long long>(c.other_types));
  for (const botlab::CompatRouteStats& s : node.routes()) {
    std::fprintf(stderr, "  %s %s -> %s %s: %llu translated (%llu with a note), %llu refused, %llu undecodable%s%s\n",
                 s.from_channel.c_str(), s.from_type.c_str(), s.to_channel.c_str(), s.to_type.c_str(),
                 static_cast<unsigned long long>(s.translated), static_cast<unsigned long long>(s.lossy),
                 static_cast<unsigned long long>(s.refused), static_cast<unsigned long long>(s.undecodable),
                 s.last_note.empty() ? "" : "; last note: ", s.last_note.c_str());
  }
}

uint64_t total_translated(const botlab::MbotCompatNode& node) {
  uint64_t n = 0;
  for (const auto& s : node.routes()) n += s.translated;
  return n;
}

// The command line: the node's options and the program's own.
struct CompatProgramOptions {
  botlab::MbotCompatNodeOptions node;
  std::string lcm_url, to = "both", imu_angles = "auto", log_in, log_out;
  std::vector<int> polarity{1, 1, 1};
  bool list = false;
  double status_period_s = 5.0;
};

void add_options(CLI::App& app, CompatProgramOptions& p) {
  botlab::MbotCompatNodeOptions& o = p.node;
  app.set_config("--config", "", "TOML/INI file with any of these options; unknown keys are errors");
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.add_option("--lcm-url", p.lcm_url, "LCM URL (default: LCM's own default, udpm multicast)");
  app.add_option("--to", p.to, "Direction: botlab (current MBot -> BotLab), mbot (BotLab -> current MBot) or both")
      ->check(CLI::IsMember({"botlab", "mbot", "both"}))
      ->capture_default_str();
  app.add_option("--left-slot", o.translation.left_motor_slot, "Control-board motor slot of the left wheel")
      ->check(CLI::Range(0, 2))
      ->capture_default_str();
  app.add_option("--right-slot", o.translation.right_motor_slot, "Control-board motor slot of the right wheel")
      ->check(CLI::Range(0, 2))
      ->capture_default_str();
  app.add_option("--encoder-polarity", p.polarity,
                 "The robot's encoder polarity per slot as its firmware prints at boot (\"Encoder Polarity: a b c\")")
      ->expected(3)
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--imu-angles", p.imu_angles,
                 "BotLab's tb_angles from the current IMU: auto (the quaternion when it is a unit one, else "
                 "angles_rpy), quaternion or rpy")
      ->check(CLI::IsMember({"auto", "quaternion", "rpy"}))
      ->capture_default_str();
  app.add_option("--team-number", o.translation.team_number, "team_number of translated BotLab exploration_status_t")
      ->capture_default_str();
  app.add_option("--log", p.log_in, "Translate this LCM log offline instead of running live (needs --out)");
  app.add_option("--out", p.log_out, "With --log: write every input event and, after each, its translations here");
  app.add_option("--status-period", p.status_period_s, "Live: seconds between status lines (0: none)")
      ->capture_default_str();
  app.add_flag("--list", p.list, "Print which channel corresponds to which, and how, then exit");
}

// After parsing: the node's options from the command line's words. Throws std::invalid_argument.
void resolve(CompatProgramOptions& p) {
  botlab::MbotCompatNodeOptions& o = p.node;
  o.to = botlab::parse_compat_direction(p.to);
  o.translation.imu_angles = p.imu_angles == "quaternion" ? botlab::compat::ImuAnglesSource::kQuaternion
                             : p.imu_angles == "rpy"      ? botlab::compat::ImuAnglesSource::kRpy
                                                          : botlab::compat::ImuAnglesSource::kAuto;
  for (std::size_t i = 0; i < 3; ++i) o.translation.encoder_polarity[i] = p.polarity.at(i);
}

// Offline: every event of --log and, after each, its translations, into --out.
void run_offline(const CompatProgramOptions& p, botlab::MbotCompatNode& node) {
  if (p.log_in.empty() || p.log_out.empty()) throw std::invalid_argument("--log and --out go together");
  botlab::LogWriter writer(p.log_out);
  botlab::LogRunHooks hooks;
  hooks.event = [&](const botlab::LogEvent& e) { writer.write(e.timestamp_us, e.channel, e.data); };
  hooks.outputs = [&](botlab::TimestampUs t, const std::vector<botlab::NodeMessage>& out) {
    for (const auto& m : out) writer.write(t, m.channel, m.data);
  };
  hooks.problem = [&](const botlab::LogProblem& problem) {
    std::fprintf(stderr, "mbot_compat: %s: %s\n", p.log_in.c_str(), botlab::describe(problem).c_str());
  };
  const botlab::LogRunResult r = botlab::run_log(p.log_in, node, hooks);
  writer.flush();
  std::fprintf(stderr, "mbot_compat: %s -> %s: %llu events, %llu translations added (--to %s)\n", p.log_in.c_str(),
               p.log_out.c_str(), static_cast<unsigned long long>(r.events),
               static_cast<unsigned long long>(total_translated(node)), botlab::to_string(p.node.to));
  print_summary(node);
}

// Live: translates on the LCM until SIGINT or SIGTERM, a status line every status period.
void run_live(const CompatProgramOptions& p, botlab::MbotCompatNode& node) {
  lcm::LCM lcm(p.lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + p.lcm_url + "'");
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  {
    botlab::LcmNodeAdapter live(lcm, node);
    std::ostringstream channels;
    for (const auto& c : node.input_channels()) channels << " " << c;
    std::fprintf(stderr, "mbot_compat: --to %s, listening on%s\n", botlab::to_string(p.node.to),
                 channels.str().c_str());
    const auto start = std::chrono::steady_clock::now();
    auto next_status = start + std::chrono::duration<double>(p.status_period_s);
    const bool ok = botlab::spin_lcm(
        lcm, [] { return g_stop != 0; },
        [&] {
          const auto now = std::chrono::steady_clock::now();
          if (p.status_period_s <= 0 || now < next_status) return;
          next_status = now + std::chrono::duration<double>(p.status_period_s);
          const auto& c = node.counters();
          std::fprintf(stderr, "mbot_compat %.1f s | in %llu | translated %llu | own echoes %llu | other types %llu\n",
                       std::chrono::duration<double>(now - start).count(), static_cast<unsigned long long>(c.received),
                       static_cast<unsigned long long>(total_translated(node)),
                       static_cast<unsigned long long>(c.echoes_dropped),
                       static_cast<unsigned long long>(c.other_types));
        });
    print_summary(node);
    if (!ok) throw std::runtime_error("LCM handle failed");
  }
  const botlab::LcmDelivery delivery = botlab::finish_lcm_delivery(lcm);
  if (delivery.stream && !delivery.delivered)
    std::fprintf(stderr, "mbot_compat: warning: %s\n", delivery.problem.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mbot_compat: the current MBot's messages (mbot_lcm_msgs) <-> BotLab's, live on LCM or on a log"};
  CompatProgramOptions options;
  add_options(app, options);
  CLI11_PARSE(app, argc, argv);

  if (options.list) {
    print_channel_table();
    return 0;
  }
  try {
    resolve(options);
    botlab::MbotCompatNode node(options.node);  // checks the options
    if (!options.log_in.empty() || !options.log_out.empty()) {
      run_offline(options, node);
    } else {
      run_live(options, node);
    }
  } catch (const std::exception& e) {
    std::cerr << "mbot_compat: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
