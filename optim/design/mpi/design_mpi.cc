#include "optim/design/design_mpi.h"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "optim/design/design_store.h"

namespace wedgeshift {
namespace {

constexpr int kTagJob = 1, kTagStop = 2, kTagResult = 3;

// A job as doubles: index, nx, x..., nt, then per task: nw, w... (exact: doubles travel as bits).
std::vector<double> PackJob(std::size_t index, const DesignJob& j) {
  std::vector<double> b{static_cast<double>(index), static_cast<double>(j.x.size())};
  b.insert(b.end(), j.x.begin(), j.x.end());
  b.push_back(static_cast<double>(j.warm.size()));
  for (const auto& w : j.warm) {
    b.push_back(static_cast<double>(w.size()));
    b.insert(b.end(), w.begin(), w.end());
  }
  return b;
}

DesignJob UnpackJob(const std::vector<double>& b, std::size_t* index) {
  std::size_t at = 0;
  auto count = [&]() { return static_cast<std::size_t>(b.at(at++)); };
  *index = count();
  DesignJob j;
  const std::size_t nx = count();
  j.x.assign(b.begin() + at, b.begin() + at + nx);
  at += nx;
  const std::size_t nt = count();
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t nw = count();
    j.warm.emplace_back(b.begin() + at, b.begin() + at + nw);
    at += nw;
  }
  return j;
}

// A result: the job index (8 bytes), then the record as the store's JSON (exact round trip).
std::vector<char> PackResult(std::size_t index, const DesignRecord& r) {
  const std::int64_t i = static_cast<std::int64_t>(index);
  const std::string text = RecordToJson(r);
  std::vector<char> b(8 + text.size());
  std::memcpy(b.data(), &i, 8);
  std::memcpy(b.data() + 8, text.data(), text.size());
  return b;
}

void Worker(const std::function<std::unique_ptr<DesignModel>()>& make_model, int rank) {
  std::unique_ptr<DesignModel> model;
  std::string error;
  try {
    model = make_model();
  } catch (const std::exception& e) {
    error = e.what();  // rank 0 loads the same file and reports it; a job here fails
  }
  std::vector<double> buf;
  for (;;) {
    MPI_Status st;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    int count = 0;
    MPI_Get_count(&st, MPI_DOUBLE, &count);
    buf.resize(static_cast<std::size_t>(count));
    MPI_Recv(buf.data(), count, MPI_DOUBLE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kTagStop) return;
    std::size_t index = 0;
    const DesignJob job = UnpackJob(buf, &index);
    DesignRecord r;
    r.x = job.x;
    if (model != nullptr) {
      try {
        r = RunDesignJob(*model, job, 1);
      } catch (const std::exception& e) {
        r.reason = "rank " + std::to_string(rank) + ": " + e.what();
      }
    } else {
      r.reason = "rank " + std::to_string(rank) + ": " + error;
    }
    const std::vector<char> out = PackResult(index, r);
    MPI_Send(out.data(), static_cast<int>(out.size()), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD);
  }
}

// Rank 0's runner: the remote ranks get one design at a time; a local thread takes designs
// from the same counter. Results are handed to `done` on this (the MPI) thread.
DesignBatchRunner MpiRunner(int size, std::size_t jobs) {
  return [size, jobs](const DesignModel& model, const std::vector<DesignJob>& batch,
                      const std::function<void(std::size_t, DesignRecord)>& done) {
    std::atomic<std::size_t> next{0};
    std::mutex mu;
    std::vector<std::pair<std::size_t, DesignRecord>> local;
    std::string local_error;
    std::atomic<bool> local_running{true};
    std::thread evaluator([&] {
      try {
        for (std::size_t k; (k = next.fetch_add(1)) < batch.size();) {
          DesignRecord r = RunDesignJob(model, batch[k], jobs);
          std::lock_guard<std::mutex> lock(mu);
          local.emplace_back(k, std::move(r));
        }
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mu);
        local_error = e.what();
        next.store(batch.size());
      }
      local_running = false;
    });
    int busy = 0;
    auto send_next = [&](int rank) {
      const std::size_t k = next.fetch_add(1);
      if (k >= batch.size()) return;
      const std::vector<double> b = PackJob(k, batch[k]);
      MPI_Send(b.data(), static_cast<int>(b.size()), MPI_DOUBLE, rank, kTagJob, MPI_COMM_WORLD);
      ++busy;
    };
    for (int rank = 1; rank < size; ++rank) send_next(rank);
    std::vector<char> buf;
    for (;;) {
      bool any = false;
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
      while (flag) {
        int count = 0;
        MPI_Get_count(&st, MPI_BYTE, &count);
        buf.resize(static_cast<std::size_t>(count));
        MPI_Recv(buf.data(), count, MPI_BYTE, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        --busy;
        std::int64_t k = 0;
        std::memcpy(&k, buf.data(), 8);
        done(static_cast<std::size_t>(k), RecordFromJson(std::string(buf.data() + 8, buf.size() - 8)));
        send_next(st.MPI_SOURCE);
        any = true;
        MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
      }
      const bool running = local_running;  // read first: its last push happened before it ended
      std::vector<std::pair<std::size_t, DesignRecord>> mine;
      {
        std::lock_guard<std::mutex> lock(mu);
        mine.swap(local);
      }
      for (auto& [k, r] : mine) done(k, std::move(r));
      any = any || !mine.empty();
      if (busy == 0 && !running) {
        std::lock_guard<std::mutex> lock(mu);
        if (local.empty()) break;
      }
      if (!any) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    evaluator.join();
    if (!local_error.empty()) throw InputError(local_error);
  };
}

}  // namespace

bool DesignMpiAvailable() { return true; }

int RunDesignMpi(const std::function<int(const DesignBatchRunner&, int)>& rank0,
                 const std::function<std::unique_ptr<DesignModel>()>& make_model, std::size_t jobs) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int code = 0;
  if (rank == 0) {
    try {
      code = rank0(MpiRunner(size, jobs), size);
    } catch (const std::exception& e) {
      std::cerr << "wedgeshift: error: " << e.what() << "\n";
      code = 1;
    }
    for (int r = 1; r < size; ++r) MPI_Send(nullptr, 0, MPI_DOUBLE, r, kTagStop, MPI_COMM_WORLD);
  } else {
    Worker(make_model, rank);
  }
  MPI_Finalize();
  return code;
}

}  // namespace wedgeshift
