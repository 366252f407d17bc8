// The threaded batch runner of `study` and `design` (core/common/batch_runner.h): every result
// reaches `deliver` once, on the calling thread; errors on either side stop the run and come
// back to the caller.
#include "core/common/batch_runner.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace wedgeshift {
namespace {

using Emit = std::function<void(long)>;

TEST(RunInBatches, EveryResultReachesDeliverOnceOnTheCallingThread) {
  for (std::size_t threads : {1u, 2u, 4u}) {
    const std::thread::id caller = std::this_thread::get_id();
    std::vector<long> got;
    bool off_thread = false;
    // Odd items emit nothing, items divisible by 4 emit two results: work's freedom to emit
    // none (a part of a point) or several.
    RunInBatches<long>(
        100, threads,
        [](std::size_t k, std::size_t, const Emit& emit) {
          if (k % 2 == 1) return;
          emit(static_cast<long>(k));
          if (k % 4 == 0) emit(-static_cast<long>(k) - 1);
        },
        [&](std::vector<long>& batch) {
          off_thread = off_thread || std::this_thread::get_id() != caller;
          got.insert(got.end(), batch.begin(), batch.end());
        });
    EXPECT_FALSE(off_thread) << threads;
    std::vector<long> want;
    for (long k = 0; k < 100; k += 2) {
      want.push_back(k);
      if (k % 4 == 0) want.push_back(-k - 1);
    }
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want) << threads;
  }
}

TEST(RunInBatches, NoItemsDeliversNothing) {
  int calls = 0;
  RunInBatches<long>(
      0, 2, [](std::size_t, std::size_t, const Emit&) { FAIL(); },
      [&](std::vector<long>& batch) { calls += batch.empty() ? 0 : 1; });
  EXPECT_EQ(calls, 0);
}

TEST(RunInBatches, AWorkErrorComesBackAfterTheResultsBeforeIt) {
  std::vector<long> got;
  try {
    // One thread: items run in order, so 0..4 are emitted before item 5 throws.
    RunInBatches<long>(
        20, 1,
        [](std::size_t k, std::size_t, const Emit& emit) {
          if (k == 5) throw std::runtime_error("point 5: solver diverged");
          emit(static_cast<long>(k));
        },
        [&](std::vector<long>& batch) { got.insert(got.end(), batch.begin(), batch.end()); });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {  // the worker's own exception, its type kept
    EXPECT_STREQ(e.what(), "point 5: solver diverged");
  }
  EXPECT_EQ(got, (std::vector<long>{0, 1, 2, 3, 4}));  // stored, none after the error
}

TEST(RunInBatches, ADeliverErrorStopsTheWorkAndIsRethrown) {
  std::atomic<long> ran{0};
  try {
    RunInBatches<long>(
        100000, 2,
        [&](std::size_t k, std::size_t, const Emit& emit) {
          ++ran;
          emit(static_cast<long>(k));
        },
        [](std::vector<long>& batch) {
          if (!batch.empty()) throw InputError("results.sqlite: results store: disk I/O error");
        },
        false, std::chrono::milliseconds(1));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "results.sqlite: results store: disk I/O error");
  }
  EXPECT_GE(ran.load(), 1);  // it returned, the pool joined (no std::terminate)
}

TEST(RunInBatches, WithWaitForDeliveryEmitReturnsOnlyOnceDelivered) {
  for (std::size_t threads : {1u, 3u}) {
    std::mutex mu;
    std::set<long> delivered;
    std::atomic<int> early{0};
    RunInBatches<long>(
        60, threads,
        [&](std::size_t k, std::size_t, const Emit& emit) {
          emit(static_cast<long>(k));
          std::lock_guard<std::mutex> lock(mu);
          if (delivered.count(static_cast<long>(k)) == 0) ++early;  // the worker went on first
        },
        [&](std::vector<long>& batch) {
          std::lock_guard<std::mutex> lock(mu);
          delivered.insert(batch.begin(), batch.end());
        },
        true);
    EXPECT_EQ(early.load(), 0) << threads;
    EXPECT_EQ(delivered.size(), 60u);
  }
}

TEST(RunInBatches, ADeliverErrorReleasesWorkersWaitingForDelivery) {
  try {
    RunInBatches<long>(
        1000, 3, [](std::size_t k, std::size_t, const Emit& emit) { emit(static_cast<long>(k)); },
        [](std::vector<long>& batch) {
          if (!batch.empty()) throw InputError("designs.sqlite: design store: disk I/O error");
        },
        true);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "designs.sqlite: design store: disk I/O error");  // and no hang
  }
}

}  // namespace
}  // namespace wedgeshift
