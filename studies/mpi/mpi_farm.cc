#include "studies/mpi/mpi_farm.h"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include "core/common/error.h"

namespace wedgeshift {
namespace {
constexpr int kTagJob = 1, kTagStop = 2, kTagResult = 3;
}  // namespace

void InitMpiFunneled(int* rank, int* size) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  *rank = 0;
  *size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
}

void FinalizeMpi() { MPI_Finalize(); }

void RunMpiFarm(int ranks, const MpiFarmJobs& jobs) {
  const std::size_t n = jobs.count;
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::vector<std::function<void()>> local;  // delivered results of rank 0's own thread
  std::string local_error;
  std::atomic<bool> local_running{true};
  std::thread evaluator([&] {
    try {
      for (std::size_t k; (k = next.fetch_add(1)) < n;) {
        std::function<void()> deliver = jobs.local(k);
        std::lock_guard<std::mutex> lock(mu);
        local.push_back(std::move(deliver));
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mu);
      local_error = e.what();
      if (jobs.stop_on_local_error) next.store(n);
    }
    local_running = false;
  });
  // An exception on this thread (a store write) stops the hand-out and waits for the thread.
  struct JoinOnExit {
    std::thread* t;
    std::atomic<std::size_t>* next;
    std::size_t end;
    ~JoinOnExit() {
      next->store(end);
      if (t->joinable()) t->join();
    }
  } join_on_exit{&evaluator, &next, n};
  int busy = 0;
  const auto send_next = [&](int rank) {
    const std::size_t k = next.fetch_add(1);
    if (k >= n) return;
    const MpiBytes b = jobs.message(k);
    MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, rank, kTagJob, MPI_COMM_WORLD);
    ++busy;
  };
  for (int rank = 1; rank < ranks; ++rank) send_next(rank);
  MpiBytes buf;
  for (;;) {
    bool any = false;
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
    while (flag) {
      int count = 0;
      MPI_Get_count(&st, MPI_BYTE, &count);
      buf.resize(static_cast<std::size_t>(count));
      MPI_Recv(buf.data(), count, MPI_BYTE, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      --busy;
      send_next(st.MPI_SOURCE);  // first: the rank works while this one stores
      jobs.on_reply(buf);
      any = true;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
    }
    const bool running = local_running;  // read first: its last push happened before it ended
    std::vector<std::function<void()>> mine;
    {
      std::lock_guard<std::mutex> lock(mu);
      mine.swap(local);
    }
    for (const auto& deliver : mine) deliver();
    any = any || !mine.empty();
    if (jobs.after_sweep) jobs.after_sweep(any);
    if (busy == 0 && !running) {
      std::lock_guard<std::mutex> lock(mu);
      if (local.empty()) break;
    }
    if (!any) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  evaluator.join();
  if (!local_error.empty()) throw InputError(local_error);
}

void ServeMpiJobs(const std::function<MpiBytes(const MpiBytes& message)>& serve) {
  MpiBytes buf;
  for (;;) {
    MPI_Status st;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    int count = 0;
    MPI_Get_count(&st, MPI_BYTE, &count);
    buf.resize(static_cast<std::size_t>(count));
    MPI_Recv(buf.data(), count, MPI_BYTE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kTagStop) return;
    const MpiBytes out = serve(buf);
    MPI_Send(out.data(), static_cast<int>(out.size()), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD);
  }
}

void StopMpiWorkers(int ranks) {
  for (int r = 1; r < ranks; ++r) MPI_Send(nullptr, 0, MPI_BYTE, r, kTagStop, MPI_COMM_WORLD);
}

}  // namespace wedgeshift
