#include "botlab/slam/parallel_loop.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace botlab::slam {

struct ParallelLoop::Arena {
  explicit Arena(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

ParallelLoop::ParallelLoop(int num_threads) {
  if (num_threads < 0) {
    throw std::invalid_argument("parallel loop: num_threads must be >= 0 (0 = all cores), got " +
                                std::to_string(num_threads));
  }
  threads_ = num_threads == 0 ? std::max(1, tbb::info::default_concurrency()) : num_threads;
  if (threads_ > 1) arena_ = std::make_shared<Arena>(threads_);
}

void ParallelLoop::run(std::size_t n, std::size_t grain,
                       const std::function<void(std::size_t, std::size_t)>& body) const {
  if (n == 0) return;
  grain = std::max<std::size_t>(grain, 1);
  if (!arena_ || n <= grain) {
    body(0, n);
    return;
  }
  arena_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                      [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
  });
}

}  // namespace botlab::slam
