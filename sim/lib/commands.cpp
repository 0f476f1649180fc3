#include "sim/lib/commands.hpp"

#include <stdexcept>
#include <string>

namespace botlab::sim {

CommandList::CommandList(std::vector<MotorCommand> commands) : commands_(std::move(commands)) {
  for (std::size_t i = 1; i < commands_.size(); ++i) {
    if (commands_[i].utime < commands_[i - 1].utime) {
      throw std::invalid_argument("command list: command " + std::to_string(i) + " is earlier than the one before it");
    }
  }
}

void CommandList::poll(TimestampUs now_us, std::vector<MotorCommand>& arrived) {
  while (next_ < commands_.size() && commands_[next_].utime <= now_us) {
    arrived.push_back(commands_[next_]);
    ++next_;
  }
}

TimestampUs CommandList::last_time_us() const { return commands_.empty() ? TimestampUs{0} : commands_.back().utime; }

}  // namespace botlab::sim
