#include "studies/mpi_runner.h"

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <memory>

#include "core/common/error.h"
#include "studies/mpi/mpi_farm.h"
#include "studies/progress.h"

namespace wedgeshift {
namespace {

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
  ServeMpiJobs([&](const MpiBytes& message) {
    std::int64_t point = -1;
    std::memcpy(&point, message.data(), 8);
    EvalResult r = ctx.Evaluate(point, study.design.values[point]);
    r.rank = rank;
    return Pack(r);
  });
}

// Rank 0: the pending points over every rank (studies/mpi/mpi_farm.h); the results of a pass
// are written in one transaction.
StudySummary Coordinator(PreparedStudy* study, const StudyOptions& opt, int size) {
  const auto t0 = std::chrono::steady_clock::now();
  StudySummary s = StartSummary(*study);
  ReportStudyProgress(opt, s, s.done_before, false);
  const std::vector<long>& pending = study->pending;
  long done = s.done_before;
  std::vector<EvalResult> batch;
  std::unique_ptr<EvalContext> ctx;  // rank 0's evaluator thread's own
  MpiFarmJobs jobs;
  jobs.count = pending.size();
  jobs.message = [&](std::size_t k) {
    const std::int64_t point = pending[k];
    MpiBytes b(8);
    std::memcpy(b.data(), &point, 8);
    return b;
  };
  jobs.local = [&](std::size_t k) -> std::function<void()> {
    if (!ctx) ctx = std::make_unique<EvalContext>(*study->evaluator);
    auto r = std::make_shared<EvalResult>(ctx->Evaluate(pending[k], study->design.values[pending[k]]));
    return [&batch, r] { batch.push_back(std::move(*r)); };
  };
  jobs.on_reply = [&](const MpiBytes& reply) { batch.push_back(Unpack(reply)); };
  jobs.after_sweep = [&](bool) {
    if (!batch.empty()) StoreBatch(study, batch, &s, &done);
    batch.clear();
    ReportStudyProgress(opt, s, done, false);
  };
  // A local failure leaves the remote ranks the rest (what they evaluate is stored), then ends
  // the study with its message.
  jobs.stop_on_local_error = false;
  RunMpiFarm(size, jobs);
  ReportStudyProgress(opt, s, done, true);
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace

bool MpiAvailable() { return true; }

int RunStudyMpi(const StudyOptions& opt) {
  int rank = 0, size = 1;
  InitMpiFunneled(&rank, &size);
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
      if (opt.observer.message)
        opt.observer.message("study: " + std::to_string(size) + " MPI ranks, " +
                             std::to_string(study.pending.size()) + " points to evaluate\n");
      const StudySummary s = Coordinator(&study, opt, size);
      StopMpiWorkers(size);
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
