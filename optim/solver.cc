// Optimise(): the initial point, then one solver run per start (start 0 from the initial point,
// the others from seeded Latin-hypercube points), the best feasible point of all kept.
#include "optim/solver.h"

#include <algorithm>
#include <numeric>
#include <random>

#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/common/samplers.h"
#include "optim/solver_internal.h"

namespace wedgeshift {

std::vector<std::string> GradientModeNames() { return {"exact", "finite_difference"}; }

void CheckGradientMode(const std::string& mode) {
  const std::vector<std::string> modes = GradientModeNames();
  if (std::find(modes.begin(), modes.end(), mode) == modes.end())
    throw InputError("--gradients " + mode + ": unknown" + DidYouMean(mode, modes) +
                     "; allowed: " + JoinList(modes));
}

OptimResult Optimise(NlpProblem* problem, const OptimOptions& o, const ProgressFn& progress) {
  using namespace optim_internal;
  CheckGradientMode(o.gradients);
  const bool ipopt = o.solver == "ipopt";
  std::string algorithm;
  if (!ipopt) {
    if (o.solver.rfind("nlopt:", 0) != 0)
      throw InputError("--solver " + o.solver +
                       ": unknown solver; allowed: ipopt, nlopt:<ALGORITHM> (e.g. nlopt:LN_BOBYQA)");
    algorithm = o.solver.substr(6);
    CheckNloptAlgorithm(algorithm);
  }
  if (problem->num_variables() == 0) throw InputError("the problem has no free variables");
  Tracker t(problem, o, progress);
  OptimResult r;
  r.solver = o.solver;
  r.x0 = problem->initial();
  const std::vector<double> y0 = t.ToY(r.x0);
  r.value0 = t.Value(y0.data());
  t.Iterate(y0.data(), 0);

  std::vector<std::vector<double>> starts = {y0};
  if (o.starts > 1)
    for (const auto& x : ScaleToBox(LatinHypercube(static_cast<int>(problem->lower().size()),
                                                   static_cast<long>(o.starts - 1), o.seed, 1),
                                    problem->lower(), problem->upper()))
      starts.push_back(t.ToY(x));
  std::string status;
  std::size_t iterations = 0;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    t.set_start(k);
    t.set_budget(t.spent() + o.max_evaluations);
    std::size_t it = 0;
    const std::string s = ipopt ? RunIpopt(&t, starts[k], o, &it, &r.derivative_test_output)
                                : RunNlopt(&t, starts[k], o, algorithm, &it);
    iterations += it;
    status += (status.empty() ? "" : "; ") +
              (starts.size() > 1 ? "start " + std::to_string(k) + ": " : std::string()) + s;
  }
  t.FillResult(&r);
  r.status = status;
  r.iterations = iterations;
  return r;
}

}  // namespace wedgeshift
