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
// results. With `wait_for_delivery`, emit returns only once `deliver` has had the result (a
// design is in its store before its worker takes the next item: a kill loses only the items
// being computed); without, a worker goes on at once (a study's points are stored a batch
// at a time). `deliver` is called on the calling thread at least every `tick` while work runs,
// with the results emitted since the last call (possibly none: a progress refresh), and once
// more with the last ones. An exception in `deliver` stops the hand-out and is rethrown once the
// pool has stopped; the first exception in `work` is rethrown, as it was thrown, after every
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
    const std::function<void(std::vector<R>& batch)>& deliver, bool wait_for_delivery = false,
    std::chrono::milliseconds tick = std::chrono::milliseconds(200)) {
  std::mutex mu;
  std::condition_variable cv, acked;
  std::vector<R> queue;
  bool running = true, abandoned = false;
  std::size_t emitted = 0, delivered = 0;  // results are delivered in the order emitted
  std::exception_ptr worker_error;
  std::atomic<bool> stop{false};
  const std::function<void(R)> emit = [&](R r) {
    std::unique_lock<std::mutex> lock(mu);
    queue.push_back(std::move(r));
    const std::size_t mine = ++emitted;
    cv.notify_one();
    if (wait_for_delivery) acked.wait(lock, [&] { return delivered >= mine || abandoned; });
  };
  std::thread pool([&] {
    try {
      ParallelFor(n, threads, [&](std::size_t k, std::size_t worker) {
        if (!stop) work(k, worker, emit);
      });
    } catch (...) {  // any exception: a std::thread must not let one escape
      std::lock_guard<std::mutex> lock(mu);
      if (!worker_error) worker_error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mu);
    running = false;
    cv.notify_one();
  });
  // On an error in `deliver` (the store cannot be written) stop the workers before unwinding:
  // a joinable std::thread must not be destroyed.
  // A worker waiting for its delivery is released (nothing more will be delivered).
  struct JoinOnExit {
    std::thread* pool;
    std::atomic<bool>* stop;
    std::mutex* mu;
    bool* abandoned;
    std::condition_variable* acked;
    ~JoinOnExit() {
      stop->store(true);
      {
        std::lock_guard<std::mutex> lock(*mu);
        *abandoned = true;
      }
      acked->notify_all();
      if (pool->joinable()) pool->join();
    }
  } join_on_exit{&pool, &stop, &mu, &abandoned, &acked};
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
    {
      std::lock_guard<std::mutex> lock(mu);
      delivered += batch.size();
    }
    acked.notify_all();
  }
  pool.join();
  if (worker_error) std::rethrow_exception(worker_error);
}

}  // namespace wedgeshift
