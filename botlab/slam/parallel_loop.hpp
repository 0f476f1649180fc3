#pragma once
// Data parallelism for the SLAM library: a loop over [0, n) split into ranges that run on up to
// num_threads() threads of a TBB task arena (Debian's libtbb). The promise: body(begin, end) is
// called for disjoint ranges that cover [0, n) exactly once; which thread runs which range, and
// where the ranges split, is unspecified. A body whose work for index i reads shared data and
// writes only index i's outputs therefore gives bit-identical results for any thread count;
// reductions (sums, maxima) are left to the caller, done sequentially in index order.
#include <cstddef>
#include <functional>
#include <memory>

namespace botlab::slam {

class ParallelLoop {
 public:
  // num_threads: 0 = all cores (TBB's default concurrency), 1 = run inline on the caller's
  // thread, k = at most k threads (the caller's included). Throws std::invalid_argument when < 0.
  explicit ParallelLoop(int num_threads = 0);

  // The threads a loop may use.
  int num_threads() const { return threads_; }

  // Runs body over [0, n) in ranges of about `grain` indices (at least 1) or more.
  void run(std::size_t n, std::size_t grain, const std::function<void(std::size_t, std::size_t)>& body) const;

 private:
  struct Arena;
  std::shared_ptr<Arena> arena_;  // null when one thread: the loop runs inline
  int threads_ = 1;
};

}  // namespace botlab::slam
