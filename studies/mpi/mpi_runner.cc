#include "studies/mpi_runner.h"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <iostream>
#include <mutex>
#include <thread>

#include "core/common/error.h"
#include "studies/progress.h"

namespace wedgeshift {
namespace {

constexpr int kTagReady = 1, kTagResult = 2, kTagWork = 3;

void Put(std::vector<char>* b, const void* p, std::size_t n) {
  const char* c = static_cast<const char*>(p);
  b->insert(b->end(), c, c + n);
}

std::vector<char> Pack(const EvalResult& r) {
  std::vector<char> b;
  const std::int64_t point = r.point;
  const std::int32_t status = static_cast<std::int32_t>(r.status), rank = r.rank;
  const std::int32_t len = static_cast<std::int32_t>(r.reason.size());
  const std::int32_t n = static_cast<std::int32_t>(r.outputs.size());
  Put(&b, &point, 8);
  Put(&b, &status, 4);
  Put(&b, &rank, 4);
  Put(&b, &r.wall_time_s, 8);
  Put(&b, &len, 4);
  Put(&b, r.reason.data(), len);
  Put(&b, &n, 4);
  Put(&b, r.outputs.data(), sizeof(double) * n);
  return b;
}

EvalResult Unpack(const std::vector<char>& b) {
  EvalResult r;
  std::size_t at = 0;
  auto get = [&](void* p, std::size_t n) {
    std::memcpy(p, b.data() + at, n);
    at += n;
  };
  std::int64_t point;
  std::int32_t status, rank, len, n;
  get(&point, 8);
  get(&status, 4);
  get(&rank, 4);
  get(&r.wall_time_s, 8);
  get(&len, 4);
  r.reason.assign(b.data() + at, len);
  at += len;
  get(&n, 4);
  r.outputs.resize(n);
  get(r.outputs.data(), sizeof(double) * n);
  r.point = point;
  r.status = static_cast<EvalStatus>(status);
  r.rank = rank;
  return r;
}

void Worker(PreparedStudy& study, int rank) {
  EvalContext ctx(*study.evaluator);
  MPI_Send(nullptr, 0, MPI_BYTE, 0, kTagReady, MPI_COMM_WORLD);
  for (;;) {
    std::int64_t point = -1;
    MPI_Recv(&point, 1, MPI_INT64_T, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (point < 0) return;
    EvalResult r = ctx.Evaluate(point, study.design.values[point]);
    r.rank = rank;
    const std::vector<char> b = Pack(r);
    MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD);
  }
}

StudySummary Coordinator(PreparedStudy* study, const StudyOptions& opt, int size) {
  const auto t0 = std::chrono::steady_clock::now();
  StudySummary s;
  s.total = study->design.size();
  s.done_before = study->done_before;
  CountStored(*study->store, &s.failed, &s.infeasible);
  Progress progress(opt.log, StudyProgressOptions(opt, s));
  const std::vector<long>& pending = study->pending;
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::vector<EvalResult> local;
  std::atomic<bool> local_running{true};
  std::string local_error;
  // Rank 0 evaluates too, on one thread, while this thread talks MPI (MPI_THREAD_FUNNELED).
  std::thread evaluator([&] {
    try {
      EvalContext ctx(*study->evaluator);
      for (;;) {
        const std::size_t k = next.fetch_add(1);
        if (k >= pending.size()) break;
        EvalResult r = ctx.Evaluate(pending[k], study->design.values[pending[k]]);
        std::lock_guard<std::mutex> lock(mu);
        local.push_back(std::move(r));
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mu);
      local_error = e.what();
    }
    local_running = false;
  });
  struct JoinOnExit {
    std::thread* t;
    std::atomic<std::size_t>* next;
    std::size_t end;
    ~JoinOnExit() {
      next->store(end);
      if (t->joinable()) t->join();
    }
  } join_on_exit{&evaluator, &next, pending.size()};
  int remote = size - 1;
  long done = s.done_before;
  std::vector<char> buf;
  auto local_pending = [&] {
    const bool running = local_running;  // read first: its last push happened before it ended
    std::lock_guard<std::mutex> lock(mu);
    return running || !local.empty();
  };
  while (remote > 0 || local_pending()) {
    std::vector<EvalResult> batch;
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    while (flag) {
      int count = 0;
      MPI_Get_count(&st, MPI_BYTE, &count);
      buf.resize(count);
      MPI_Recv(buf.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (st.MPI_TAG == kTagResult) batch.push_back(Unpack(buf));
      const std::size_t k = next.fetch_add(1);
      const std::int64_t point = k < pending.size() ? pending[k] : -1;
      MPI_Send(&point, 1, MPI_INT64_T, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
      if (point < 0) --remote;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    }
    {
      std::lock_guard<std::mutex> lock(mu);
      for (EvalResult& r : local) batch.push_back(std::move(r));
      local.clear();
    }
    if (batch.empty()) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      progress.Update(done, StudyProgressDetail(s));
      continue;
    }
    std::vector<std::vector<double>> inputs;
    for (const EvalResult& r : batch) {
      inputs.push_back(study->design.values[r.point]);
      if (r.status == EvalStatus::kFailed) ++s.failed;
      if (r.status == EvalStatus::kInfeasible) ++s.infeasible;
    }
    study->store->Write(batch, inputs);
    done += static_cast<long>(batch.size());
    s.evaluated += static_cast<long>(batch.size());
    progress.Update(done, StudyProgressDetail(s));
  }
  evaluator.join();
  if (!local_error.empty()) throw InputError(local_error);
  progress.Finish(done, StudyProgressDetail(s));
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace

bool MpiAvailable() { return true; }

int RunStudyMpi(const StudyOptions& opt) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int code = 0;
  if (rank == 0) {
    PreparedStudy study;
    std::string error;
    try {
      study = PrepareStudy(opt, true);
    } catch (const std::exception& e) {
      error = e.what();
    }
    int ok = error.empty() ? 1 : 0;
    MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (!ok) {
      std::cerr << "wedgeshift: error: " << error << "\n";
      MPI_Finalize();
      return 1;
    }
    try {
      if (opt.log) *opt.log << "study: " << size << " MPI ranks, " << study.pending.size() << " points to evaluate\n";
      const StudySummary s = Coordinator(&study, opt, size);
      FinishStudy(study, opt, s);
    } catch (const std::exception& e) {
      std::cerr << "wedgeshift: error: " << e.what() << "\n";
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  } else {
    // Load while rank 0 prepares the store, so this rank is ready when the points start.
    PreparedStudy study;
    std::string error;
    try {
      study = PrepareStudy(opt, false);
    } catch (const std::exception& e) {
      error = e.what();
    }
    int ok = 0;
    MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (!ok) {  // rank 0 reports the error
      MPI_Finalize();
      return 1;
    }
    try {
      if (!error.empty()) throw InputError(error);
      Worker(study, rank);
    } catch (const std::exception& e) {
      std::cerr << "wedgeshift: error: rank " << rank << ": " << e.what() << "\n";
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  }
  MPI_Finalize();
  return code;
}

}  // namespace wedgeshift
