#include "sim/rplidar/emulator_runner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace botlab::sim::rplidar {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, sep)) out.push_back(part);
  return out;
}

double parse_seconds(const std::string& text, const std::string& whole) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v) || v < 0) {
    throw std::invalid_argument("fault '" + whole + "': expected seconds >= 0, got '" + text + "'");
  }
  return v;
}

unsigned long parse_count(const std::string& text, const std::string& whole, unsigned long max) {
  std::size_t used = 0;
  unsigned long v = 0;
  try {
    v = std::stoul(text, &used, 0);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || text[0] == '-' || v > max) {
    throw std::invalid_argument("fault '" + whole + "': expected a count 0.." + std::to_string(max) + ", got '" + text +
                                "'");
  }
  return v;
}

}  // namespace

Fault parse_fault(const std::string& text) {
  const auto parts = split(text, ':');
  if (parts.empty()) throw std::invalid_argument("empty fault");
  const std::string& kind = parts[0];
  Fault f;
  const auto need = [&](std::size_t lo, std::size_t hi) {
    if (parts.size() < lo || parts.size() > hi) {
      throw std::invalid_argument("fault '" + text + "': wrong number of ':' fields for " + kind);
    }
  };
  if (kind == "garbage" || kind == "drop") {
    need(2, 2);
    f.kind = kind == "garbage" ? Fault::Kind::kGarbage : Fault::Kind::kDrop;
    f.bytes = parse_count(parts[1], text, 1u << 24);
  } else if (kind == "stall" || kind == "unplug") {
    need(2, 2);
    f.kind = kind == "stall" ? Fault::Kind::kStall : Fault::Kind::kUnplug;
    f.seconds = parse_seconds(parts[1], text);
  } else if (kind == "health") {
    need(2, 4);
    f.kind = Fault::Kind::kHealth;
    const std::string& status = parts[1];
    if (status == "good") {
      f.health.status = proto::HealthStatus::kGood;
    } else if (status == "warning") {
      f.health.status = proto::HealthStatus::kWarning;
    } else if (status == "error") {
      f.health.status = proto::HealthStatus::kError;
    } else {
      throw std::invalid_argument("fault '" + text + "': health status must be good, warning or error");
    }
    if (parts.size() >= 3) f.health.error_code = static_cast<uint16_t>(parse_count(parts[2], text, 0xFFFF));
    if (parts.size() == 4) {
      if (parts[3] != "sticky") throw std::invalid_argument("fault '" + text + "': the 4th field can only be 'sticky'");
      f.sticky = true;
    }
  } else if (kind == "dtr") {
    need(2, 2);
    if (parts[1] != "0" && parts[1] != "1") throw std::invalid_argument("fault '" + text + "': dtr takes 0 or 1");
    f.kind = Fault::Kind::kDtr;
    f.dtr = parts[1] == "1";
  } else {
    throw std::invalid_argument("unknown fault '" + text +
                                "' (garbage:N, drop:N, stall:S, unplug:S, health:STATUS[:CODE[:sticky]], dtr:0|1)");
  }
  return f;
}

std::string describe(const Fault& f) {
  switch (f.kind) {
    case Fault::Kind::kGarbage: return std::to_string(f.bytes) + " garbage bytes";
    case Fault::Kind::kDrop: return "dropping the next " + std::to_string(f.bytes) + " bytes";
    case Fault::Kind::kStall: return "motor stalled for " + std::to_string(f.seconds) + " s";
    case Fault::Kind::kUnplug: return "unplugged for " + std::to_string(f.seconds) + " s";
    case Fault::Kind::kHealth:
      return "health " + proto::health_name(f.health.status) + " code " + std::to_string(f.health.error_code) +
             (f.sticky ? " (not cleared by RESET)" : "");
    case Fault::Kind::kDtr: return std::string("DTR ") + (f.dtr ? "asserted (motor off)" : "clear (motor on)");
  }
  return "?";
}

EmulatorRunner::EmulatorRunner(EmulatorOptions options, const World& world, EmulatedRplidar::PoseAt pose_at,
                               std::string link_path, std::function<void(const std::string&)> log, TimestampUs now)
    : device_(std::move(options), world, std::move(pose_at), now),
      link_path_(std::move(link_path)),
      log_(std::move(log)) {
  plug_in(now);
}

void EmulatorRunner::log(const std::string& line) const {
  if (log_) log_(line);
}

void EmulatorRunner::plug_in(TimestampUs now) {
  std::string error;
  if (!pty_.open(link_path_, &error)) throw std::runtime_error("rplidar emulator: " + error);
  device_.power_cycle(now);
  out_.clear();
  log("device " + pty_.path() + (link_path_.empty() ? "" : " (linked from " + link_path_ + ")"));
}

void EmulatorRunner::apply(const Fault& f, TimestampUs now) {
  log("fault: " + describe(f));
  switch (f.kind) {
    case Fault::Kind::kGarbage: device_.inject_garbage(f.bytes, now); break;
    case Fault::Kind::kDrop: device_.drop_next_bytes(f.bytes); break;
    case Fault::Kind::kStall: device_.stall(now, static_cast<TimestampUs>(f.seconds * 1e6)); break;
    case Fault::Kind::kHealth: device_.set_health(f.health, !f.sticky); break;
    case Fault::Kind::kDtr: device_.set_dtr(f.dtr); break;
    case Fault::Kind::kUnplug:
      if (pty_.is_open()) {
        pty_.close();
        ++unplugs_;
      }
      replug_at_ = now + static_cast<TimestampUs>(f.seconds * 1e6);
      break;
  }
}

void EmulatorRunner::step(TimestampUs now) {
  last_step_ = now;
  if (!pty_.is_open()) {
    if (now < replug_at_) return;
    plug_in(now);
  }
  uint8_t buf[1024];
  for (size_t n; (n = pty_.read_some(buf, sizeof buf)) > 0;) device_.receive(buf, n, now);
  device_.advance(now, out_);
  if (!out_.empty()) {
    const size_t written = pty_.write_some(out_.data(), out_.size());
    out_.erase(out_.begin(), out_.begin() + static_cast<long>(written));
    // A UART keeps sending whether anyone reads or not: what the terminal cannot hold waits here,
    // up to 64 KiB (6 s of scan data), then is lost. (A real adapter holds far less, 576 bytes on
    // a CP2102; the emulator is generous so that a test host under load loses no data.)
    constexpr size_t kMaxBacklog = 64 * 1024;
    if (out_.size() > kMaxBacklog) {
      overflow_bytes_ += out_.size() - kMaxBacklog;
      out_.erase(out_.begin(), out_.begin() + static_cast<long>(out_.size() - kMaxBacklog));
    }
  }
}

TimestampUs EmulatorRunner::next_step_time() const {
  if (!pty_.is_open()) return replug_at_;
  const TimestampUs next = device_.next_event_time();
  // Bytes the terminal would not take: try again in a millisecond.
  return out_.empty() ? next : std::min(next, last_step_ + 1000);
}

}  // namespace botlab::sim::rplidar
