#pragma once
// The fit's job API (Ceres' Solve(Options, Problem, Summary) shape, as optim/optimise_job.h):
// prepares a loaded fit problem against the model (calib/fit_model.h), fits it
// (calib/fit.h: SolveFit) and writes DIR/fitted.yaml, summary.json, residuals.csv and
// report.html (calib/fit_output.h). `wedgeshift fit` and the Python module are thin callers.
//
//   FitProblem p = LoadFitProblem("data/fits/bench_fit.yaml");
//   FitOptions o;  o.threads = 2;
//   std::string why;  if (!o.Validate(&why)) ...;
//   FitSummary s = RunFit(o, p, TerminalObserver("fit", "iterations", &std::cout));
//   std::cout << s.FullReport();
#include <string>
#include <vector>

#include "calib/fit.h"
#include "calib/fit_problem.h"
#include "io/progress.h"

namespace wedgeshift {

struct FitOptions {
  std::string out_dir;        // empty: runs/fit_<problem name>
  bool write_outputs = true;  // false: nothing is written; the summary holds the results
  int threads = 0;            // simulations run in parallel; 0: the problem's solver.threads
  int max_iterations = 0;     // 0: the problem's solver.max_iterations
  // Progress reports through the observer (also only when the problem's solver.progress is on).
  bool progress = true;

  // False with the reason (naming the option) when a value is out of its range; the problem
  // file's own checks ran when it was loaded (LoadFitProblem).
  bool Validate(std::string* error) const;
};

// How many knots a drive profile took in one log (for the report).
struct FitDriveKnots {
  std::string log, signal;
  int knots = 0;
};

struct FitSummary {
  std::string name;
  std::string dir;            // the output folder ("" when nothing was written)
  std::size_t logs = 0, blocks = 0, residuals = 0, variables = 0;
  std::vector<std::string> data_warnings;  // of the prepared logs (gaps, dead sensors)
  std::vector<FitDriveKnots> drive_knots;
  FitResult result;
  std::string summary_json;   // DIR/summary.json's text (also when nothing was written)

  // "<name>: N logs, N residual blocks, N residuals, N variables" (no newline).
  std::string BriefReport() const;
  // The lines `wedgeshift fit` prints after the fit: the starts, Jacobian sources, stages,
  // the status, Ceres' counts, every parameter with σ and 95 % interval, the warnings.
  std::string FullReport() const;
  // 0 a trustworthy fit (CONVERGED), 3 results but not trustworthy (the status says why),
  // 1 FAILURE.
  int ExitCode() const;
};

// Throws InputError for bad options (naming the option), a problem that does not fit the
// model (PrepareFit) or an output folder that cannot be written (locked before the logs are
// read: a second fit into DIR is refused at once); SimulationError when the model cannot run
// at the initial values. The observer gets the BriefReport and the data warnings as messages
// before the fit, and the iterations as progress (total: max_iterations, an upper bound).
FitSummary RunFit(const FitOptions& options, const FitProblem& problem,
                  const JobObserver& observer = {});

}  // namespace wedgeshift
