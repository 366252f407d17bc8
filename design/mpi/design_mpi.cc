#include "design/design_mpi.h"

#include <cstdint>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "design/design_store.h"
#include "studies/mpi/mpi_farm.h"

namespace wedgeshift {
namespace {

// A job as doubles: index, nx, x..., nt, then per task: nw, w... (exact: doubles travel as bits).
MpiBytes PackJob(std::size_t index, const DesignJob& j) {
  std::vector<double> b{static_cast<double>(index), static_cast<double>(j.x.size())};
  b.insert(b.end(), j.x.begin(), j.x.end());
  b.push_back(static_cast<double>(j.warm.size()));
  for (const auto& w : j.warm) {
    b.push_back(static_cast<double>(w.size()));
    b.insert(b.end(), w.begin(), w.end());
  }
  MpiBytes bytes(b.size() * sizeof(double));
  std::memcpy(bytes.data(), b.data(), bytes.size());
  return bytes;
}

DesignJob UnpackJob(const MpiBytes& bytes, std::size_t* index) {
  std::vector<double> b(bytes.size() / sizeof(double));
  std::memcpy(b.data(), bytes.data(), b.size() * sizeof(double));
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
MpiBytes PackResult(std::size_t index, const DesignRecord& r) {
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
  ServeMpiJobs([&](const MpiBytes& message) {
    std::size_t index = 0;
    const DesignJob job = UnpackJob(message, &index);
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
    return PackResult(index, r);
  });
}

// Rank 0's runner: one batch over every rank (studies/mpi/mpi_farm.h); results are handed to
// `done` on this (the MPI) thread.
DesignBatchRunner MpiRunner(int size, std::size_t jobs) {
  return [size, jobs](const DesignModel& model, const std::vector<DesignJob>& batch,
                      const std::function<void(std::size_t, DesignRecord)>& done) {
    MpiFarmJobs farm;
    farm.count = batch.size();
    farm.message = [&](std::size_t k) { return PackJob(k, batch[k]); };
    farm.local = [&](std::size_t k) -> std::function<void()> {
      auto r = std::make_shared<DesignRecord>(RunDesignJob(model, batch[k], jobs));
      return [&done, k, r] { done(k, std::move(*r)); };
    };
    farm.on_reply = [&](const MpiBytes& reply) {
      std::int64_t k = 0;
      std::memcpy(&k, reply.data(), 8);
      done(static_cast<std::size_t>(k),
           RecordFromJson(std::string(reply.data() + 8, reply.size() - 8)));
    };
    RunMpiFarm(size, farm);
  };
}

}  // namespace

bool DesignMpiAvailable() { return true; }

int RunDesignMpi(const std::function<int(const DesignBatchRunner&, int)>& rank0,
                 const std::function<std::unique_ptr<DesignModel>()>& make_model, std::size_t jobs) {
  int rank = 0, size = 1;
  InitMpiFunneled(&rank, &size);
  int code = 0;
  if (rank == 0) {
    try {
      code = rank0(MpiRunner(size, jobs), size);
    } catch (const std::exception& e) {
      std::cerr << "wedgeshift: error: " << e.what() << "\n";
      code = 1;
    }
    StopMpiWorkers(size);
  } else {
    Worker(make_model, rank);
  }
  FinalizeMpi();
  return code;
}

}  // namespace wedgeshift
