#include "sim/experiments/experiment_support.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "sim/lib/project_worlds.hpp"

namespace botlab::sim::experiments {

const World& open_arena() {
  static const World world = [] {
    for (const ProjectWorld& w : project_worlds()) {
      if (w.name == "open_arena_12mx12m_5cm") return World(w.grid);
    }
    throw std::logic_error("project world open_arena_12mx12m_5cm is missing");
  }();
  return world;
}

SimOptions base_options(const RunSetup& setup, const Pose2& start) {
  SimOptions o;
  apply_noise_preset(setup.noise, o);
  o.seed = setup.seed;
  o.start_pose = start;
  return o;
}

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}

void CsvTable::add(std::vector<double> row) {
  if (row.size() != columns_.size()) {
    throw std::invalid_argument("csv table: row of " + std::to_string(row.size()) + " values for " +
                                std::to_string(columns_.size()) + " columns");
  }
  rows_.push_back(std::move(row));
}

void CsvTable::write(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  for (std::size_t i = 0; i < columns_.size(); ++i) out << (i ? "," : "") << columns_[i];
  out << '\n';
  char buf[32];
  for (const auto& row : rows_) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.9g", row[i]);
      out << (i ? "," : "") << buf;
    }
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

StepMeasures measure_step(const std::vector<double>& t_s, const std::vector<double>& value, double t_step_s,
                          double t_end_s, double setpoint, const StepMeasureOptions& o) {
  if (t_s.size() != value.size()) throw std::invalid_argument("step: sizes differ");
  if (!(std::abs(setpoint) > 0.0)) throw std::invalid_argument("step: setpoint must not be 0");
  StepMeasures m;
  m.setpoint = setpoint;
  const double scale = std::abs(setpoint);
  const double direction = setpoint > 0.0 ? 1.0 : -1.0;
  // Indices of the step; a trailing moving average of smoothing_s.
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (t_s[i] >= t_step_s && t_s[i] <= t_end_s) idx.push_back(i);
  }
  if (idx.empty()) throw std::invalid_argument("step: no samples in the step");
  double sum = 0.0;
  int n = 0;
  std::size_t window_start = 0;
  double window_sum = 0.0;
  bool in_band = false;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const std::size_t i = idx[k];
    const double t = t_s[i] - t_step_s;
    window_sum += value[i];
    while (t_s[idx[window_start]] < t_s[i] - o.smoothing_s) {
      window_sum -= value[idx[window_start]];
      ++window_start;
    }
    const double smoothed = window_sum / static_cast<double>(k - window_start + 1);
    const double error = (smoothed - setpoint) / scale;
    m.overshoot = std::max(m.overshoot, direction * error);
    const bool inside = std::abs(error) <= o.band;
    if (inside && m.time_to_band_s < 0.0) m.time_to_band_s = t;
    if (inside && !in_band) m.settling_time_s = t;
    in_band = inside;
    if (t >= o.settle_window_start_s) {
      sum += (value[i] - setpoint) / scale;
      ++n;
    }
  }
  if (!in_band) m.settling_time_s = -1.0;
  if (n == 0) throw std::invalid_argument("step: no samples after the settle window starts");
  m.steady_state_error = sum / n;
  return m;
}

}  // namespace botlab::sim::experiments
