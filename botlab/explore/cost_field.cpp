#include "botlab/explore/cost_field.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <utility>

#include "botlab/planning/clearance.hpp"

namespace botlab::explore {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Axis moves E, W, N, S, then diagonals NE, NW, SE, SW with the axis moves beside them.
constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
constexpr int kSideA[8] = {-1, -1, -1, -1, 0, 1, 0, 1};
constexpr int kSideB[8] = {-1, -1, -1, -1, 2, 2, 3, 3};

}  // namespace

const char* to_string(CostFieldStatus status) {
  switch (status) {
    case CostFieldStatus::kOk: return "ok";
    case CostFieldStatus::kEscaping: return "escaping";
    case CostFieldStatus::kStartOutsideMap: return "start_outside_map";
    case CostFieldStatus::kStartBlocked: return "start_blocked";
  }
  return "unknown";
}

bool PathCostField::passable(CellIndex c) const {
  if (grid_ == nullptr || !grid_->contains(c)) return false;
  const std::size_t i = grid_->index(c);
  return grid_->all_squared_cells()[i] > blocked_squared_cells_ || i == exempt_index_;
}

double PathCostField::cost_m(CellIndex c) const {
  if (grid_ == nullptr || !grid_->contains(c) || cost_m_.empty()) return kInfinity;
  const std::size_t i = grid_->index(c);
  return is_done(i) ? cost_m_[i] : kInfinity;
}

bool PathCostField::settled(CellIndex c) const {
  return grid_ != nullptr && grid_->contains(c) && !done_stamp_.empty() && is_done(grid_->index(c));
}

double PathCostField::tentative_m(std::size_t i) const { return cost_stamp_[i] == search_ ? cost_m_[i] : kInfinity; }

double PathCostField::obstacle_cost_m(std::size_t i) {
  const int64_t sq = grid_->all_squared_cells()[i];
  if (sq < 0 || static_cast<std::size_t>(sq) >= obstacle_cost_by_sq_.size()) {
    return planner_->obstacle_cost_m(grid_->distances_m()[i]);
  }
  double& cost = obstacle_cost_by_sq_[static_cast<std::size_t>(sq)];
  if (std::isnan(cost)) cost = planner_->obstacle_cost_m(grid_->distances_m()[i]);
  return cost;
}

double PathCostField::lower_bound_m() const { return open_.empty() ? kInfinity : open_.top().cost_m; }

void PathCostField::compute(const planning::DistanceGrid& grid, const planning::AstarPlanner& planner, Point2 start,
                            double escape_radius_m) {
  begin(grid, planner, start, escape_radius_m);
  settle_below(kInfinity);
}

void PathCostField::settle_below(double cost_m) {
  while (pop_and_expand(cost_m)) {}
}

void PathCostField::settle_cell(CellIndex c) {
  if (grid_ == nullptr || !grid_->contains(c)) return;
  const std::size_t i = grid_->index(c);
  while (!is_done(i) && pop_and_expand(kInfinity)) {}
}

bool PathCostField::pop_and_expand(double below) {
  while (!open_.empty()) {
    const Entry top = open_.top();
    // Stale entries (the cell settled or improved since) are dropped; they say nothing.
    if (is_done(top.index) || top.cost_m > cost_m_[top.index]) {
      open_.pop();
      continue;
    }
    if (!(top.cost_m < below)) return false;
    open_.pop();
    done_stamp_[top.index] = search_;
    ++reached_;
    const planning::DistanceGrid& grid = *grid_;
    const int w = grid.width();
    const int h = grid.height();
    const double m = grid.meters_per_cell();
    const CellIndex c{static_cast<int>(top.index % static_cast<std::size_t>(w)),
                      static_cast<int>(top.index / static_cast<std::size_t>(w))};
    bool open_move[8];
    for (int k = 0; k < 8; ++k) {
      const CellIndex n{c.x + kDx[k], c.y + kDy[k]};
      const bool inside = n.x >= 0 && n.y >= 0 && n.x < w && n.y < h;
      open_move[k] = inside && passable(n) && (k < 4 || (open_move[kSideA[k]] && open_move[kSideB[k]]));
    }
    for (int k = 0; k < 8; ++k) {
      if (!open_move[k]) continue;
      const std::size_t ni = grid.index({c.x + kDx[k], c.y + kDy[k]});
      if (is_done(ni)) continue;
      const double next = top.cost_m + (k >= 4 ? kSqrt2 * m : m) + obstacle_cost_m(ni);
      if (next < tentative_m(ni)) {
        cost_m_[ni] = next;
        cost_stamp_[ni] = search_;
        open_.push({next, ni});
      }
    }
    return true;
  }
  return false;
}

