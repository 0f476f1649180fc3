#pragma once
// The emulated RPLidar on a pseudo-terminal: moves bytes between the device model and the
// terminal, applies faults (scheduled or given as commands), and unplugs / replugs the terminal.
// Single-threaded: call step(now) whenever fd() is readable or next_step_time() has come.
//
// Faults, as text (the emulator's --fault and control commands):
//   garbage:N        N random bytes on the line now
//   drop:N           the next N bytes the device sends are lost
//   stall:S          no samples for S seconds (a stalled motor)
//   unplug:S         close the terminal, power the device off, replug after S seconds on a new
//                    terminal (and the same symlink)
//   health:STATUS[:CODE[:sticky]]   GET_HEALTH answers STATUS (good, warning, error) with CODE
//                    (decimal or 0x hex); an error stops the scan; RESET clears it unless sticky
//   dtr:0|1          the A1 adapter's DTR line (1 = asserted = motor stopped), which a
//                    pseudo-terminal cannot carry
#include <functional>
#include <string>
#include <vector>

#include "sim/rplidar/emulated_rplidar.hpp"
#include "sim/rplidar/pseudo_terminal.hpp"

namespace botlab::sim::rplidar {

struct Fault {
  enum class Kind { kGarbage, kDrop, kStall, kUnplug, kHealth, kDtr };
  Kind kind = Kind::kGarbage;
  size_t bytes = 0;            // garbage, drop
  double seconds = 0.0;        // stall, unplug
  proto::DeviceHealth health;  // health
  bool sticky = false;         // health: not cleared by RESET
  bool dtr = false;            // dtr
};

// Throws std::invalid_argument naming what is wrong with the text.
Fault parse_fault(const std::string& text);
std::string describe(const Fault& fault);

class EmulatorRunner {
 public:
  // link_path: the symlink standing for the device ("" for none). log: one line per event (the
  // device path at every plug-in, faults applied).
  EmulatorRunner(EmulatorOptions options, const World& world, EmulatedRplidar::PoseAt pose_at, std::string link_path,
                 std::function<void(const std::string&)> log, TimestampUs now);

  void step(TimestampUs now);
  TimestampUs next_step_time() const;
  int fd() const { return pty_.fd(); }
  bool plugged() const { return pty_.is_open(); }
  const std::string& device_path() const { return pty_.path(); }

  void apply(const Fault& fault, TimestampUs now);
  EmulatedRplidar& device() { return device_; }
  const EmulatedRplidar& device() const { return device_; }
  // Bytes lost because the host did not read them in time (beyond the pty's buffer and 64 KiB).
  uint64_t overflow_bytes() const { return overflow_bytes_; }
  uint64_t unplugs() const { return unplugs_; }

 private:
  void plug_in(TimestampUs now);
  void log(const std::string& line) const;

  EmulatedRplidar device_;
  PseudoTerminal pty_;
  std::string link_path_;
  std::function<void(const std::string&)> log_;
  TimestampUs replug_at_ = 0;
  std::vector<uint8_t> out_;
  uint64_t overflow_bytes_ = 0;
  uint64_t unplugs_ = 0;
  TimestampUs last_step_ = 0;
};

}  // namespace botlab::sim::rplidar
