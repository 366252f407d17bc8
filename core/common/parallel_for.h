#pragma once
// The one thread pool of the toolkit: items 0..n-1 taken from one counter by up to `threads`
// workers, the calling thread being worker 0. Used by the fit's residual and Jacobian runs,
// the optimiser's parallel points, the optimise batch, the study runner and the design search;
// nothing else starts a pool.
//
//   ParallelFor(points.size(), ThreadCount(jobs), [&](std::size_t i, std::size_t worker) {
//     results[i] = Evaluate(points[i], &workspace[worker]);
//   });
//
// Which worker runs an item is not deterministic, so a body may use `worker` only for scratch
// state (a workspace, a scenario copy), never for what it computes. The first exception a body
// throws stops the hand-out of further items and is rethrown on the calling thread once every
// worker has returned.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace wedgeshift {

// `requested` threads, or every core when `requested` <= 0 (at least 1).
inline std::size_t ThreadCount(long requested) {
  if (requested > 0) return static_cast<std::size_t>(requested);
  return std::max<std::size_t>(1, std::thread::hardware_concurrency());
}

template <class Body>
void ParallelFor(std::size_t n, std::size_t threads, const Body& body) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto work = [&](std::size_t worker) {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        body(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(n);  // hand out nothing more
      }
    }
  };
  const std::size_t nt = std::max<std::size_t>(1, std::min(threads, n));
  std::vector<std::thread> pool;
  pool.reserve(nt - 1);
  for (std::size_t w = 1; w < nt; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace wedgeshift