bool PathCostField::known_unreachable(CellIndex c) const {
  if (grid_ == nullptr || !grid_->contains(c) || flood_stamp_.size() != cost_m_.size()) return false;
  const std::size_t i = grid_->index(c);
  return flood_stamp_[i] == search_ && flood_verdicts_[flood_id_[i]] == Reachability::kUnreachable;
}

Reachability PathCostField::reachability(CellIndex c, std::size_t max_cells) {
  if (grid_ == nullptr || !grid_->contains(c) || cost_m_.empty() || !usable()) return Reachability::kUnreachable;
  const std::size_t start = grid_->index(c);
  if (reached_by_search(start)) return Reachability::kReachable;
  if (!passable(c)) return Reachability::kUnreachable;  // never entered; every seed is passable
  if (flood_stamp_.size() != cost_m_.size()) {
    flood_stamp_.assign(cost_m_.size(), 0);
    flood_id_.assign(cost_m_.size(), 0);
  }
  if (flood_stamp_[start] == search_) return flood_verdicts_[flood_id_[start]];
  const auto id = static_cast<uint32_t>(flood_verdicts_.size());
  flood_verdicts_.push_back(Reachability::kUnknown);
  Reachability& verdict = flood_verdicts_.back();
  const int w = grid_->width();
  const int h = grid_->height();
  flood_queue_.clear();
  flood_queue_.push_back(start);
  flood_stamp_[start] = search_;
  flood_id_[start] = id;
  for (std::size_t head = 0; head < flood_queue_.size(); ++head) {
    if (head >= max_cells) return verdict;  // kUnknown: the cells flooded so far say so too
    const std::size_t u = flood_queue_[head];
    ++flooded_;
    const CellIndex cu{static_cast<int>(u % static_cast<std::size_t>(w)),
                       static_cast<int>(u / static_cast<std::size_t>(w))};
    bool open_move[8];
    for (int k = 0; k < 8; ++k) {
      const CellIndex n{cu.x + kDx[k], cu.y + kDy[k]};
      const bool inside = n.x >= 0 && n.y >= 0 && n.x < w && n.y < h;
      open_move[k] = inside && passable(n) && (k < 4 || (open_move[kSideA[k]] && open_move[kSideB[k]]));
    }
    for (int k = 0; k < 8; ++k) {
      if (!open_move[k]) continue;
      const std::size_t ni = grid_->index({cu.x + kDx[k], cu.y + kDy[k]});
      if (reached_by_search(ni)) return verdict = Reachability::kReachable;
      if (flood_stamp_[ni] == search_) {
        // Another flood's component is this one: its verdict (reachable, or unknown: large).
        if (flood_id_[ni] != id) return verdict = flood_verdicts_[flood_id_[ni]];
        continue;
      }
      flood_stamp_[ni] = search_;
      flood_id_[ni] = id;
      flood_queue_.push_back(ni);
    }
  }
  return verdict = Reachability::kUnreachable;
}

std::vector<CellIndex> PathCostField::path_to(CellIndex goal) {
  std::vector<CellIndex> cells;
  if (status_ != CostFieldStatus::kOk || !settled(goal)) return cells;
  const int w = grid_->width();
  const int h = grid_->height();
  const double m = grid_->meters_per_cell();
  CellIndex c = goal;
  cells.push_back(c);
  // Costs fall strictly along the way (every move costs > 0), so this ends at the start (cost 0).
  while (cost_m_[grid_->index(c)] > 0.0) {
    const double here = cost_m_[grid_->index(c)];
    const double entry = obstacle_cost_m(grid_->index(c));
    bool open_move[8];
    bool found = false;
    for (int k = 0; k < 8; ++k) {
      const CellIndex n{c.x + kDx[k], c.y + kDy[k]};
      const bool inside = n.x >= 0 && n.y >= 0 && n.x < w && n.y < h;
      open_move[k] = inside && passable(n) && (k < 4 || (open_move[kSideA[k]] && open_move[kSideB[k]]));
    }
    for (int k = 0; k < 8 && !found; ++k) {
      if (!open_move[k]) continue;
      const CellIndex n{c.x + kDx[k], c.y + kDy[k]};
      const std::size_t ni = grid_->index(n);
      // The search computed here as cost(n) + move + entry, in that order.
      if (is_done(ni) && cost_m_[ni] + (k >= 4 ? kSqrt2 * m : m) + entry == here) {
        c = n;
        found = true;
      }
    }
    if (!found) return {};  // not reached from the start (cannot happen for a settled cell)
    cells.push_back(c);
  }
  std::reverse(cells.begin(), cells.end());
  return cells;
}

