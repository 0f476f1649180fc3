#include "botlab/slam/global_localization.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace botlab::slam {

void GlobalLocalizationOptions::check() const {
  if (initial_particles < 1 || initial_particles > kMaxParticles) {
    throw std::invalid_argument("global localization: initial_particles must be in 1.." +
                                std::to_string(kMaxParticles) + " (got " + std::to_string(initial_particles) + ")");
  }
  if (!(min_clearance_m >= 0.0) || !std::isfinite(min_clearance_m)) {
    throw std::invalid_argument("global localization: min_clearance_m must be >= 0");
  }
  if (!(max_ess_fraction > 0.0 && max_ess_fraction <= 1.0)) {
    throw std::invalid_argument("global localization: max_ess_fraction must be in (0, 1]");
  }
  if (!(min_effective_particles >= 0.0) || !std::isfinite(min_effective_particles)) {
    throw std::invalid_argument("global localization: min_effective_particles must be >= 0");
  }
  if (!(roughen_xy_m >= 0.0) || !std::isfinite(roughen_xy_m) || !(roughen_theta_rad >= 0.0) ||
      !std::isfinite(roughen_theta_rad)) {
    throw std::invalid_argument("global localization: roughening must be >= 0");
  }
}

FreeSpace::FreeSpace(const OccupancyGrid& map, const LikelihoodField& field, double min_clearance_m)
    : meters_per_cell_(map.meters_per_cell()), origin_(map.origin()) {
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const CellIndex c{x, y};
      // The field's distances are between cell centres and clipped at its max_distance_m.
      if (map.log_odds(c) < 0 && field.distance_at(map.cell_center(c)) >= min_clearance_m) cells_.push_back(c);
    }
  }
  if (cells_.empty()) {
    throw std::invalid_argument("global localization: the map has no free cell " + std::to_string(min_clearance_m) +
                                " m from obstacles");
  }
}

Pose2 FreeSpace::in_cell(const CellIndex& cell, double heading_rad, Rng& rng) const {
  const double x = origin_.x + (cell.x + rng.uniform01()) * meters_per_cell_;
  const double y = origin_.y + (cell.y + rng.uniform01()) * meters_per_cell_;
  return {x, y, heading_rad};
}

Pose2 FreeSpace::sample(Rng& rng) const {
  const CellIndex& c = cells_[rng.below(cells_.size())];
  const double heading = rng.uniform(-kPi, kPi);
  return in_cell(c, heading, rng);
}

std::vector<Pose2> FreeSpace::spread(std::size_t count, bool stratified, Rng& rng) const {
  std::vector<Pose2> poses;
  poses.reserve(count);
  if (!stratified) {
    for (std::size_t i = 0; i < count; ++i) poses.push_back(sample(rng));
    return poses;
  }
  // Particle i goes to cell floor((i + r) * cells / count): systematic strata over the cells.
  const double r = rng.uniform01();
  const double per_particle = static_cast<double>(cells_.size()) / static_cast<double>(count);
  std::size_t i = 0;
  while (i < count) {
    const auto cell = static_cast<std::size_t>((static_cast<double>(i) + r) * per_particle);
    std::size_t end = i + 1;  // the particles [i, end) share this cell
    while (end < count && static_cast<std::size_t>((static_cast<double>(end) + r) * per_particle) == cell) ++end;
    const std::size_t m = end - i;
    const double offset = rng.uniform01();
    for (std::size_t j = 0; j < m; ++j) {
      const double heading = wrap_angle(-kPi + 2.0 * kPi * (static_cast<double>(j) + offset) / static_cast<double>(m));
      poses.push_back(in_cell(cells_[std::min(cell, cells_.size() - 1)], heading, rng));
    }
    i = end;
  }
  return poses;
}

PoseSampler FreeSpace::sampler() const {
  return [space = *this](Rng& rng) { return space.sample(rng); };
}

}  // namespace botlab::slam
