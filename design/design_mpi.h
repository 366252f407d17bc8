#pragma once
// `mpirun -n K wedgeshift design PROBLEM --out DIR`: the design search on rank 0 (store,
// NLopt stages, outputs), the batches of designs (the `sampled` global stage) spread over every
// rank. Rank 0 hands the designs out one at a time to whichever rank is free (dynamic, like
// studies/mpi_runner.h) and evaluates designs itself on one thread meanwhile; it alone writes
// the store. The other ranks only evaluate: each builds the model from the same problem file.
// The one-design stages (paper design, local polish, Pareto sweep) run on rank 0's threads.
// Built in its own target (wedgeshift_design_mpi, linked before optim: see studies/CMakeLists.txt
// on MUMPS's fake MPI symbols), with a stub when CMake finds no MPI.
#include <functional>
#include <memory>

#include "design/design_engine.h"

namespace wedgeshift {

// Whether this build has MPI (false: RunDesignMpi throws InputError).
bool DesignMpiAvailable();

// Initialises MPI, runs rank0(runner, ranks) on rank 0 (its exit code is returned there) while
// the other ranks serve designs with make_model()'s model, then finalises. `jobs`: rank 0's
// threads per design it evaluates itself. An exception on rank 0 is printed as one
// "wedgeshift: error: ..." line and the workers are stopped (exit code 1).
int RunDesignMpi(const std::function<int(const DesignBatchRunner& runner, int ranks)>& rank0,
                 const std::function<std::unique_ptr<DesignModel>()>& make_model, std::size_t jobs);

}  // namespace wedgeshift
