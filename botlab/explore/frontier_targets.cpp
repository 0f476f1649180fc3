#include "botlab/explore/frontier_targets.hpp"

#include "botlab/common/grid_traversal.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <utility>
#include <vector>
#include <limits>
#include <stdexcept>

namespace botlab::explore {

void TargetOptions::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("TargetOptions: ") + what);
  };
  require(std::isfinite(search_radius_m) && search_radius_m > 0.0, "search_radius_m must be > 0");
  require(std::isfinite(min_clearance_m) && min_clearance_m >= 0.0, "min_clearance_m must be >= 0");
  require(std::isfinite(size_weight) && size_weight >= 0.0, "size_weight must be >= 0");
  require(std::isfinite(preferred_clearance_m) && preferred_clearance_m >= 0.0, "preferred_clearance_m must be >= 0");
}

TargetBlacklist::TargetBlacklist(double radius_m) : radius_m_(radius_m) {
  if (!std::isfinite(radius_m) || radius_m < 0.0) {
    throw std::invalid_argument("TargetBlacklist: radius_m must be finite and >= 0");
  }
}

void TargetBlacklist::add(Point2 point, std::string reason, TimestampUs utime) {
  entries_.push_back({point, std::move(reason), utime});
}

bool TargetBlacklist::contains(Point2 point) const {
  for (const Entry& e : entries_) {
    if (std::hypot(point.x - e.point.x, point.y - e.point.y) <= radius_m_) return true;
  }
  return false;
}

namespace {

// A candidate's distance to the frontier in whole cells (rounded), so that a cell a hair nearer
// does not outweigh a cheaper one.
int whole_cells(int nearest_sq) { return static_cast<int>(std::lround(std::sqrt(static_cast<double>(nearest_sq)))); }

// The field-independent part of the target order: roomy candidates first, then nearest the
// frontier in whole cells (a frontier cell is never more than a few hundred cells away).
constexpr int kNotRoomyRank = 1 << 20;
int rank(const TargetCandidate& k) { return whole_cells(k.nearest_sq) + (k.roomy ? 0 : kNotRoomyRank); }

}  // namespace

std::vector<TargetCandidate> target_candidates(const Frontier& frontier, const planning::DistanceGrid& grid,
                                               const TargetOptions& options) {
  const double m = grid.meters_per_cell();
  const double reach_cells = options.search_radius_m / m;
  const int reach = static_cast<int>(std::floor(reach_cells + 1e-9));
  const double reach_sq = reach_cells * reach_cells * (1.0 + 1e-9);
  // Cells within reach of some frontier cell that are safe, with their least squared distance
  // [cells^2] to a frontier cell they see (-1: not safe). A flat per-cell scratch (reset after
  // use) and the touched cells in index order.
  thread_local std::vector<int> nearest_sq;
  thread_local std::vector<std::size_t> touched;
  constexpr int kUnseen = INT_MIN;
  const std::size_t n = static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height());
  if (nearest_sq.size() < n) nearest_sq.assign(n, kUnseen);
  touched.clear();
  const GridFrame frame{grid.origin(), m};
  auto sees = [&](CellIndex from, CellIndex to) {
    return traverse_segment(frame, grid.cell_center(from), grid.cell_center(to), CornerRule::kExact, [&](CellIndex c) {
             return grid.contains(c) && !grid.is_obstacle(c);
           }) == TraversalEnd::kComplete;
  };
  for (const CellIndex& f : frontier.cells) {
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const int d_sq = dx * dx + dy * dy;
        if (static_cast<double>(d_sq) > reach_sq) continue;
        const CellIndex c{f.x + dx, f.y + dy};
        if (!grid.contains(c)) continue;
        int& found = nearest_sq[grid.index(c)];
        if (found == kUnseen) {
          found = static_cast<double>(grid.distance_m(c)) >= options.min_clearance_m ? INT_MAX : -1;
          touched.push_back(grid.index(c));
        }
        if (found < 0 || found <= d_sq) continue;
        if (sees(c, f)) found = d_sq;
      }
    }
  }
  std::sort(touched.begin(), touched.end());
  std::vector<TargetCandidate> out;
  for (const std::size_t i : touched) {
    const int d_sq = nearest_sq[i];
    nearest_sq[i] = kUnseen;
    if (d_sq < 0 || d_sq == INT_MAX) continue;  // not safe, or sees no frontier cell
    const CellIndex c{static_cast<int>(i % static_cast<std::size_t>(grid.width())),
                      static_cast<int>(i / static_cast<std::size_t>(grid.width()))};
    const bool roomy =
        options.preferred_clearance_m > 0.0 && static_cast<double>(grid.distance_m(c)) >= options.preferred_clearance_m;
    out.push_back({c, d_sq, roomy});
  }
  return out;
}

