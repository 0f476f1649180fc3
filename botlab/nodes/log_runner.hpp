#pragma once
// Runs a Node (node.hpp) offline over an LCM log, as fast as it can be read: the events on the
// node's input channels, in file order, each handed to the node with its log timestamp as the
// receive time, then finish() at the end of the file. Log damage is reported as it is met and
// reading goes on (LogReader's resynchronisation), so only damaged events are lost.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "botlab/messages/log_file.hpp"
#include "botlab/nodes/node.hpp"

namespace botlab {

struct LogRunHooks {
  // Every event of the log (input channel or not), before the node sees it.
  std::function<void(const LogEvent& event)> event;
  // What the node returned for an event, with that event's timestamp; and finish()'s, with the
  // last event's timestamp.
  std::function<void(TimestampUs timestamp_us, const std::vector<NodeMessage>& out)> outputs;
  // Damage the reader skipped, in file order, as soon as it is met.
  std::function<void(const LogProblem& problem)> problem;
  // After each event: bytes read so far of the file's size.
  std::function<void(uint64_t bytes_consumed, uint64_t file_size)> progress;
};

struct LogRunResult {
  uint64_t events = 0;   // complete events read
  uint64_t handled = 0;  // of them, handed to the node
  TimestampUs last_timestamp_us = 0;
  std::vector<LogProblem> problems;
};

// Throws InputError when the file cannot be opened.
LogRunResult run_log(const std::string& path, Node& node, const LogRunHooks& hooks = {});

}  // namespace botlab
