#include "app/cli/optimise_command.h"

#include <iostream>
#include <memory>

#include "app/cli/job_options.h"
#include "io/progress.h"
#include "optim/optimise_batch.h"
#include "optim/optimise_job.h"
#include "optim/shift_problem.h"
#include "optim/solver.h"

namespace wedgeshift {
namespace {

// A problem file, or a batch file (`problems:`, optim/optimise_batch.h).
int RunOptimise(const ShiftOptimisationOptions& args) {
  TuneAllocatorForManyRuns();
  if (IsBatchFile(args.problem)) {
    JobObserver ob;
    ob.message = [](const std::string& line) { std::cout << line << std::flush; };
    const ShiftOptimisationBatchSummary b = RunShiftOptimisationBatch(args, ob);
    std::cout << b.BriefReport();
    return b.all_feasible ? 0 : 2;
  }
  const ShiftOptimisationSummary oc =
      RunShiftOptimisation(args, TerminalObserver("optimise " + LoadProblemFile(args.problem).name,
                                                  "evaluations", &std::cout));
  std::cout << oc.BriefReport();
  if (!oc.result.feasible) {
    std::cerr << "wedgeshift: optimise: " << oc.result.infeasible_reason << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

std::function<int()> AddOptimiseCommand(CLI::App& app) {
  auto args = std::make_shared<ShiftOptimisationOptions>();
  CLI::App* sub = app.add_subcommand(
      "optimise", "Optimise a shift calibration (problem file: data/optim/*.yaml); write "
                  "calibration.yaml, scenario.yaml, calibration.dcm, history.csv, summary.json, "
                  "report.html to --out");
  AddInputAndOut(sub, "PROBLEM", &args->problem,
                 "optimisation problem YAML (e.g. data/optim/upshift_1_2_slope_a.yaml)",
                 &args->out_dir, "output folder (default runs/optim/<problem name>)");
  sub->add_option("--solver", args->solver,
                  SolverNamesHelp() + "; default: the problem file's solver.name (auto without "
                  "one)");
  AddJobs(sub, &args->jobs, "threads evaluating points in parallel (default: every core)");
  sub->add_option("--max-evaluations", args->max_evaluations,
                  "simulations per start (default: the problem file's solver.max_evaluations)")
      ->check(CLI::Range(1, 10000000));
  sub->add_option("--starts", args->starts,
                  "multi-start count; auto: the distinct basins raced, up to 3 of them refined (default: solver.starts; auto: 8)")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--samples", args->samples,
                  "auto: points of the space-filling stage (default: solver.samples; 0 there: "
                  "12 per variable)")
      ->check(CLI::Range(1, 10000000));
  sub->add_option("--gradients", args->gradients,
                  "gradients for ipopt and the LD_ algorithms: exact (sensitivities; differences "
                  "where not differentiable) or finite_difference; default: solver.gradients");
  sub->add_flag("--fresh", args->fresh, "ignore DIR/evaluations.csv of an earlier run");
  return [sub, args]() { return *sub ? RunOptimise(*args) : -1; };
}

}  // namespace wedgeshift