CandidateCache::CandidateCache(TargetOptions options) : options_(options) { options_.check(); }

void CandidateCache::note_changes(const planning::DistanceGrid& grid, const std::vector<std::size_t>& changed,
                                  bool all) {
  ++update_;
  const int w = grid.width();
  const int h = grid.height();
  if (w != width_ || h != height_) {
    width_ = w;
    height_ = h;
    tiles_x_ = (w + kTile - 1) / kTile;
    tile_changed_.assign(static_cast<std::size_t>(tiles_x_) * static_cast<std::size_t>((h + kTile - 1) / kTile), 0);
    entries_.clear();
    const double m = grid.meters_per_cell();
    margin_cells_ =
        static_cast<int>(std::ceil(options_.search_radius_m / m)) +
        static_cast<int>(std::ceil(std::max(options_.min_clearance_m, options_.preferred_clearance_m) / m)) + 2;
  }
  if (all) {
    std::fill(tile_changed_.begin(), tile_changed_.end(), update_);
  } else {
    const std::size_t width = static_cast<std::size_t>(w);
    for (const std::size_t i : changed) {
      const std::size_t tx = (i % width) / kTile;
      const std::size_t ty = (i / width) / kTile;
      tile_changed_[ty * static_cast<std::size_t>(tiles_x_) + tx] = update_;
    }
  }
  if (update_ % 64 == 0) {  // drop what has not been asked for in a while
    for (auto it = entries_.begin(); it != entries_.end();) {
      it = it->second.last_used + 64 < update_ ? entries_.erase(it) : std::next(it);
    }
  }
}

bool CandidateCache::unchanged_since(const Frontier& frontier, uint64_t update) const {
  int x0 = width_, y0 = height_, x1 = -1, y1 = -1;
  for (const CellIndex& c : frontier.cells) {
    x0 = std::min(x0, c.x);
    y0 = std::min(y0, c.y);
    x1 = std::max(x1, c.x);
    y1 = std::max(y1, c.y);
  }
  const int tx0 = std::max(0, x0 - margin_cells_) / kTile;
  const int ty0 = std::max(0, y0 - margin_cells_) / kTile;
  const int tx1 = std::min(width_ - 1, x1 + margin_cells_) / kTile;
  const int ty1 = std::min(height_ - 1, y1 + margin_cells_) / kTile;
  for (int ty = ty0; ty <= ty1; ++ty) {
    for (int tx = tx0; tx <= tx1; ++tx) {
      if (tile_changed_[static_cast<std::size_t>(ty) * static_cast<std::size_t>(tiles_x_) +
                        static_cast<std::size_t>(tx)] > update) {
        return false;
      }
    }
  }
  return true;
}

const std::vector<TargetCandidate>& CandidateCache::candidates(const Frontier& frontier,
                                                               const planning::DistanceGrid& grid) {
  if (grid.width() != width_ || grid.height() != height_) {
    throw std::invalid_argument("CandidateCache: the grid's size differs from the one noted (note_changes first)");
  }
  Entry& e = entries_[grid.index(frontier.cells.front())];
  const bool same_cells = e.cells.size() == frontier.cells.size() &&
                          std::equal(e.cells.begin(), e.cells.end(), frontier.cells.begin(),
                                     [](CellIndex a, CellIndex b) { return a.x == b.x && a.y == b.y; });
  e.last_used = update_;
  if (e.computed > 0 && same_cells && unchanged_since(frontier, e.computed)) {
    ++hits_;
    return e.candidates;
  }
  ++misses_;
  e.cells = frontier.cells;
  e.candidates = target_candidates(frontier, grid, options_);
  e.computed = update_;
  return e.candidates;
}

