#pragma once
// The optimiser's job API (Ceres' Solve(Options, Problem, Summary) shape): optimises the shift
// calibration a problem file describes (optim/problem_file.h) and writes DIR/calibration.yaml,
// scenario.yaml, calibration.dcm, history.csv, summary.json, report.html and evaluations.csv
// (a copy of the evaluation cache DIR.evaluations.csv a rerun resumes from). DIR is written as
// a whole by one writer at a time (io/atomic_dir.h). `wedgeshift optimise` and the Python module are
// thin callers of RunShiftOptimisation / RunShiftOptimisationBatch.
//
//   ShiftOptimisationOptions o;  o.problem = "data/optim/upshift_1_2_slope_a.yaml";
//   std::string why;  if (!o.Validate(&why)) ...;
//   ShiftOptimisationSummary s = RunShiftOptimisation(o, TerminalObserver(...));
//   std::cout << s.BriefReport();
#include <string>
#include <vector>

#include "core/shift/shift_calibration.h"
#include "io/progress.h"
#include "optim/solver.h"

namespace wedgeshift {

struct ShiftOptimisationOptions {
  std::string problem;         // the problem (or batch) file
  std::string out_dir;         // empty: runs/optim/<problem name>
  std::string solver;          // empty: the problem file's
  int jobs = 0;                // 0: every core
  int max_evaluations = 0;     // 0: the problem file's
  int starts = 0;              // 0: the problem file's
  int samples = 0;             // auto's space-filling points; 0: the problem file's
  std::string gradients;       // empty: the problem file's solver.gradients
  bool fresh = false;          // ignore DIR.evaluations.csv and DIR/evaluations.csv

  // False with the reason (naming the option) when a value is out of its range; the problem
  // file's own checks run when it is loaded.
  bool Validate(std::string* error) const;
};

struct ShiftOptimisationSummary {
  std::string name, dir;
  ShiftCalibration calibration;  // the best feasible (or least violation) calibration
  OptimResult result;
  std::size_t resumed_evaluations = 0;  // taken from DIR/evaluations.csv of an earlier run
  std::string summary_json;             // DIR/summary.json as written
  // One line: "<name>: feasible, objective a -> b, N evaluations, t s, status -> DIR/".
  std::string BriefReport() const;
};

// The entries of an optimise folder written before AtomicDir (it may be replaced).
class ShiftProblem;
std::vector<std::string> OptimiseFolderFiles(const ShiftProblem& problem);

// One problem: optimises and writes DIR. Throws InputError for a bad problem file or options.
ShiftOptimisationSummary RunShiftOptimisation(const ShiftOptimisationOptions& options,
                                              const JobObserver& observer = {});

}  // namespace wedgeshift
