#include "sim/node/command_log.hpp"

#include <algorithm>
#include <optional>

#include "botlab/common/input_error.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "sim/node/sim_messages.hpp"

namespace botlab::sim {

CommandLog read_command_log(const std::string& path) {
  CommandLog out;
  LogReader reader(path);
  std::optional<TimestampUs> first_us;
  while (auto event = reader.next()) {
    if (!first_us) first_us = event->timestamp_us;
    if (event->channel != channels::kMotorCommand) continue;
    const auto msg = decode_message<lcmtypes::mbot_motor_command_t>(event->data);
    if (!msg) {
      ++out.undecodable;
      continue;
    }
    out.commands.push_back(from_motor_command_message(*msg, event->timestamp_us - *first_us));
  }
  for (const LogProblem& p : reader.problems()) out.problems.push_back(describe(p));
  if (out.commands.empty()) {
    throw InputError(path, 0, std::string("no decodable ") + channels::kMotorCommand + " message in the log");
  }
  std::stable_sort(out.commands.begin(), out.commands.end(),
                   [](const MotorCommand& a, const MotorCommand& b) { return a.utime < b.utime; });
  return out;
}

}  // namespace botlab::sim
