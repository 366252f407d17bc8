#pragma once
// The one threaded batch runner of the long jobs (`study`, `design`'s sampled batches; their MPI
// runs share studies/mpi/mpi_farm.h): items 0..n-1 run on the shared pool (parallel_for.h)
// from one background thread, while the calling thread receives what they produce, in
// batches, and records it (a store written by one thread needs no lock; a batch of rows costs
// one commit).
//
//   RunInBatches<Row>(pending.size(), jobs,
//       [&](std::size_t k, std::size_t worker, const std::function<void(Row)>& emit) {
//         emit(Evaluate(pending[k], &workspace[worker]));
//       },
//       [&](std::vector<Row>& batch) { store.Write(batch); ReportProgress(); });
//
// `work` may emit nothing (a part of a point whose other parts are still running) or several
// results. `deliver` is called on the calling thread at least every `tick` while work runs,
// with the results emitted since the last call (possibly none: a progress refresh), and once
// more with the last ones. An exception in `deliver` stops the hand-out and is rethrown once the
// pool has stopped; the first exception in `work` is rethrown as InputError after every
// result emitted before it was delivered.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/common/error.h"
#include "core/common/parallel_for.h"

namespace wedgeshift {

template <class R>
void RunInBatches(
    std::size_t n, std::size_t threads,
    const std::function<void(std::size_t k, std::size_t worker, const std::function<void(R)>& emit)>&
        work,
    const std::function<void(std::vector<R>& batch)>& deliver,
    std::chrono::milliseconds tick = std::chrono::milliseconds(200)) {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<R> queue;
  bool running = true;
  std::string worker_error;
  std::atomic<bool> stop{false};
  const std::function<void(R)> emit = [&](R r) {
    std::lock_guard<std::mutex> lock(mu);
    queue.push_back(std::move(r));
    cv.notify_one();
  };
  std::thread pool([&] {
    try {
      ParallelFor(n, threads, [&](std::size_t k, std::size_t worker) {
        if (!stop) work(k, worker, emit);
      });
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mu);
      if (worker_error.empty()) worker_error = e.what();
    }
    std::lock_guard<std::mutex> lock(mu);
    running = false;
    cv.notify_one();
  });
  // On an error in `deliver` (the store cannot be written) stop the workers before unwinding:
  // a joinable std::thread must not be destroyed.
  struct JoinOnExit {
    std::thread* pool;
    std::atomic<bool>* stop;
    ~JoinOnExit() {
      stop->store(true);
      if (pool->joinable()) pool->join();
    }
  } join_on_exit{&pool, &stop};
  for (;;) {
    std::vector<R> batch;
    bool finished = false;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait_for(lock, tick, [&] { return !queue.empty() || !running; });
      batch.swap(queue);
      finished = !running && batch.empty();
    }
    if (finished) break;
    deliver(batch);
  }
  pool.join();
  if (!worker_error.empty()) throw InputError(worker_error);
}

}  // namespace wedgeshift
