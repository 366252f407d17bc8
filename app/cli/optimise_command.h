#pragma once
// `wedgeshift optimise PROBLEM.yaml --out DIR [--solver ipopt | nlopt:ALGORITHM] [--jobs N]
//  [--gradients exact | finite_difference]`: flags → RunShiftOptimisation or
// RunShiftOptimisationBatch (optim/optimise_job.h, optim/optimise_batch.h) → print.
#include <functional>

#include <CLI/CLI.hpp>

namespace wedgeshift {

// Adds the subcommand; the returned function runs it when it was selected and returns the exit
// code (0 feasible, 2 no feasible point; errors are thrown for main() to print), or -1 when the
// subcommand was not on the command line.
std::function<int()> AddOptimiseCommand(CLI::App& app);

}  // namespace wedgeshift
