#pragma once
// `wedgeshift design PROBLEM.yaml --out DIR [--jobs N] [--restart]` (issue 10): the actuator
// design optimisation of design/ (α, n and the rest, each design judged with its own
// robust calibrations). Writes, all-or-nothing (io/atomic_dir.h):
//   DIR/design.yaml                 the optimum as a `set:` overlay of hardware keys
//   DIR/calibrations/<shift>/       calibration.yaml, scenario.yaml (design + calibration)
//   DIR/calibrations/calibrations.dcm   every shift's calibration (ASAM DCM 2.0)
//   DIR/pareto.csv, DIR/evaluations.csv, DIR/summary.json, DIR/report.html, DIR/shifts/*.html
// The store of evaluated designs lives beside DIR, in DIR.designs.sqlite (outside the atomic
// folder, so that a killed run keeps it): the same command again resumes from it.
#include <functional>
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "design/design_engine.h"

namespace wedgeshift {

struct DesignArgs {
  std::string problem;
  std::string out_dir;
  int jobs = 0;          // 0: every core
  bool restart = false;  // discard a store of a different problem
};

// Adds the subcommand; the returned function runs it when selected (exit code: 0 a feasible
// optimum, 2 none) or returns -1 when it was not on the command line.
std::function<int()> AddDesignCommand(CLI::App& app);

// `runner`: how batches of designs are evaluated (null: threads, --jobs); `ranks`: MPI ranks
// (named in the log). Under mpirun the subcommand runs this on rank 0 with the MPI runner.
int RunDesign(const DesignArgs& args, std::ostream& out, const DesignBatchRunner* runner = nullptr,
              int ranks = 1);

}  // namespace wedgeshift
