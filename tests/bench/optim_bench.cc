// Issue 6: one evaluation of the optimiser's path on the 1->2 shift-only scenario (set the free
// variables -> CheckConfig -> simulate -> metrics -> objective and constraints), as the solvers
// call it, and the cost of the re-check of a set (issue 11 §4) on its own.
// Run: build/tests/wedgeshift_bench --benchmark_filter=Optim --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <string>

#include "app/io/scenario_file.h"
#include "core/common/config_check.h"
#include "optim/shift_problem.h"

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
BENCHMARK(BM_OptimEvaluation1to2)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimCheckConfigScenario)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wedgeshift
