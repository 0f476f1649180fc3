#include "botlab/robot/robot_config.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include <toml++/toml.h>

#include "botlab/common/input_error.hpp"

namespace botlab::robot {

namespace {

// The executables' default names (the build's program names; lcm-logger is LCM's).
const std::map<std::string, std::string> kDefaultProgram = {{"logger", "lcm-logger"},
                                                            {"bridge", "mbot_bridge"},
                                                            {"lidar", "rplidar_driver"},
                                                            {"slam", "slam"},
                                                            {"motion_controller", "motion_controller"},
                                                            {"exploration", "exploration"},
                                                            {"compat", "mbot_compat"}};
// compat (a current MBot's messages <-> BotLab's) right after the logger, so that it stops after
// every program that publishes commands and the zero command before each stop reaches the robot.
const char* const kStartOrder[] = {"logger", "compat", "bridge", "lidar", "slam", "motion_controller", "exploration"};

std::string format_number(double v) {
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, v);
  return std::string(text, r.ptr);
}

// Reads one table's keys by name; whatever key has no reader is an error naming it.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string where, std::string source)
      : table_(table), where_(std::move(where)), source_(std::move(source)) {}

  [[noreturn]] void fail(const toml::node& node, const std::string& key, const std::string& what) const {
    throw InputError(source_, static_cast<int>(node.source().begin.line), where_ + key + ": " + what);
  }

  void on(const std::string& key, std::function<void(const toml::node&)> read) { readers_[key] = std::move(read); }

  void boolean(const std::string& key, bool& out) {
    on(key, [this, key, &out](const toml::node& n) {
      if (!n.is_boolean()) fail(n, key, "expected true or false");
      out = n.as_boolean()->get();
    });
  }
  void string(const std::string& key, std::string& out) {
    on(key, [this, key, &out](const toml::node& n) {
      if (!n.is_string()) fail(n, key, "expected a string");
      out = n.as_string()->get();
    });
  }
  void integer(const std::string& key, int& out, int64_t min, int64_t max) {
    on(key, [this, key, &out, min, max](const toml::node& n) {
      if (!n.is_integer()) fail(n, key, "expected an integer");
      const int64_t v = n.as_integer()->get();
      if (v < min || v > max) {
        fail(n, key,
             "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
                 std::to_string(v));
      }
      out = static_cast<int>(v);
    });
  }
  void number(const std::string& key, double& out, double min) {
    on(key, [this, key, &out, min](const toml::node& n) {
      double v = 0;
      if (n.is_integer())
        v = static_cast<double>(n.as_integer()->get());
      else if (n.is_floating_point())
        v = n.as_floating_point()->get();
      else
        fail(n, key, "expected a number");
      if (!std::isfinite(v) || v < min) fail(n, key, "expected a number >= " + format_number(min));
      out = v;
    });
  }

  // Runs the readers; an unknown key is an error listing the known ones.
  void read() const {
    for (auto&& [key, node] : table_) {
      const auto it = readers_.find(std::string(key.str()));
      if (it == readers_.end()) {
        std::string known;
        for (const auto& [name, reader] : readers_) known += (known.empty() ? "" : ", ") + name;
        throw InputError(source_, static_cast<int>(key.source().begin.line),
                         "unknown key '" + std::string(key.str()) + "'" +
                             (where_.empty() ? "" : " in [" + where_.substr(0, where_.size() - 1) + "]") +
                             " (expected one of: " + known + ")");
      }
      it->second(node);
    }
  }

 private:
  const toml::table& table_;
  std::string where_;  // "" at the top level, "bridge." in [bridge]
  std::string source_;
  std::map<std::string, std::function<void(const toml::node&)>> readers_;
};

// [NAME.options]: each key a long option of the program.
std::vector<std::string> option_words(const toml::node& node, const std::string& section, const std::string& source) {
  auto fail = [&](const toml::node& n, const std::string& what) {
    throw InputError(source, static_cast<int>(n.source().begin.line), section + ".options" + what);
  };
  if (!node.is_table()) fail(node, ": expected a table of the program's options");
  std::vector<std::string> words;
  auto scalar = [&](const toml::node& n, const std::string& key) -> std::string {
    if (n.is_string()) return n.as_string()->get();
    if (n.is_integer()) return std::to_string(n.as_integer()->get());
    if (n.is_floating_point()) return format_number(n.as_floating_point()->get());
    fail(n, "." + key + ": expected a string, a number, true/false or an array of numbers and strings");
    return {};
  };
  for (auto&& [key, value] : *node.as_table()) {
    const std::string name(key.str());
    if (name.empty() || name[0] == '-') fail(value, "." + name + ": write option names without the leading --");
    if (value.is_boolean()) {
      words.push_back((value.as_boolean()->get() ? "--" : "--no-") + name);
    } else if (value.is_array()) {
      words.push_back("--" + name);
      for (const auto& element : *value.as_array()) words.push_back(scalar(element, name));
    } else {
      words.push_back("--" + name);
      words.push_back(scalar(value, name));
    }
  }
  return words;
}

}  // namespace