void PathCostField::new_search(const planning::DistanceGrid& grid, const planning::AstarPlanner& planner) {
  const std::size_t num_cells = static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height());
  if (cost_m_.size() != num_cells) {
    cost_m_.assign(num_cells, kInfinity);
    cost_stamp_.assign(num_cells, 0);
    done_stamp_.assign(num_cells, 0);
    flood_stamp_.clear();  // sized on the first flood
    flood_id_.clear();
    search_ = 0;
  }
  if (++search_ == 0) {  // wrap-around, every 2^32 searches
    std::fill(cost_stamp_.begin(), cost_stamp_.end(), 0);
    std::fill(done_stamp_.begin(), done_stamp_.end(), 0);
    std::fill(flood_stamp_.begin(), flood_stamp_.end(), 0);
    search_ = 1;
  }
  // Obstacle costs by squared distance: below (cost distance / cell)^2 + 1; the rest cost 0.
  const double cost_cells = planner.options().obstacle_cost_distance_m / grid.meters_per_cell();
  const auto table_size = static_cast<std::size_t>(std::ceil(cost_cells * cost_cells)) + 2;
  if (planner.options().obstacle_cost_weight_m > 0.0 && table_size < 4096) {
    obstacle_cost_by_sq_.assign(table_size, std::numeric_limits<double>::quiet_NaN());
  } else {
    obstacle_cost_by_sq_.clear();
  }
}

void PathCostField::begin(const planning::DistanceGrid& grid, const planning::AstarPlanner& planner, Point2 start,
                          double escape_radius_m) {
  if (!(escape_radius_m >= 0.0) || !std::isfinite(escape_radius_m)) {
    throw std::invalid_argument("PathCostField: escape_radius_m must be finite and >= 0");
  }
  grid_ = &grid;
  planner_ = &planner;
  open_ = {};
  start_ = start;
  origin_ = start;
  reached_ = 0;
  flooded_ = 0;
  flood_verdicts_.clear();
  exempt_index_ = SIZE_MAX;
  const double radius_m = planner.options().robot_radius_m;
  blocked_squared_cells_ = planning::max_blocked_squared_cells(radius_m, grid.meters_per_cell());
  new_search(grid, planner);

  const CellIndex start_cell = grid.world_to_cell(start);
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !grid.contains(start_cell)) {
    status_ = CostFieldStatus::kStartOutsideMap;
    return;
  }
  const planning::Clearance rule = planning::Clearance::for_endpoints(grid, radius_m, start, start);
  if (rule.num_exempt() > 0) exempt_index_ = grid.index(rule.exempt_cell(0));

  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>>& open = open_;
  if (passable(start_cell)) {
    status_ = CostFieldStatus::kOk;
    cost_m_[grid.index(start_cell)] = 0.0;
    cost_stamp_[grid.index(start_cell)] = search_;
    open.push({0.0, grid.index(start_cell)});
  } else {
    // Escape seeds: passable cells within the radius, at their straight-line distance.
    const double m = grid.meters_per_cell();
    const int reach = static_cast<int>(std::ceil(escape_radius_m / m)) + 1;
    double best = kInfinity;
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const CellIndex c{start_cell.x + dx, start_cell.y + dy};
        if (!passable(c)) continue;
        const Point2 p = grid.cell_center(c);
        const double d = std::hypot(p.x - start.x, p.y - start.y);
        if (d > escape_radius_m) continue;
        const std::size_t i = grid.index(c);
        cost_m_[i] = d;
        cost_stamp_[i] = search_;
        open.push({d, i});
        if (d < best) {
          best = d;
          origin_ = p;
        }
      }
    }
    if (open.empty()) {
      status_ = CostFieldStatus::kStartBlocked;
      return;
    }
    status_ = CostFieldStatus::kEscaping;
  }
}

}  // namespace botlab::explore
