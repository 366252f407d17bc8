#pragma once
// Runs tasks on up to `threads` std::threads, work stealing from one counter (the calling
// thread works too). Shared by the fit's residual/Jacobian runs and the exact Jacobians.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <thread>
#include <vector>

namespace wedgeshift {

inline void RunParallel(std::vector<std::function<void()>>& tasks, int threads) {
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    for (std::size_t i; (i = next.fetch_add(1)) < tasks.size();) tasks[i]();
  };
  const int n = std::max(1, std::min<int>(threads, int(tasks.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

}  // namespace wedgeshift
