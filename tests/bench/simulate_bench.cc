// Wall time of the simulator core on the shipped scenarios: a 1.5 s bench run and a 2 s
// powertrain run in a fixed gear with throttle steps (issue 2), one 1->2 shift (issue 3). Counters: CVODE steps, RHS and
// Jacobian evaluations per run. Run: build/tests/wedgeshift_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <string>

#include "io/scenario_file.h"
#include "io/yaml_archive.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

Scenario Load(const std::string& name, double sample_rate_Hz) {
  Scenario sc;
  LoadScenarioFile(std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/" + name + ".yaml", &sc);
  sc.sample_rate = sample_rate_Hz;
  return sc;
}

void RunScenario(benchmark::State& state, const std::string& name, double rtol = 0.0) {
  // Sample rate of the argument (Hz); 1 Hz isolates the integration from the sampling.
  Scenario sc = Load(name, static_cast<double>(state.range(0)));
  if (rtol > 0) sc.solver.rtol = rtol;
  SolverStats last;
  for (auto _ : state) {
    const SimulateOutcome r = Simulate(sc);
    if (!r.ok()) {
      state.SkipWithError(r.error.c_str());
      break;
    }
    last = r.result.stats;
    benchmark::DoNotOptimize(r.result.trajectory.rows.data());
  }
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["rhs"] = static_cast<double>(last.rhs_evals);
  state.counters["jac"] = static_cast<double>(last.jac_evals);
  state.counters["events"] = static_cast<double>(last.events);
}

void BM_Bench1p5s(benchmark::State& state) { RunScenario(state, "f_bench_slope_a"); }
void BM_PowertrainGear1ThrottleSteps2s(benchmark::State& state) {
  RunScenario(state, "gear1_throttle_steps");
}

// Issue 3: one complete 1->2 shift, command to lock + 0.3 s (scenario (a) from 3.09 s).
void BM_Shift1to2(benchmark::State& state) { RunScenario(state, "a_shift_only_1_2"); }

// The same shift at rtol 1e-4: the shift time agrees with rtol 1e-6 to 2e-5 s (README).
void BM_Shift1to2Rtol1e4(benchmark::State& state) {
  RunScenario(state, "a_shift_only_1_2", 1e-4);
}

BENCHMARK(BM_Shift1to2)->Arg(1)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Shift1to2Rtol1e4)->Arg(1)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bench1p5s)->Arg(1)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PowertrainGear1ThrottleSteps2s)->Arg(1)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wedgeshift

BENCHMARK_MAIN();
