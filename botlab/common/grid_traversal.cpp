#include "botlab/common/grid_traversal.hpp"

#include <cmath>

namespace botlab {

namespace {

int sign(double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

}  // namespace

SegmentTraversal::SegmentTraversal(const GridFrame& frame, Point2 start, Point2 end, CornerRule rule) : rule_(rule) {
  CellIndex first;
  if (!frame.cell_containing(start, first) || !frame.cell_containing(end, end_)) return;
  bounded_ = true;
  const double m = frame.meters_per_cell;
  const double ax = (start.x - frame.origin.x) / m;  // endpoints in cell units
  const double ay = (start.y - frame.origin.y) / m;
  const double dx = (end.x - frame.origin.x) / m - ax;
  const double dy = (end.y - frame.origin.y) / m - ay;
  x_ = first.x;
  y_ = first.y;
  sx_ = sign(dx);
  sy_ = sign(dy);
  adx_ = std::abs(dx);
  ady_ = std::abs(dy);
  nx_ = sx_ > 0 ? (x_ + 1 - ax) : (sx_ < 0 ? ax - x_ : 0.0);
  ny_ = sy_ > 0 ? (y_ + 1 - ay) : (sy_ < 0 ? ay - y_ : 0.0);
  if (rule_ == CornerRule::kSupercover) {
    on_row_line_ = sy_ == 0 && sx_ != 0 && ay == std::floor(ay);
    on_col_line_ = sx_ == 0 && sy_ != 0 && ax == std::floor(ax);
  }
}

bool SegmentTraversal::next(TraversedCell& out) {
  if (pending_head_ == pending_count_) {
    if (!bounded_ || done_) return false;
    refill();
    if (pending_count_ == 0) return false;
  }
  out = pending_[pending_head_++];
  return true;
}

void SegmentTraversal::push(int x, int y, double fraction) {
  pending_[pending_count_++] = {{x, y}, fraction};
  if (on_row_line_) pending_[pending_count_++] = {{x, y - 1}, fraction};
  if (on_col_line_) pending_[pending_count_++] = {{x - 1, y}, fraction};
}

void SegmentTraversal::refill() {
  pending_count_ = pending_head_ = 0;
  if (!started_) {
    started_ = true;
    push(x_, y_, 0.0);
    return;
  }
  // The next grid lines crossed strictly before the end point. A coordinate that has reached the
  // end cell's does not step again, so rounding can never overshoot the end cell.
  const bool cross_x = sx_ != 0 && x_ != end_.x && nx_ < adx_;
  const bool cross_y = sy_ != 0 && y_ != end_.y && ny_ < ady_;
  if (cross_x || cross_y) {
    bool step_x = cross_x;
    bool step_y = cross_y;
    if (cross_x && cross_y) {
      const double tx = nx_ * ady_;  // proportional to the segment parameter of each crossing
      const double ty = ny_ * adx_;
      step_x = tx <= ty;
      step_y = ty <= tx;
    }
    const double fraction = step_x ? nx_ / adx_ : ny_ / ady_;
    if (step_x && step_y) {  // exactly through a corner
      if (rule_ == CornerRule::kSupercover) {
        push(x_ + sx_, y_, fraction);
        push(x_, y_ + sy_, fraction);
        x_ += sx_;
        y_ += sy_;
        push(x_, y_, fraction);
      } else {
        x_ += sx_;
        push(x_, y_, fraction);
        y_ += sy_;
        push(x_, y_, fraction);
      }
      nx_ += 1.0;
      ny_ += 1.0;
      return;
    }
    if (step_x) {
      x_ += sx_;
      nx_ += 1.0;
    } else {
      y_ += sy_;
      ny_ += 1.0;
    }
    push(x_, y_, fraction);
    return;
  }
  // No crossing left. The end point may still lie in another cell: on a grid line (or vertex)
  // the segment reaches but does not cross, or one rounding step away.
  if (x_ == end_.x && y_ == end_.y) {
    done_ = true;
    return;
  }
  if (rule_ == CornerRule::kSupercover) {
    x_ = end_.x;
    y_ = end_.y;
    pending_[pending_count_++] = {end_, 1.0};
    return;
  }
  if (x_ != end_.x) {
    x_ += end_.x > x_ ? 1 : -1;
  } else {
    y_ += end_.y > y_ ? 1 : -1;
  }
  push(x_, y_, 1.0);
}

std::vector<CellIndex> cells_on_segment(const GridFrame& frame, Point2 start, Point2 end, CornerRule rule) {
  std::vector<CellIndex> cells;
  traverse_segment(frame, start, end, rule, [&cells](CellIndex c) { cells.push_back(c); });
  return cells;
}

}  // namespace botlab
