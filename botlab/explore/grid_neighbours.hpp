#pragma once
// The 4-neighbours of a cell of a row-major w x h grid, by cell index, in the order +x, -x, +y,
// -y (so that every walk over them is deterministic); cells outside the grid are skipped.
#include <cstddef>

namespace botlab::explore {

// Calls visit(n) for each 4-neighbour index n of cell index i, in the order above.
template <class Visit>
void for_each_neighbour4(std::size_t i, int w, int h, Visit&& visit) {
  const std::size_t width = static_cast<std::size_t>(w);
  const std::size_t x = i % width;
  const std::size_t y = i / width;
  if (x + 1 < width) visit(i + 1);
  if (x > 0) visit(i - 1);
  if (y + 1 < static_cast<std::size_t>(h)) visit(i + width);
  if (y > 0) visit(i - width);
}

// True when pred(n) holds for some 4-neighbour index n of cell index i (asked in the order above,
// stopping at the first).
template <class Pred>
bool any_neighbour4(std::size_t i, int w, int h, Pred&& pred) {
  const std::size_t width = static_cast<std::size_t>(w);
  const std::size_t x = i % width;
  const std::size_t y = i / width;
  return (x + 1 < width && pred(i + 1)) || (x > 0 && pred(i - 1)) ||
         (y + 1 < static_cast<std::size_t>(h) && pred(i + width)) || (y > 0 && pred(i - width));
}

}  // namespace botlab::explore
