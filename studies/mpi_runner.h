#pragma once
// `mpirun -np K wedgeshift study ...`: the same study over MPI ranks (OpenMPI). Rank 0 opens
// the store, hands out points one at a time to whichever rank asks (dynamic distribution),
// evaluates points itself on one thread while it coordinates, and writes every result. The
// other ranks only evaluate. Built in its own target (wedgeshift_studies_mpi) so the rest of
// the tool builds and runs without MPI; a plain run never initialises MPI.
#include "studies/study_runner.h"

namespace wedgeshift {

// True when this process was started by mpirun/mpiexec (OpenMPI's OMPI_COMM_WORLD_SIZE, or a
// PMI launcher's PMI_SIZE / PMIX_RANK).
bool LaunchedByMpirun();

// Whether this build has MPI (false: RunStudyMpi throws).
bool MpiAvailable();

// Runs the study on all ranks; returns the exit code (0 ok). Errors are printed once, by
// rank 0, as "wedgeshift: error: ..." on std::cerr.
int RunStudyMpi(const StudyOptions& opt);

}  // namespace wedgeshift
