#include "botlab/foxglove/mcap_export.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

extern char** environ;

namespace botlab {

std::string foxglove_python() {
  if (const char* env = std::getenv("BOTLAB_PYTHON")) return env;
  return BOTLAB_VENV_PYTHON;
}

namespace {

int run(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0)
    throw std::runtime_error("cannot start " + argv[0]);
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) throw std::runtime_error("lost " + argv[0]);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

McapExportResult export_mcap(const McapExportOptions& o) {
  namespace fs = std::filesystem;
  const std::string python = foxglove_python();
  if (!fs::exists(python))
    throw std::runtime_error("the Foxglove exporter's Python (" + python +
                             ") is missing: run scripts/setup.sh, which installs foxglove-sdk into .venv/");
  McapExportResult result;
  // One reader, one damage policy: a damaged log is exported from its well-formed events.
  std::string source = o.log_path;
  fs::path clean;
  {
    LogReader reader(o.log_path);
    std::vector<LogEvent> events;
    while (auto e = reader.next()) events.push_back(std::move(*e));
    result.problems = reader.problems();
    if (!result.problems.empty()) {
      clean = fs::temp_directory_path() / ("botlab_mcap_" + std::to_string(static_cast<long>(getpid())) + ".log");
      LogWriter writer(clean.string());
      for (const auto& e : events) writer.write(e.timestamp_us, e.channel, e.data);
      writer.flush();
      source = clean.string();
    }
  }
  std::vector<std::string> argv = {python,
                                   BOTLAB_FOXGLOVE_EXPORTER,
                                   "--lcm-python",
                                   BOTLAB_LCM_PYTHON_DIR,
                                   "--lidar-convention",
                                   o.lidar_convention,
                                   source,
                                   o.mcap_path};
  if (!o.report_path.empty()) {
    argv.push_back("--report");
    argv.push_back(o.report_path);
  }
  try {
    result.exit_code = run(argv);
  } catch (...) {
    if (!clean.empty()) fs::remove(clean);
    throw;
  }
  if (!clean.empty()) fs::remove(clean);
  return result;
}

}  // namespace botlab