std::optional<FrontierTarget> select_target(const std::vector<TargetCandidate>& candidates, const Frontier& frontier,
                                            std::size_t index, const planning::DistanceGrid& grid,
                                            const PathCostField& field, const TargetBlacklist& blacklist,
                                            const TargetOptions& options) {
  std::optional<FrontierTarget> best;
  int best_cells = 0;
  for (const TargetCandidate& k : candidates) {
    if (!field.reachable(k.cell)) continue;
    const Point2 p = grid.cell_center(k.cell);
    if (blacklist.contains(p)) continue;
    const int cells = rank(k);
    const double cost = field.cost_m(k.cell);
    if (best && (cells > best_cells || (cells == best_cells && cost >= best->path_cost_m))) continue;
    best = FrontierTarget{index, k.cell, p, cost, std::sqrt(static_cast<double>(k.nearest_sq)) * grid.meters_per_cell(),
                          0.0};
    best_cells = cells;
  }
  if (best) best->score_m = best->path_cost_m - options.size_weight * frontier.length_m;
  return best;
}

std::optional<FrontierTarget> settled_target(const std::vector<TargetCandidate>& candidates, const Frontier& frontier,
                                             std::size_t index, const planning::DistanceGrid& grid,
                                             const PathCostField& field, const TargetBlacklist& blacklist,
                                             const TargetOptions& options, bool& decided, double& least_cost_m) {
  decided = true;
  least_cost_m = std::numeric_limits<double>::infinity();
  if (field.complete()) return select_target(candidates, frontier, index, grid, field, blacklist, options);
  std::vector<TargetCandidate> settled;
  int least_unsettled_cells = INT_MAX;
  for (const TargetCandidate& k : candidates) {
    if (blacklist.contains(grid.cell_center(k.cell))) continue;
    if (field.settled(k.cell)) {
      settled.push_back(k);
      least_cost_m = std::min(least_cost_m, field.cost_m(k.cell));
    } else {
      least_unsettled_cells = std::min(least_unsettled_cells, rank(k));
      least_cost_m = std::min(least_cost_m, field.lower_bound_m());
    }
  }
  std::optional<FrontierTarget> best = select_target(settled, frontier, index, grid, field, blacklist, options);
  if (least_unsettled_cells == INT_MAX) return best;  // every candidate settled (or none)
  int best_cells = INT_MAX;
  for (const TargetCandidate& k : settled) {
    if (best && k.cell.x == best->cell.x && k.cell.y == best->cell.y) best_cells = rank(k);
  }
  decided = best && (best_cells < least_unsettled_cells ||
                     (best_cells == least_unsettled_cells && best->path_cost_m < field.lower_bound_m()));
  return decided ? best : std::nullopt;
}

std::optional<FrontierTarget> frontier_target(const Frontier& frontier, std::size_t index,
                                              const planning::DistanceGrid& grid, const PathCostField& field,
                                              const TargetBlacklist& blacklist, const TargetOptions& options) {
  return select_target(target_candidates(frontier, grid, options), frontier, index, grid, field, blacklist, options);
}

namespace {

// The score bound of choose_frontier_target's pruning (see the header).
double score_lower_bound(const Frontier& f, const planning::DistanceGrid& grid, Point2 start,
                         const TargetOptions& options) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const CellIndex& c : f.cells) {
    const Point2 p = grid.cell_center(c);
    nearest = std::min(nearest, std::hypot(p.x - start.x, p.y - start.y));
  }
  // Less a hair for rounding: the bound must never exceed a true score.
  return std::max(0.0, nearest - options.search_radius_m) * (1.0 - 1e-9) - 1e-9 - options.size_weight * f.length_m;
}

// Counts frontier i's target (or its absence) in `choice` and keeps the best: the lowest score,
// ties to the lower frontier index (the order of evaluation may differ).
void record(TargetChoice& choice, std::size_t i, std::optional<FrontierTarget> t) {
  if (t) {
    ++choice.reachable;
    if (!choice.best || t->score_m < choice.best->score_m ||
        (t->score_m == choice.best->score_m && t->frontier < choice.best->frontier)) {
      choice.best = t;
    }
  } else {
    ++choice.unreachable;
  }
  choice.per_frontier[i] = std::move(t);
}

