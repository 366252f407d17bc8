// Issue 6: one evaluation of the optimiser's path on the 1->2 shift-only scenario (set the free
// variables -> CheckConfig -> simulate -> metrics -> objective and constraints), as the solvers
// call it, and the cost of the re-check of a set (issue 11 §4) on its own.
// Run: build/tests/wedgeshift_bench --benchmark_filter=Optim --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <string>

#include "io/scenario_file.h"
#include "core/common/config_check.h"
#include "optim/shift_problem.h"
#include "optim/solver.h"

namespace wedgeshift {
namespace {

const std::string kProblem = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/optim/upshift_1_2_slope_a.yaml";

void BM_OptimEvaluation1to2(benchmark::State& state) {
  if (state.range(0) == 1) TuneAllocatorForManyRuns();  // as `wedgeshift optimise` does
  const ProblemFile pf = LoadProblemFile(kProblem);
  ShiftProblem p(pf, kProblem, 1);
  std::vector<double> x = p.initial();
  double k = 0;
  for (auto _ : state) {
    x[1] = p.initial()[1] + 1e-9 * ++k;  // a new point each time: no cache hit
    const PointValue v = p.EvaluateMany({x}).front();
    if (!v.ok) {
      state.SkipWithError(v.reason.c_str());
      break;
    }
    benchmark::DoNotOptimize(v.f);
  }
}

void BM_OptimCheckConfigScenario(benchmark::State& state) {
  Scenario sc;
  LoadScenarioFile(std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/a_shift_only_1_2.yaml", &sc);
  for (auto _ : state) CheckConfig(&sc, "point");
}

// Arg 0: the default allocator; arg 1: tuned as the optimise command runs it (process-wide,
// so run arg 0 first, as registered).
// The whole 1->2 optimisation per solver, 2 threads, the problem file's cap (150 evaluations):
// wall time per run, and the evaluations and objective as counters (README table).
// Issue 7: ipopt and LD_SLSQP with exact gradients (the default, sensitivity runs) and with
// central differences (_fd); counters exact_gradients and fd_fallbacks say what was used.
void BM_Optimise1to2(benchmark::State& state, const std::string& solver,
                     const std::string& gradients = "exact") {
  TuneAllocatorForManyRuns();
  const ProblemFile pf = LoadProblemFile(kProblem);
  OptimResult r;
  for (auto _ : state) {
    ShiftProblem p(pf, kProblem, 2);
    OptimOptions o;
    o.solver = solver;
    o.max_evaluations = static_cast<std::size_t>(pf.solver.max_evaluations);
    o.max_iterations = static_cast<std::size_t>(pf.solver.max_iterations);
    o.tol = pf.solver.tol;
    o.gradients = gradients;
    r = Optimise(&p, o);
  }
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
  state.counters["objective_before"] = r.value0.f;
  state.counters["objective_after"] = r.value.f;
  state.counters["feasible"] = r.feasible ? 1 : 0;
  state.counters["exact_gradients"] = static_cast<double>(r.exact_gradients);
  state.counters["fd_fallbacks"] = static_cast<double>(r.fd_fallbacks);
  state.counters["cpu_s"] = r.cpu_time_s;
}
BENCHMARK_CAPTURE(BM_Optimise1to2, ipopt, std::string("ipopt"))
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_Optimise1to2, LN_BOBYQA, std::string("nlopt:LN_BOBYQA"))
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_Optimise1to2, LN_COBYLA, std::string("nlopt:LN_COBYLA"))
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_Optimise1to2, LD_SLSQP, std::string("nlopt:LD_SLSQP"))
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_Optimise1to2, ipopt_fd, std::string("ipopt"), std::string("finite_difference"))
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_Optimise1to2, LD_SLSQP_fd, std::string("nlopt:LD_SLSQP"),
                  std::string("finite_difference"))
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// Only along the problem's free parameters (what the optimiser runs before each evaluation).
void BM_OptimCheckConfigAlongVariables(benchmark::State& state) {
  const ProblemFile pf = LoadProblemFile(kProblem);
  Scenario sc;
  LoadScenarioFile(std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/a_shift_only_1_2.yaml", &sc);
  std::vector<std::vector<std::string>> changed;
  for (const FreeVariable& v : pf.variables) changed.push_back(SplitParameterPath(v.parameter));
  for (auto _ : state) CheckConfigAlong(&sc, "point", changed);
}
BENCHMARK(BM_OptimCheckConfigAlongVariables)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_OptimEvaluation1to2)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimCheckConfigScenario)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wedgeshift
