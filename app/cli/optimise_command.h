#pragma once
// `wedgeshift optimise PROBLEM.yaml --out DIR [--solver ipopt | nlopt:ALGORITHM] [--jobs N]
//  [--gradients exact | finite_difference]`
// (issue 6): optimises the shift calibration a problem file describes (optim/problem_file.h)
// and writes DIR/calibration.yaml, scenario.yaml, calibration.dcm, history.csv, summary.json,
// report.html and evaluations.csv (the evaluation cache a rerun resumes from).
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "core/shift/shift_calibration.h"
#include "optim/solver.h"

namespace wedgeshift {

struct OptimiseArgs {
  std::string problem;
  std::string out_dir;
  std::string solver;          // empty: the problem file's
  int jobs = 0;                // 0: every core
  int max_evaluations = 0;     // 0: the problem file's
  int starts = 0;              // 0: the problem file's
  int samples = 0;             // auto's space-filling points; 0: the problem file's
  std::string gradients;       // empty: the problem file's solver.gradients
  bool fresh = false;          // ignore DIR/evaluations.csv
};

// Adds the subcommand; the returned function runs it when it was selected and returns the exit
// code (0 feasible, 2 no feasible point; errors are thrown for main() to print), or -1 when the
// subcommand was not on the command line.
std::function<int()> AddOptimiseCommand(CLI::App& app);

// A problem file, or a batch file (`problems:`, app/cli/optimise_batch.h).
int RunOptimise(const OptimiseArgs& args, std::ostream& out);

// One problem: optimises and writes DIR; returns what the batch needs.
struct OptimiseOutcome {
  std::string name, dir;
  ShiftCalibration calibration;  // the best feasible (or least violation) calibration
  OptimResult result;
};
OptimiseOutcome OptimiseOne(const OptimiseArgs& args, std::ostream& out, bool show_progress);

}  // namespace wedgeshift
