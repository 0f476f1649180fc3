#include "botlab/nodes/log_runner.hpp"

#include <set>

namespace botlab {

LogRunResult run_log(const std::string& path, Node& node, const LogRunHooks& hooks) {
  const std::vector<std::string> inputs = node.input_channels();
  const std::set<std::string> wanted(inputs.begin(), inputs.end());
  LogReader reader(path);
  LogRunResult result;
  std::size_t problems_reported = 0;
  auto report_problems = [&] {
    for (; problems_reported < reader.problems().size(); ++problems_reported) {
      if (hooks.problem) hooks.problem(reader.problems()[problems_reported]);
    }
  };
  while (auto event = reader.next()) {
    report_problems();
    ++result.events;
    result.last_timestamp_us = event->timestamp_us;
    if (hooks.event) hooks.event(*event);
    if (wanted.count(event->channel)) {
      ++result.handled;
      std::vector<NodeMessage> out = node.handle(event->channel, event->data, event->timestamp_us);
      if (hooks.outputs) hooks.outputs(event->timestamp_us, out);
    }
    if (hooks.progress) hooks.progress(reader.bytes_consumed(), reader.file_size());
  }
  report_problems();
  std::vector<NodeMessage> out = node.finish();
  if (hooks.outputs) hooks.outputs(result.last_timestamp_us, out);
  result.problems = reader.problems();
  return result;
}

}  // namespace botlab
