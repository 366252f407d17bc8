// Cost of exact gradients (issue 7): 10 parameters of the bench scenario (f) (1.5 s, 1 kHz,
// 27 contact / release / slope events) by one CVODES forward-sensitivity run, against one
// plain simulation and against central finite differences (2·10 plain runs). Run:
//   build/tests/wedgeshift_bench --benchmark_filter=Gradient
// The "10 parameters of one 1→2 shift" case is tests/bench/shift_gradient_bench.cc;
// this is the same measurement on the bench.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "io/scenario_file.h"
#include "core/sim/gradient.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

const std::vector<std::string> kWrt = {
    "bench.actuator.alpha_deg",   "bench.actuator.n",          "bench.actuator.k_wp_N_per_m",
    "bench.actuator.clutch.mu_s", "bench.actuator.clutch.mu_k", "bench.actuator.c_wp_Ns_per_m",
    "bench.actuator.S_wb0_m",     "bench.current.current_A[1]", "bench.current.time_s[1]",
    "bench.current.time_s[2]"};
const std::vector<std::string> kMetrics = {"final.F_n_N", "event.contact.time_s",
                                           "clutch.friction_work_J",
                                           "actuator.electrical_energy_J"};

Scenario Load() {
  Scenario sc;
  LoadScenarioFile(std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/f_bench_slope_a.yaml",
                   &sc);
  return sc;
}

void BM_GradientBenchPlain(benchmark::State& state) {
  const Scenario sc = Load();
  SimulateOptions o;
  o.keep_rows = false;
  for (auto _ : state) benchmark::DoNotOptimize(Simulate(sc, o));
}
BENCHMARK(BM_GradientBenchPlain)->Unit(benchmark::kMillisecond);

void BM_GradientBenchExact10(benchmark::State& state) {
  const Scenario sc = Load();
  GradientRequest rq;
  rq.wrt = kWrt;
  rq.metrics = kMetrics;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeGradient(sc, rq));
}
BENCHMARK(BM_GradientBenchExact10)->Unit(benchmark::kMillisecond);

void BM_GradientBenchCentralFD10(benchmark::State& state) {
  const Scenario sc = Load();
  for (auto _ : state)
    benchmark::DoNotOptimize(FiniteDifferenceGradient(sc, kWrt, kMetrics, 1e-5));
}
BENCHMARK(BM_GradientBenchCentralFD10)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wedgeshift
