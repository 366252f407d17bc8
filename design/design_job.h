#pragma once
// The design job API (Ceres' Solve(Options, Problem, Summary) shape): the actuator design
// optimisation of design/ (α, n and the rest, each design judged with its own robust
// calibrations). `wedgeshift design` is a thin caller. Writes, all-or-nothing (io/atomic_dir.h):
//   DIR/design.yaml                 the optimum as a `set:` overlay of hardware keys
//   DIR/calibrations/<shift>/       calibration.yaml, scenario.yaml (design + calibration)
//   DIR/calibrations/calibrations.dcm   every shift's calibration (ASAM DCM 2.0)
//   DIR/pareto.csv, DIR/evaluations.csv, DIR/summary.json, DIR/report.html, DIR/shifts/*.html
// The store of evaluated designs lives beside DIR, in DIR.designs.sqlite (outside the atomic
// folder, so that a killed run keeps it): the same call again resumes from it.
#include <cstddef>
#include <string>

#include "design/design_engine.h"
#include "io/progress.h"

namespace wedgeshift {

struct DesignOptions {
  std::string problem;
  std::string out_dir;   // empty: runs/design/<problem name>
  int jobs = 0;          // 0: every core
  bool restart = false;  // discard a store of a different problem
  // How batches of designs are evaluated (null: threads, `jobs`); under mpirun the MPI runner
  // (design/design_mpi.h), with `ranks` ranks (named in the log).
  const DesignBatchRunner* runner = nullptr;
  int ranks = 1;

  bool Validate(std::string* error) const;
};

struct DesignSummary {
  std::string name, dir;
  bool feasible = false;  // an optimum was found
  double objective = 0.0, paper_objective = 0.0;
  bool paper_feasible = false;
  std::size_t designs = 0, evaluated = 0, from_store = 0;
  double wall_time_s = 0.0;
  // "<name>: optimum objective f (paper design g), N designs (...), t s -> DIR/"
  std::string BriefReport() const;
};

// Throws InputError for a bad problem file, options or an output folder in use.
DesignSummary RunDesign(const DesignOptions& options, const JobObserver& observer = {});

}  // namespace wedgeshift