const ProgramConfig& RobotConfig::program(const std::string& name) const {
  for (const auto& p : programs) {
    if (p.name == name) return p;
  }
  throw std::out_of_range("no program section '" + name + "'");
}

ProgramConfig& RobotConfig::program(const std::string& name) {
  return const_cast<ProgramConfig&>(static_cast<const RobotConfig&>(*this).program(name));
}

void RobotConfig::check() const {
  if (lcm_url.empty()) throw std::invalid_argument("lcm_url must not be empty");
  if (!(std::isfinite(status_period_s) && status_period_s > 0))
    throw std::invalid_argument("supervisor.status_period_s must be > 0");
  restart.check();
  for (const auto& p : programs) {
    if (p.program.empty()) throw std::invalid_argument(p.name + ".program must not be empty");
    if ((p.name == "bridge" || p.name == "lidar") && p.enabled && p.device.empty()) {
      throw std::invalid_argument(p.name + ".device must not be empty");
    }
    if (p.name == "lidar" && p.mode != "standard" && p.mode != "express") {
      throw std::invalid_argument("lidar.mode must be standard or express");
    }
    if (p.name == "logger" && p.enabled && p.file.empty()) throw std::invalid_argument("logger.file must not be empty");
  }
}

RobotConfig default_robot_config() {
  RobotConfig c;
  for (const char* name : kStartOrder) {
    ProgramConfig p;
    p.name = name;
    p.program = kDefaultProgram.at(name);
    p.enabled = !(p.name == "exploration" || p.name == "logger" || p.name == "compat");
    if (p.name == "bridge") {
      p.device = "/dev/mbot_lcm";
      p.baud = 921600;
    } else if (p.name == "lidar") {
      p.device = "/dev/rplidar";
      p.baud = 115200;
      p.mode = "standard";
    } else if (p.name == "logger") {
      p.file = "robot.lcmlog";
    }
    c.programs.push_back(p);
  }
  return c;
}

RobotConfig parse_robot_config(const std::string& text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(source_name, static_cast<int>(e.source().begin.line), std::string(e.description()));
  }
  RobotConfig c = default_robot_config();
  TableReader top(root, "", source_name);
  top.string("lcm_url", c.lcm_url);
  top.string("log_dir", c.log_dir);
  auto section = [&](const std::string& name, std::function<void(TableReader&)> keys) {
    top.on(name, [&, name, keys](const toml::node& n) {
      if (!n.is_table()) top.fail(n, name, "expected a table [" + name + "]");
      TableReader r(*n.as_table(), name + ".", source_name);
      keys(r);
      r.read();
    });
  };
  section("supervisor", [&](TableReader& r) {
    r.number("status_period_s", c.status_period_s, 0.01);
    r.integer("max_restarts", c.restart.max_restarts, 0, 1000);
    r.number("restart_delay_s", c.restart.restart_delay_s, 0.001);
    r.number("restart_delay_max_s", c.restart.restart_delay_max_s, 0.001);
    r.number("stable_after_s", c.restart.stable_after_s, 0.001);
    r.number("startup_grace_s", c.restart.startup_grace_s, 0.0);
    r.number("stop_timeout_s", c.restart.stop_timeout_s, 0.001);
  });
  for (ProgramConfig& p : c.programs) {
    section(p.name, [&](TableReader& r) {
      r.boolean("enabled", p.enabled);
      r.string("program", p.program);
      if (p.name == "bridge" || p.name == "lidar") {
        r.string("device", p.device);
        r.integer("baud", p.baud, 1, 4000000);
      }
      if (p.name == "lidar") r.string("mode", p.mode);
      if (p.name == "logger") r.string("file", p.file);
      r.on("options", [&](const toml::node& n) { p.options = option_words(n, p.name, source_name); });
    });
  }
  top.read();
  try {
    c.check();
  } catch (const std::invalid_argument& e) {
    throw InputError(source_name, 0, e.what());
  }
  return c;
}

RobotConfig read_robot_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the configuration file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_robot_config(text.str(), path);
}

std::vector<std::string> program_command(const RobotConfig& config, const ProgramConfig& p) {
  std::vector<std::string> argv{p.program};
  if (p.name == "logger") {
    // lcm-logger 1.3.1: `-l URL` is broken, `--lcm-url=URL` works (notes/platform.md).
    argv.push_back("--lcm-url=" + config.lcm_url);
  } else {
    argv.insert(argv.end(), {"--lcm-url", config.lcm_url});
  }
  if (p.name == "bridge" || p.name == "lidar") {
    argv.insert(argv.end(), {"--device", p.device, "--baud", std::to_string(p.baud)});
  }
  if (p.name == "lidar") argv.insert(argv.end(), {"--mode", p.mode});
  argv.insert(argv.end(), p.options.begin(), p.options.end());
  if (p.name == "logger") {
    const bool relative = !p.file.empty() && p.file[0] != '/';
    argv.push_back(relative && !config.log_dir.empty() ? config.log_dir + "/" + p.file : p.file);
  }
  return argv;
}

}  // namespace botlab::robot
