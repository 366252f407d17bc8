// Wall time of a bench fit (issue 8): 8 parameters (μ_s, μ_k, ς, ξ, k_wp, c_wp, S_wb0, K_t)
// on one 10 s bench log at 1 kHz (10 001 samples, force and motor angle fitted at 1 kHz),
// central differences or exact Jacobians (Arg) on 2 threads, starting 3-8 % off the truth. The log is written once by
// synth-log into a temporary folder. Run:
//   build/tests/wedgeshift_bench --benchmark_filter=Fit
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "calib/fit.h"
#include "calib/fit_model.h"
#include "calib/fit_problem.h"
#include "calib/synth_log.h"

namespace wedgeshift {
namespace {

const std::string kTruth =
    "  bench.actuator.clutch.mu_s: 0.15\n  bench.actuator.clutch.mu_k: 0.11\n"
    "  bench.actuator.clutch.varsigma_s_per_rad: 5.0\n  bench.actuator.clutch.xi_s_per_m: 120\n"
    "  bench.actuator.k_wp_N_per_m: 1.2e+6\n  bench.actuator.c_wp_Ns_per_m: 150\n"
    "  bench.actuator.S_wb0_m: 0.0021\n  bench.actuator.K_t_Nm_per_A: 0.027\n";

std::string Setup(const std::string& jacobian, double jacobian_rtol) {
  const std::string d = (std::filesystem::temp_directory_path() / "wedgeshift_fit_bench").string();
  std::filesystem::create_directories(d);
  const std::string src = WEDGESHIFT_SOURCE_DIR;
  std::ofstream(d + "/spec.yaml")
      << "scenario: " << src << "/data/scenarios/f_bench_slope_a.yaml\ntruth:\n" << kTruth
      << "  bench.actuator.eta_worm: 0.9\n  bench.actuator.T_c_m_Nm: 0.002\n"
      << "seed: 5\nsample_rate_Hz: 1000\njitter_s: 5.0e-5\nseparator: \";\"\nmapping: map.yaml\n"
         "time: {column: \"t [ms]\", scale: 1.0e-3}\ncolumns:\n"
         "  - {signal: current_cmd_A, column: \"I [mA]\", scale: 1.0e-3, resolution: 1}\n"
         "  - {signal: theta_m_rad, column: \"enc [rad]\", sigma: 0.02}\n"
         "  - {signal: F_n_N, column: \"F [N]\", sigma: 15}\n"
         "logs:\n  - name: log\n    t_end_s: 10\n    set:\n      bench.plate_speed: 5\n"
         "      bench.current: {time_s: [0, 0.05, 2, 2.05, 4, 4.05, 6, 6.05, 8, 8.05], "
         "current_A: [0, 1.5, 1.5, 3.0, 3.0, 1.0, 1.0, 2.5, 2.5, 0.5]}\n";
  WriteSynthLogs(d + "/spec.yaml", d);
  std::ofstream(d + "/problem.yaml")
      << "scenario: " << src << "/data/scenarios/f_bench_slope_a.yaml\nsample_rate_Hz: 1000\n"
      << "logs:\n  - {file: log.csv, mapping: map.yaml, set: {bench.actuator.eta_worm: 0.9, "
         "bench.actuator.T_c_m_Nm: 0.002, bench.plate_speed: 5}}\n"
         "drive:\n  - {signal: current_cmd_A, profile: bench.current, tolerance: 0.0006}\n"
         "fit:\n  - {signal: F_n_N, sigma: 15}\n  - {signal: theta_m_rad, sigma: 0.02}\n"
         "parameters:\n"
         "  - {name: bench.actuator.clutch.mu_s, initial: 0.147, lower: 0.08, upper: 0.3}\n"
         "  - {name: bench.actuator.clutch.mu_k, initial: 0.113, lower: 0.05, upper: 0.2}\n"
         "  - {name: bench.actuator.clutch.varsigma_s_per_rad, initial: 5.15, lower: 0.5, upper: 50}\n"
         "  - {name: bench.actuator.clutch.xi_s_per_m, initial: 117, lower: 10, upper: 1000}\n"
         "  - {name: bench.actuator.k_wp_N_per_m, initial: 1.25e+6, lower: 3.0e+5, upper: 5.0e+6}\n"
         "  - {name: bench.actuator.c_wp_Ns_per_m, initial: 140, lower: 1, upper: 2000}\n"
         "  - {name: bench.actuator.S_wb0_m, initial: 0.00205, lower: 0.001, upper: 0.004}\n"
         "  - {name: bench.actuator.K_t_Nm_per_A, initial: 0.026, lower: 0.01, upper: 0.06}\n"
         "solver: {threads: 2, progress: false, jacobian: " << jacobian
      << ", jacobian_rtol: " << jacobian_rtol << "}\n";
  return d + "/problem.yaml";
}

// Arg: 0 = central differences (2 × 8 runs per Jacobian), k > 0 = exact Jacobians from the
// forward sensitivities at jacobian_rtol 10^−k (calib/exact_jacobian.h). CPU time is the
// process's (all threads).
void BM_FitBench8Params10kSamples(benchmark::State& state) {
  const int k = int(state.range(0));
  const PreparedFit fit =
      PrepareFit(LoadFitProblem(Setup(k == 0 ? "central" : "exact", k == 0 ? 1e-9 : std::pow(10.0, -k))));
  FitResult r;
  for (auto _ : state) r = SolveFit(fit);
  state.counters["iterations"] = r.iterations;
  state.counters["simulations"] = double(r.simulations);
  state.counters["sensitivity_runs"] = double(r.sensitivity_runs);
  state.counters["residuals"] = double(r.residuals);
  state.counters["s2"] = r.residual_variance;
  state.counters["cost"] = r.cost_final;
  state.counters["converged"] = r.converged ? 1 : 0;
  state.counters["jacobians"] = double(r.jacobian_evaluations);
}
BENCHMARK(BM_FitBench8Params10kSamples)
    ->Arg(0)->Arg(7)->Arg(8)->Arg(9)
    ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime()->MeasureProcessCPUTime();

// Issue 23: the shipped rough-start problem (data/fits/rough_start_fit.yaml: 2 bench logs,
// 8 variables, 30–45 % off the truth, μ_s unseen and held), whose single solve fails the basin
// test and which the continuation over the data (4 stages) brings to the truth. Arg: 1 = auto
// continuation (default), 0 = off (the single solve alone, WRONG_BASIN / NO_CONVERGENCE).
void BM_FitRoughStart(benchmark::State& state) {
  FitProblem p = LoadFitProblem(std::string(WEDGESHIFT_SOURCE_DIR) + "/data/fits/rough_start_fit.yaml");
  p.solver.progress = false;
  p.solver.continuation = state.range(0) ? "auto" : "off";
  const PreparedFit fit = PrepareFit(p);
  FitResult r;
  for (auto _ : state) r = SolveFit(fit);
  state.counters["iterations"] = r.iterations;
  state.counters["stages"] = double(r.stages.size());
  state.counters["simulations"] = double(r.simulations);
  state.counters["s2"] = r.residual_variance;
  state.counters["trustworthy"] = r.trustworthy ? 1 : 0;
}
BENCHMARK(BM_FitRoughStart)->Arg(1)->Arg(0)
    ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace
}  // namespace wedgeshift
