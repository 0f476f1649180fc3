#include "botlab/robot/restart_policy.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace botlab::robot {

void RestartPolicy::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(max_restarts >= 0, "max_restarts must be >= 0");
  require(std::isfinite(restart_delay_s) && restart_delay_s > 0, "restart_delay_s must be > 0");
  require(std::isfinite(restart_delay_max_s) && restart_delay_max_s >= restart_delay_s,
          "restart_delay_max_s must be >= restart_delay_s");
  require(std::isfinite(stable_after_s) && stable_after_s > 0, "stable_after_s must be > 0");
  require(std::isfinite(startup_grace_s) && startup_grace_s >= 0, "startup_grace_s must be >= 0");
  require(std::isfinite(stop_timeout_s) && stop_timeout_s > 0, "stop_timeout_s must be > 0");
}

std::string describe(const ProgramExit& exit) {
  if (!exit.signaled) return "exit " + std::to_string(exit.code);
  const char* name = sigabbrev_np(exit.code);
  return std::string("killed by ") + (name ? std::string("SIG") + name : "signal " + std::to_string(exit.code));
}

RestartDecision decide_restart(const RestartPolicy& policy, const ProgramExit& exit, int failures_before) {
  RestartDecision d;
  if (!exit.failed()) {
    d.kind = RestartDecision::Kind::kFinished;
    d.reason = "finished";
    return d;
  }
  char text[160];
  if (exit.first_run && exit.ran_s < policy.startup_grace_s) {
    d.kind = RestartDecision::Kind::kFatal;
    d.failures = failures_before + 1;
    std::snprintf(text, sizeof text, "failed at start (%s after %.1f s): check its options and device",
                  describe(exit).c_str(), exit.ran_s);
    d.reason = text;
    return d;
  }
  const int failures = (exit.ran_s >= policy.stable_after_s ? 0 : failures_before) + 1;
  d.failures = failures;
  if (failures > policy.max_restarts) {
    d.kind = RestartDecision::Kind::kFatal;
    std::snprintf(text, sizeof text, "%s; gave up after %d restarts in a row", describe(exit).c_str(),
                  policy.max_restarts);
    d.reason = text;
    return d;
  }
  d.kind = RestartDecision::Kind::kRestart;
  d.delay_s = std::min(policy.restart_delay_max_s, policy.restart_delay_s * std::ldexp(1.0, failures - 1));
  std::snprintf(text, sizeof text, "%s; restart %d of %d in %.1f s", describe(exit).c_str(), failures,
                policy.max_restarts, d.delay_s);
  d.reason = text;
  return d;
}

}  // namespace botlab::robot
