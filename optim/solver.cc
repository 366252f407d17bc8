// Optimise(): the initial point, then the back end of the solver name (optim/solver_backend.h);
// RunStarts, the multi-start loop of ipopt and nlopt: (start 0 from the initial point, the
// others from seeded Latin-hypercube points). The best feasible point of all is kept.
#include "optim/solver.h"

#include <algorithm>
#include <numeric>
#include <random>

#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/common/sampler_registry.h"
#include "optim/solver_backend.h"

namespace wedgeshift {

std::vector<std::string> GradientModeNames() { return {"exact", "finite_difference"}; }

void CheckGradientMode(const std::string& mode) {
  const std::vector<std::string> modes = GradientModeNames();
  if (std::find(modes.begin(), modes.end(), mode) == modes.end())
    throw InputError("--gradients " + mode + ": unknown" + DidYouMean(mode, modes) +
                     "; allowed: " + JoinList(modes));
}

void CheckSolverName(const std::string& solver, const std::string& what) {
  CheckSolverNameAt(what, solver);  // the one check (optim/solver_registry.cc)
}

namespace optim_internal {

std::string RunStarts(const BackendRun& run, const std::string& method, const StartFn& start,
                      OptimResult* r) {
  Tracker& t = *run.t;
  const OptimOptions& o = *run.o;
  NlpProblem* problem = run.problem;
  std::vector<std::vector<double>> starts = {*run.y0};
  if (o.starts > 1)
    for (const auto& x :
         ScaleToBox(SpaceFillingBatch("lhs", static_cast<int>(problem->lower().size()),
                                      static_cast<long>(o.starts - 1), o.seed),
                    problem->lower(), problem->upper()))
      starts.push_back(t.ToY(problem->Repair(x)));
  std::string status;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    t.set_start(k);
    t.set_budget(t.spent() + o.max_evaluations);
    t.BeginStage();
    std::size_t it = 0;
    std::string s;
    // A start that fails (NLopt's invalid argument, a solver exception) is recorded with its
    // reason and the run goes on: the answer is the best feasible point of all starts.
    try {
      s = start(starts[k], &it);
    } catch (const std::exception& e) {
      s = std::string("failed: ") + e.what();
      ++r->failed_starts;
    }
    r->iterations += it;
    r->stages.push_back(t.EndStage("start", k, method, s));
    status += (status.empty() ? "" : "; ") +
              (starts.size() > 1 ? "start " + std::to_string(k) + ": " : std::string()) + s;
  }
  return status;
}

std::size_t MultiStartBudget(const OptimOptions& o, std::size_t) {
  return o.max_evaluations * (o.starts > 0 ? o.starts : 1);
}

}  // namespace optim_internal

OptimResult Optimise(NlpProblem* problem, const OptimOptions& o, const ProgressFn& progress) {
  using namespace optim_internal;
  CheckGradientMode(o.gradients);
  CheckSolverName(o.solver, "--solver");
  BackendRun run;
  const SolverBackend* backend = FindSolverBackend(o.solver, &run.argument);
  if (problem->num_variables() == 0) throw InputError("the problem has no free variables");
  Tracker t(problem, o, progress);
  OptimResult r;
  r.solver = o.solver;
  // The initial point as given (the hand calibration; what "before" reports), and the start
  // the solvers get: repaired onto the bounds and the knot order (NLopt rejects a start
  // outside its bounds with "invalid argument").
  r.x0 = problem->initial();
  const std::vector<double> y_given = t.ToY(r.x0);
  r.value0 = t.Value(y_given.data());
  t.Iterate(y_given.data(), 0);
  const std::vector<double> y0 = t.ToY(problem->Repair(r.x0));
  run.problem = problem;
  run.t = &t;
  run.y0 = &y0;
  run.o = &o;
  const std::string status = backend->run(run, &r);
  t.FillResult(&r);
  r.status = status;
  return r;
}

}  // namespace wedgeshift
