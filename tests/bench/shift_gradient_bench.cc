// Cost of exact gradients through one 1→2 shift (issue 7: "the gradient of 10 parameters of
// one 1→2 shift costs ≤ 4× the plain simulation; central FD costs 21×"): scenario (a) from the
// command on (data/scenarios/a_shift_only_1_2.yaml, 0.75 s, 19 events), the calibration
// optimiser's metrics, 10 parameters mixing hardware and calibration. Both runs at the
// scenario's own tolerances (rtol 1e-7) and at the tolerance the step study uses for
// gradients (1e-9). Run:
//   build/tests/wedgeshift_bench --benchmark_filter=ShiftGradient
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "core/sim/gradient.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

const std::string kP = "powertrain.";
const std::vector<std::string> kWrt = {
    kP + "wedge_actuators[0].hardware.alpha_deg",  kP + "wedge_actuators[0].hardware.n",
    kP + "wedge_actuators[0].hardware.clutch.mu_k", kP + "engine.J_e_kgm2",
    kP + "vehicle.k_v_Nm_per_rad",                 kP + "shift.phases.torque.oncoming_force.F_n_N[1]",
    kP + "shift.phases.inertia.oncoming_force.F_n_N[0]",
    kP + "shift.phases.inertia.oncoming_force.F_n_N[1]",
    kP + "shift.phases.inertia.oncoming_force.time_s[1]",
    kP + "shift.phases.inertia.oncoming_force.F_n_N[2]"};
const std::vector<std::string> kMetrics = {
    "shift.shift_time_s",     "shift.jerk_rms_m_s3",        "shift.friction_energy.CB26_J",
    "shift.engine_flare_rpm", "shift.output_torque_dip_Nm", "shift.tie_up_torque_Nm"};

Scenario Load(double rtol) {
  Scenario sc;
  LoadScenarioFile(std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/a_shift_only_1_2.yaml",
                   &sc, Overrides::Parse({std::string("solver.rtol=") + (rtol < 5e-8 ? "1e-9" : "1e-7")}));
  return sc;
}

void BM_ShiftGradientPlain(benchmark::State& state) {
  const Scenario sc = Load(state.range(0) == 7 ? 1e-7 : 1e-9);
  SimulateOptions o;
  o.keep_rows = false;
  for (auto _ : state) benchmark::DoNotOptimize(Simulate(sc, o));
}
BENCHMARK(BM_ShiftGradientPlain)->Arg(7)->Arg(9)->Unit(benchmark::kMillisecond);

void BM_ShiftGradientExact10(benchmark::State& state) {
  const Scenario sc = Load(state.range(0) == 7 ? 1e-7 : 1e-9);
  GradientRequest rq;
  rq.wrt = kWrt;
  rq.metrics = kMetrics;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeGradient(sc, rq));
}
BENCHMARK(BM_ShiftGradientExact10)->Arg(7)->Arg(9)->Unit(benchmark::kMillisecond);

// The same with solver.sensitivity_error_control = false (steps chosen for the states only).
void BM_ShiftGradientExact10NoSensErrCon(benchmark::State& state) {
  Scenario sc = Load(1e-7);
  sc.solver.sensitivity_error_control = false;
  GradientRequest rq;
  rq.wrt = kWrt;
  rq.metrics = kMetrics;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeGradient(sc, rq));
}
BENCHMARK(BM_ShiftGradientExact10NoSensErrCon)->Unit(benchmark::kMillisecond);

void BM_ShiftGradientCentralFD10(benchmark::State& state) {
  const Scenario sc = Load(state.range(0) == 7 ? 1e-7 : 1e-9);
  for (auto _ : state)
    benchmark::DoNotOptimize(FiniteDifferenceGradient(sc, kWrt, kMetrics, 1e-4));
}
BENCHMARK(BM_ShiftGradientCentralFD10)->Arg(7)->Arg(9)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wedgeshift
