#pragma once
// Strictly increasing times for a sequence of records whose printed timestamps repeat or run
// backwards, keeping the records' order (never reordering them).
//
// The rule, in file order:
//  - A record whose printed time is later than every earlier record's keeps it exactly.
//  - A record whose printed time is not later than the last group start's (a repeat, or a
//    time running backwards) joins that group. Each group of n >= 2 records is spread evenly,
//    t_k = lo + k (hi - lo) / n, over the window [lo, hi):
//      lo = the earliest time the group's first printed value allows (value - resolution / 2,
//           since printf rounds to its last digit; the value itself when half the resolution
//           is below a microsecond), raised to the latest lower bound known
//           from earlier lines (another line's timestamp, when it lies within that interval);
//      hi = the earliest time the next later record's printed value allows, or, for the last
//           group, lo + n * (the median step between the times placed so far; 1 s if none).
//    A window that those bounds make empty or that would not follow the previous record falls
//    back to [first value, next value).
//  - Finally utimes are rounded to microseconds and bumped by 1 us where rounding made two
//    equal.
// So a coarse clock (csail's six significant digits, `1.13486e+09`: steps of 10^4 s) is placed
// where its digits and the precise times before it say it can be, and a fine clock with an
// occasional repeat is moved only by the repeated records' share of the gap to the next time.
#include <cstdint>
#include <limits>
#include <vector>

#include "botlab/common/time.hpp"
#include "botlab/logtools/carmen/carmen_log.hpp"

namespace botlab::carmen {

struct TimedReading {
  PrintedTime time;
  // The latest time known to precede this record (from earlier lines of any kind), or -inf.
  double lower_bound_s = -std::numeric_limits<double>::infinity();
};

struct TimestampRepair {
  std::vector<TimestampUs> utimes;  // one per reading, strictly increasing
  uint64_t repeated = 0;            // readings equal to an earlier group's start (not later)
  uint64_t backwards = 0;           // readings earlier than the previous reading
  uint64_t groups = 0;              // groups of >= 2 readings spread
  uint64_t moved = 0;               // readings whose utime differs from their printed value by > 1 us
  uint64_t rounding_bumps = 0;      // utimes bumped by 1 us after rounding
  bool extrapolated_last_group = false;
  double extrapolation_step_s = 0.0;  // the step used for a last group
  double max_shift_s = 0.0;           // largest |utime - printed value|

  uint64_t repaired() const { return repeated + backwards; }
};

TimestampRepair repair_timestamps(const std::vector<TimedReading>& readings);

}  // namespace botlab::carmen
