#include "sim/app/run_control.hpp"

#include <thread>

namespace botlab::sim {

RealTimePacer::RealTimePacer(double factor) : factor_(factor), start_(std::chrono::steady_clock::now()) {}

void RealTimePacer::wait_until(TimestampUs sim_us) {
  if (!(factor_ > 0.0)) return;
  const auto wall = std::chrono::duration<double>(us_to_seconds(sim_us) / factor_);
  std::this_thread::sleep_until(start_ + std::chrono::duration_cast<std::chrono::nanoseconds>(wall));
}

ProgressLine::ProgressLine(std::FILE* out, TimestampUs total_us, double interval_s)
    : out_(out),
      total_us_(total_us),
      interval_s_(interval_s),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

double ProgressLine::elapsed_wall_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressLine::update(TimestampUs sim_us) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_print_).count() < interval_s_) return;
  last_print_ = now;
  const double wall_s = std::chrono::duration<double>(now - start_).count();
  const double sim_s = us_to_seconds(sim_us);
  std::fprintf(out_, "botlab-sim: %.1f / %.1f s simulated (%.0f%%), %.0fx real time\n", sim_s, us_to_seconds(total_us_),
               100.0 * sim_s / us_to_seconds(total_us_), wall_s > 0.0 ? sim_s / wall_s : 0.0);
  std::fflush(out_);
}

}  // namespace botlab::sim