// The frontiers in the order they are evaluated: by the lower bound on their score, then index
// (bounded), or by index with every bound -infinity.
std::vector<std::pair<double, std::size_t>> evaluation_order(const std::vector<Frontier>& frontiers,
                                                             const planning::DistanceGrid& grid, Point2 start,
                                                             const TargetOptions& options, bool bounded) {
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(frontiers.size());
  for (std::size_t i = 0; i < frontiers.size(); ++i) {
    order.push_back(
        {bounded ? score_lower_bound(frontiers[i], grid, start, options) : -std::numeric_limits<double>::infinity(),
         i});
  }
  if (bounded) std::sort(order.begin(), order.end());
  return order;
}

}  // namespace

TargetChoice choose_frontier_target_lazy(const std::vector<Frontier>& frontiers, const planning::DistanceGrid& grid,
                                         PathCostField& field, const TargetBlacklist& blacklist,
                                         const TargetOptions& options) {
  options.check();
  TargetChoice choice;
  choice.per_frontier.assign(frontiers.size(), std::nullopt);
  const auto order = evaluation_order(frontiers, grid, field.start(), options, true);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto [bound, i] = order[k];
    if (choice.best && bound > choice.best->score_m) {
      choice.skipped += order.size() - k;
      break;
    }
    if (!field.usable()) {
      ++choice.unreachable;
      continue;
    }
    const Frontier& f = frontiers[i];
    std::vector<TargetCandidate> candidates = target_candidates(f, grid, options);
    candidates.erase(
        std::remove_if(candidates.begin(), candidates.end(),
                       [&](const TargetCandidate& c) { return blacklist.contains(grid.cell_center(c.cell)); }),
        candidates.end());
    bool skipped = false;
    for (;;) {
      bool all_settled = true;
      double least = std::numeric_limits<double>::infinity();  // least possible cost of a candidate
      for (const TargetCandidate& c : candidates) {
        if (field.settled(c.cell)) {
          least = std::min(least, field.cost_m(c.cell));
        } else {
          all_settled = false;
          least = std::min(least, field.lower_bound_m());
        }
      }
      if (all_settled || field.complete()) break;
      if (choice.best && least - options.size_weight * f.length_m > choice.best->score_m) {
        skipped = true;
        break;
      }
      // A little more (the settled area grows with the square of the bound): 25 %, at least 0.5 m.
      const double below = field.lower_bound_m();
      field.settle_below(std::max(1.25 * below, below + 0.5));
    }
    if (skipped) {
      ++choice.skipped;
      continue;
    }
    record(choice, i, select_target(candidates, f, i, grid, field, blacklist, options));
  }
  return choice;
}

TargetChoice choose_frontier_target(const std::vector<Frontier>& frontiers, const planning::DistanceGrid& grid,
                                    const PathCostField& field, const TargetBlacklist& blacklist,
                                    const TargetOptions& options, bool prune) {
  options.check();
  TargetChoice choice;
  choice.per_frontier.assign(frontiers.size(), std::nullopt);
  // Evaluation order: by index, or (pruning) by the lower bound on the score, then index.
  const auto order = evaluation_order(frontiers, grid, field.start(), options, prune);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto [bound, i] = order[k];
    if (prune && choice.best && bound > choice.best->score_m) {
      choice.skipped = order.size() - k;  // sorted: every later bound is at least as large
      break;
    }
    record(choice, i,
           field.usable() ? frontier_target(frontiers[i], i, grid, field, blacklist, options) : std::nullopt);
  }
  return choice;
}

double distance_to_frontiers(const std::vector<Frontier>& frontiers, const OccupancyGrid& map, Point2 p) {
  double best_sq = std::numeric_limits<double>::infinity();
  for (const Frontier& f : frontiers) {
    for (const CellIndex& c : f.cells) {
      const Point2 q = map.cell_center(c);
      best_sq = std::min(best_sq, (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y));
    }
  }
  return std::sqrt(best_sq);
}

}  // namespace botlab::explore
