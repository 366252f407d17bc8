#pragma once
// `wedgeshift design PROBLEM.yaml --out DIR [--jobs N] [--restart]`: flags → RunDesign
// (design/design_job.h) → print; under mpirun rank 0 searches and every rank evaluates.
#include <functional>

#include <CLI/CLI.hpp>

namespace wedgeshift {

// Adds the subcommand; the returned function runs it when selected (exit code: 0 a feasible
// optimum, 2 none) or returns -1 when it was not on the command line.
std::function<int()> AddDesignCommand(CLI::App& app);

}  // namespace wedgeshift
