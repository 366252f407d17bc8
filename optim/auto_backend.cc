// The back end `auto` (registered in solver_registry.cc): its own stages (optim/auto_solver.cc,
// RunAuto) instead of the multi-start loop; not nestable, as its parallel stages and budget
// are a whole job's.
#include "optim/solver_backend.h"
#include "optim/solver_internal.h"

namespace wedgeshift {
namespace optim_internal {

const SolverBackend& AutoBackend() {
  static const SolverBackend b = [] {
    SolverBackend s;
    s.name = "auto";
    s.summary = "the default: space-filling samples, local polish of the best basins, Ipopt "
                "where differentiable";
    s.nestable = false;
    // Its Ipopt stage skips a problem without gradients (and says so), so auto never needs them.
    s.takes_gradients = [](const std::string&) { return false; };
    // Its basins' polish (o.max_evaluations each) after the space-filling stage.
    s.budget = [](const OptimOptions& o, std::size_t n) {
      return o.max_evaluations * (o.starts > 0 ? o.starts : kAutoBasins) +
             (o.samples > 0 ? o.samples : kAutoSamplesPerVariable * n);
    };
    s.without_gradients =
        "solver auto runs its sample, local and restart stages and skips its exact-gradient "
        "(ipopt) stage";
    s.run = [](const BackendRun& run, OptimResult* r) {
      return RunAuto(run.t, *run.y0, *run.o, &r->iterations, &r->stages);
    };
    return s;
  }();
  return b;
}

}  // namespace optim_internal
}  // namespace wedgeshift
