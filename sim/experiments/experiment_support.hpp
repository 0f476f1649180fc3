#pragma once
// What the report's experiments (scripts/experiments, botlab-sim-experiment) share: how a run
// is set up, a table for the plots' CSV files, and step-response measures.
#include <string>
#include <vector>

#include "botlab/common/time.hpp"
#include "sim/lib/noise_presets.hpp"
#include "sim/lib/outputs.hpp"
#include "sim/lib/simulation.hpp"
#include "sim/lib/world.hpp"

namespace botlab::sim::experiments {

// Every experiment runs with a seed and a noise preset, and hands its main run to the extra
// observers (botlab-sim-experiment adds the LCM log writer), which must outlive the call.
struct RunSetup {
  uint64_t seed = 1;
  NoisePreset noise = NoisePreset::kRealistic;
  std::vector<SimObserver*> observers;
};

// data/worlds/open_arena_12mx12m_5cm.map's grid (project_worlds.cpp), built in memory: the
// world of every experiment. botlab-sim --world data/worlds/open_arena_12mx12m_5cm.map runs
// the same world.
const World& open_arena();

// SimOptions with the setup's seed and preset and the given start pose; everything else the
// defaults botlab-sim has.
SimOptions base_options(const RunSetup& setup, const Pose2& start);

// Runs `sim` until end_us, in 1 s chunks, stopping early once done() is true (checked after
// each chunk).
template <class Done>
void run_until(Simulation& sim, TimestampUs end_us, Done done) {
  while (sim.now_us() < end_us && !done()) {
    sim.run_until(std::min<TimestampUs>(sim.now_us() + 1000000, end_us));
  }
}

// A table of numbers with named columns, written as CSV (header line, then rows; numbers with
// 9 significant digits).
class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns);
  // Throws std::invalid_argument when the row's length is not the number of columns.
  void add(std::vector<double> row);
  // Throws std::runtime_error naming the file when it cannot be written.
  void write(const std::string& path) const;
  std::size_t rows() const { return rows_.size(); }

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
};

// A step response sampled at times t [s] (ascending), a step to `setpoint` at t_step_s and held
// until t_end_s. Errors are fractions of |setpoint|.
struct StepMeasures {
  double setpoint = 0.0;
  // Mean of (value - setpoint) / |setpoint| over [t_step + settle_window_start_s, t_end]: the
  // steady-state error "within settle_window_start_s of the step".
  double steady_state_error = 0.0;
  // Largest (value - setpoint) / |setpoint| beyond the setpoint in the step's direction, of the
  // value averaged over `smoothing_s` (so the motor noise is not counted as overshoot); 0 when
  // it never goes beyond.
  double overshoot = 0.0;
  // First time after the step at which the smoothed value is within `band` of the setpoint
  // [s after the step]; -1 if never.
  double time_to_band_s = -1.0;
  // Time after the step from which the smoothed value stays within `band` until t_end (the
  // settling time) [s after the step]; -1 if it is outside the band at t_end.
  double settling_time_s = -1.0;
};

struct StepMeasureOptions {
  double settle_window_start_s = 0.5;
  double band = 0.02;
  double smoothing_s = 0.1;
};

// Throws std::invalid_argument for setpoint 0, mismatched sizes or an empty window.
StepMeasures measure_step(const std::vector<double>& t_s, const std::vector<double>& value, double t_step_s,
                          double t_end_s, double setpoint, const StepMeasureOptions& options = {});

}  // namespace botlab::sim::experiments
