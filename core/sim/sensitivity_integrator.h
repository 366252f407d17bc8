#pragma once
// Forward parametric sensitivities through a hybrid run (issue 7). CVODE (BDF) integrates the
// state and its sensitivities s_k = ∂x/∂p_k as one system Y = [x; s_1; …; s_np],
//   ẋ = f(t, x, p),   ṡ_k = f_x s_k + f_p,k,
// whose right-hand side is one AutoDiff evaluation of the model (values f, derivative k the
// k-th sensitivity's RHS). This is the simultaneous corrector of CVODES (Maly & Petzold 1996)
// written over CVODE: the Newton matrix keeps its block diagonal diag(I − γJ, …), so one LU of
// the m × m state block serves every sensitivity; the error test runs on the states, the
// quadratures and each sensitivity apart (the largest of their WRMS norms, as CVODES with
// CVodeSetSensErrCon), or on the states and quadratures alone with
// solver.sensitivity_error_control false. Why not CVODES' own staggered corrector: with the
// Debian SUNDIALS build (compiled without optimisation, core/sim/serial_vector_ops.h) its
// per-sensitivity vector and dense-solve loops made a 10-parameter gradient ≈ 10× a plain run;
// here the whole system runs through one set of compiled kernels (docs/gradients.md, "Cost").
//
// At every event and at every breakpoint the sensitivities jump as in Galán, Feehery & Barton,
// Appl. Numer. Math. 31 (1999) 17–47, eqs (29)–(31):
//   dτ/dp = −(g_x s⁻ + g_p) / (g_x f⁻)                       (a root g(x, p) = 0 at τ)
//   dτ/dp = ∂t_b/∂p                                          (a breakpoint, e.g. a knot time)
//   s⁺ = R_x s⁻ + R_p + (R_x f⁻ − f⁺) dτ/dp                 (reset map x⁺ = R(x⁻, p))
// with R_x s⁻ + R_p and R_x f⁻ from one AD evaluation of the model's reset map (identity at a
// breakpoint or a mode switch without a jump: then only (f⁻ − f⁺) dτ/dp remains), followed by
// CVodeReInit of the whole system.
//
// The plain Integrate (core/sim/cvode_integrator.h) is separate: a run without sensitivities
// costs what it did and gives the same numbers.
#include <functional>
#include <vector>

#include "core/sim/cvode_integrator.h"
#include "core/sim/sensitivity_system.h"
#include "core/sim/solver_options.h"

namespace wedgeshift {

// Sensitivities of the whole state: S[k * n + i] = ∂x_i/∂p_k (n = system.size()), fetched
// (interpolated) only when the observer calls `sensitivities()`.
using SensitivityObserver = std::function<void(
    double t, const double* x, const std::function<const double*()>& sensitivities)>;
// One per handled root: the time, which roots crossed (as OnRoots gets them), dτ/dp_k, and
// the state and sensitivities just after the jump.
using EventObserver = std::function<void(double t, const int* dirs,
                                         const std::vector<double>& dtau_dp, const double* x,
                                         const double* S)>;

// Twice per handled root (issue 20 §4, the metric window's event rows): just before the switch
// with x⁻ and just after it with x⁺, each with the total derivative of the state at the moving
// event time, D[k * n + i] = d x_i(τ(p)±)/dp_k = S±[k * n + i] + f±_i dτ/dp_k, and dτ/dp.
// Once per monitor root (OdeSystem::first_monitor_root: a signal's extremum, no switch), kMonitor,
// with D = S + f dτ/dp at its moving time.
enum class EventRowSide { kBefore, kAfter, kMonitor };
using EventRowObserver = std::function<void(double t, const double* x, const double* D,
                                            const std::vector<double>& dtau_dp,
                                            EventRowSide side)>;

struct SensitivityStats {
  SolverStats solver;
  long sens_rhs_evals = 0;     // RHS evaluations (each one AD evaluation: f and every f_x s_k + f_p,k)
  long jumps = 0;              // sensitivity jumps applied (events + moving breakpoints)
  long tangential_events = 0;  // g_x f⁻ ≈ 0 at an event: dτ/dp undefined (reported, set 0)
};

// params: the addresses of the SI parameter values (ResolveParameter(...).value); the model's
// AD evaluations read them through Par<AD>. param_scale[k]: typical |p_k| for the sensitivity
// tolerances (atol_S = atol · state scale / param_scale). x: x(t0) in, x(t_end) out; S: out,
// size n · params.size(). Samples as Integrate: t0, t0 + dt, ..., t_end, plus a row after
// every event. read (optional, params.size() entries): set to 1 for each parameter the model
// read through Par in any evaluation (one never read has a silent zero derivative).
// Throws SimulationError on failure.
// A sensitivity run saved at a root return before its switch, and resumed from there, as
// IntegrateCheckpoint (core/sim/cvode_integrator.h) for the plain run: the state, its
// sensitivities S, the counters, which parameters were read so far, where the loop stands and
// its stops. Bit-identical for the same reason (the saved switch restarts CVODES).
struct SensitivitySnapshot {
  StopLoopPosition at;
  std::vector<double> x, S;
  SensitivityStats stats;
  long evals = 0;
  std::vector<char> read;
  std::vector<double> stops;
};
struct SensitivityCheckpoint {
  std::function<bool(double t, const int* dirs)> save_here;  // as IntegrateCheckpoint's
  std::function<void(SensitivitySnapshot&& snapshot)> saved;
  // Not null: go on from it (the same system structure, parameters, t0, t_end, sample_dt,
  // options and stops as the run that saved it); x and S come back at t_end.
  const SensitivitySnapshot* resume = nullptr;
};

SensitivityStats IntegrateSensitivities(SensitivitySystem& system,
                                        const std::vector<const double*>& params,
                                        const std::vector<double>& param_scale, double t0,
                                        double t_end, std::vector<double>& x,
                                        std::vector<double>& S, const SolverOptions& options,
                                        double sample_dt, const SensitivityObserver& observer,
                                        const EventObserver& on_event,
                                        std::vector<char>* read = nullptr,
                                        const EventRowObserver& event_rows = {},
                                        const SensitivityCheckpoint& checkpoint = {});

}  // namespace wedgeshift
