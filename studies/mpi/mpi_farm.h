#pragma once
// The coordinator/worker loop of every MPI job of the tool (`study` and `design` under mpirun,
// studies/mpi_runner.h, design/design_mpi.h): rank 0 hands jobs out one at a time to
// whichever rank is free (dynamic distribution), evaluates jobs itself on one thread meanwhile
// (MPI_THREAD_FUNNELED: only the calling thread talks MPI) and receives every result; the other
// ranks only serve jobs. Messages are bytes: what a job and a result hold is the caller's.
// In wedgeshift_studies_mpi (the TU with <mpi.h>).
#include <cstddef>
#include <functional>
#include <vector>

namespace wedgeshift {

using MpiBytes = std::vector<char>;

// MPI_Init_thread with MPI_THREAD_FUNNELED (only the thread that runs the farm talks MPI), then
// this process's rank and the world's size.
void InitMpiFunneled(int* rank, int* size);
void FinalizeMpi();

struct MpiFarmJobs {
  std::size_t count = 0;  // jobs 0 .. count-1
  // Job k as the message a remote rank's `serve` gets (called on rank 0's MPI thread).
  std::function<MpiBytes(std::size_t k)> message;
  // Evaluates job k on rank 0's own evaluator thread; returns what delivers its result, run
  // on the MPI thread (so a store needs no lock).
  std::function<std::function<void()>(std::size_t k)> local;
  // A remote rank's reply, on the MPI thread.
  std::function<void(const MpiBytes& reply)> on_reply;
  // After every pass over the replies that had arrived and the local results (optional):
  // `any` whether something was delivered. Where a batch is committed or a progress line
  // refreshed.
  std::function<void(bool any)> after_sweep;
  // An exception in `local` is rethrown (as InputError) once the remote ranks are idle; with
  // this, no further job is handed out after it (else the remote ranks finish the rest).
  bool stop_on_local_error = true;
};

// Rank 0 of `ranks`: returns when every job handed out has been delivered. The remote ranks
// stay in ServeMpiJobs for the next call until StopMpiWorkers.
void RunMpiFarm(int ranks, const MpiFarmJobs& jobs);

// Ranks 1 ..: answers every job message from rank 0 with serve(message), until stopped.
void ServeMpiJobs(const std::function<MpiBytes(const MpiBytes& message)>& serve);

// Rank 0: ends ServeMpiJobs on ranks 1 .. ranks-1.
void StopMpiWorkers(int ranks);

}  // namespace wedgeshift
