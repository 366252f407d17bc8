#include "core/sim/sensitivity_integrator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/common/error.h"
#include "core/common/parameter_seed.h"
#include "core/sim/cvode_stop_loop.h"
#include "core/sim/cvode_support.h"
#include "core/sim/dense_linear_solver.h"
#include "core/sim/serial_vector_ops.h"

namespace wedgeshift {
namespace {


using cvode_support::Check;
using cvode_support::FormatTime;
using cvode_support::Guard;

// Y = [x; s_1; …; s_np]: group g (0 = the state, k + 1 = s_k) holds n entries, the m ODE
// states first, then the nq quadratures (energies).
struct Data : cvode_support::Errors {
  SensitivitySystem* system = nullptr;
  const std::vector<const double*>* params = nullptr;
  int n = 0, m = 0, np = 0, G = 1;
  std::vector<double> full;
  std::vector<SensAD> ad_x, ad_f;
  long evals = 0;
  std::vector<char>* read = nullptr;
  double rtol = 0.0;
  std::vector<double> abstol;  // per entry of Y
  // The Newton matrix I − γJ of the ODE states, LU-factored with partial pivoting (the
  // compiled kernel of core/sim/dense_linear_solver.h, the plain integrator's).
  std::vector<double> lu;               // m × m factors, column-major
  std::vector<sunindextype> pivots;
  std::vector<double> Minv;             // (I − γJ)⁻¹, column-major
  std::vector<double> work;             // one group
};

double Der(const SensAD& a, int k) {
  return a.derivatives().size() > k ? a.derivatives()(k) : 0.0;
}

// Ẏ from one SensAD evaluation: the values are f(t, x), derivative k is f_x s_k + f_p,k.
int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<Data*>(user);
  const int n = d->n, np = d->np;
  const double* Y = N_VGetArrayPointer(y);
  double* F = N_VGetArrayPointer(ydot);
  return Guard(d, [&] {
    ++d->evals;
    for (int i = 0; i < n; ++i) {  // in place: no temporary SensAD per state
      d->ad_x[i].value() = Y[i];
      SensDerivVector& dv = d->ad_x[i].derivatives();
      if (dv.size() != np) dv.resize(np);
      double* dvp = dv.data();
      for (int k = 0; k < np; ++k) dvp[k] = Y[(k + 1) * n + i];
    }
    ParameterSeedScope seeds(*d->params, 0, np, d->read);
    d->system->RhsAD(t, d->ad_x.data(), d->ad_f.data());
    for (int i = 0; i < n; ++i) {
      F[i] = d->ad_f[i].value();
      const SensDerivVector& g = d->ad_f[i].derivatives();
      const int have = std::min<int>(np, static_cast<int>(g.size()));  // a constant row: none
      const double* gp = g.data();
      for (int k = 0; k < have; ++k) F[(k + 1) * n + i] = gp[k];
      for (int k = have; k < np; ++k) F[(k + 1) * n + i] = 0.0;
    }
    for (int i = 0; i < n * d->G; ++i)
      if (!std::isfinite(F[i])) return 1;  // recoverable: CVODE retries with a smaller step
    return 0;
  });
}

// ∂f/∂x of the ODE states (the model's AD Jacobian, m × m): the one block of the Newton matrix.
int Jac(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector,
        N_Vector) {
  auto* d = static_cast<Data*>(user);
  return Guard(d, [&] {
    d->system->Jacobian(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(J));
    return 0;
  });
}

int Root(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto* d = static_cast<Data*>(user);
  return Guard(d, [&] {
    d->system->Roots(t, N_VGetArrayPointer(y), g);
    return 0;
  });
}

// CVODE's error weights 1 / (rtol |Y_i| + atol_i), with atol_i per entry (the sensitivities'
// atol · state scale / |p_k|, what CVODES' own default with pbar = p gives).
// (Three plain loops, so the compiler vectorises them: the weights are recomputed every step;
// WEDGESHIFT_VECTOR_CLONES: core/sim/serial_vector_ops.h.)
WEDGESHIFT_VECTOR_CLONES
int ErrorWeights(N_Vector y, N_Vector ewt, void* user) {
  auto* d = static_cast<Data*>(user);
  const double* __restrict Y = N_VGetArrayPointer(y);
  double* __restrict w = N_VGetArrayPointer(ewt);
  const double* __restrict atol = d->abstol.data();
  const double rtol = d->rtol;
  const std::size_t N = d->abstol.size();
  for (std::size_t i = 0; i < N; ++i) w[i] = rtol * std::abs(Y[i]) + atol[i];
  int bad = 0;
  for (std::size_t i = 0; i < N; ++i) bad |= !(w[i] > 0.0);  // also NaN
  if (bad) return -1;
  for (std::size_t i = 0; i < N; ++i) w[i] = 1.0 / w[i];
  return 0;
}

// The linear solver of the Newton iteration. The sensitivity system's Jacobian is block lower
// triangular, [[J, 0], [∂(J s_k + f_p,k)/∂x, J]]; like CVODES' simultaneous corrector this
// keeps its block diagonal diag(I − γJ, …, I − γJ) (the Newton iteration converges to the same
// BDF solution; the dropped blocks only slow its rate), so one LU of the m × m block serves
// the states and every sensitivity. The quadrature rows do not feed back into f: their block
// is the identity (the BDF solution for them is then the one CVODES' quadratures get).
// CVLS builds A = I − γJ in the m × m dense matrix it is given (its size is not checked
// against the vectors for a custom solver).
SUNLinearSolver_Type BlockType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID BlockId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int BlockSetup(SUNLinearSolver S, SUNMatrix A) {
  auto* d = static_cast<Data*>(S->content);
  const int m = d->m;
  const double* a = SUNDenseMatrix_Data(A);
  d->lu.assign(a, a + static_cast<std::size_t>(m) * m);
  d->pivots.resize(m);
  if (DenseLuFactor(d->lu.data(), m, d->pivots.data()) != 0) return 1;  // recoverable: retry
  for (int i = 0; i < m; ++i)
    if (!std::isfinite(d->lu[static_cast<std::size_t>(i) * m + i])) return 1;
  // The explicit inverse of the m × m block (m ≈ 10: the solve is then one short column-
  // oriented product per group, which vectorises; the Newton iteration tolerates the
  // inverse's rounding as it does a stale Jacobian), column by column from the factors.
  d->Minv.assign(static_cast<std::size_t>(m) * m, 0.0);
  for (int j = 0; j < m; ++j) {
    double* col = d->Minv.data() + static_cast<std::size_t>(j) * m;
    col[j] = 1.0;
    DenseLuSolve(d->lu.data(), m, d->pivots.data(), col);
    for (int i = 0; i < m; ++i)
      if (!std::isfinite(col[i])) return 1;
  }
  d->work.assign(m, 0.0);
  return 0;
}

// out = M⁻¹ b for one group's m ODE rows (restrict: the compiler keeps out in registers).
WEDGESHIFT_VECTOR_CLONES
void ApplyInverse(const double* __restrict Mi, const double* __restrict b, double* __restrict out,
                  int m) {
  for (int i = 0; i < m; ++i) out[i] = 0.0;
  for (int j = 0; j < m; ++j) {
    const double bj = b[j];
    const double* __restrict col = Mi + static_cast<std::size_t>(j) * m;
    for (int i = 0; i < m; ++i) out[i] += col[i] * bj;
  }
}

// x = M⁻¹ b group by group (the quadrature rows: identity).
int BlockSolve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  auto* d = static_cast<Data*>(S->content);
  const int m = d->m, n = d->n, G = d->G;
  double* X = N_VGetArrayPointer(x);
  const double* B = N_VGetArrayPointer(b);
  if (X != B) std::copy(B, B + static_cast<std::size_t>(n) * G, X);
  double* w = d->work.data();
  for (int g = 0; g < G; ++g) {
    double* xg = X + static_cast<std::size_t>(g) * n;
    ApplyInverse(d->Minv.data(), xg, w, m);
    std::copy(w, w + m, xg);
  }
  return 0;
}

int BlockFree(SUNLinearSolver S) {
  if (S == nullptr) return 0;
  S->content = nullptr;  // the Data belongs to the integration
  SUNLinSolFreeEmpty(S);
  return 0;
}

struct Session {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  ~Session() {
    if (mem) CVodeFree(&mem);
    if (LS) BlockFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void Accumulate(void* mem, SensitivityStats* s) { cvode_support::Accumulate(mem, &s->solver); }

}  // namespace

SensitivityStats IntegrateSensitivities(SensitivitySystem& system,
                                        const std::vector<const double*>& params,
                                        const std::vector<double>& param_scale, double t0,
                                        double t_end, std::vector<double>& x,
                                        std::vector<double>& S, const SolverOptions& options,
                                        double sample_dt, const SensitivityObserver& observer,
                                        const EventObserver& on_event, std::vector<char>* read,
                                        const EventRowObserver& event_rows,
                                        const SensitivityCheckpoint& checkpoint) {
  const SensitivitySnapshot* resume = checkpoint.resume;
  if (resume) x = resume->x;
  const int n = system.size();
  const int nq = system.num_quadratures();
  const int m = n - nq;
  const int np = static_cast<int>(params.size());
  const int G = np + 1;
  if (static_cast<int>(x.size()) != n)
    throw SimulationError("initial state has " + std::to_string(x.size()) + " entries, model " +
                          std::to_string(n));
  if (np < 1) throw InputError("no parameters to differentiate with respect to");
  if (np + 1 > kMaxSensDirections)
    throw InputError(std::to_string(np) + " parameters: at most " +
                     std::to_string(kMaxSensDirections - 1) + " at once (AutoDiff capacity)");
  if (!(t_end > t0)) throw InputError("t_end_s must be greater than the start time");

  if (read) read->assign(params.size(), 0);
  // Initial sensitivities: ∂x(t0)/∂p from the model (initial states that are parameters).
  S.assign(static_cast<std::size_t>(n) * np, 0.0);
  {
    ParameterSeedScope seeds(params, 0, np, read);
    const std::vector<SensAD> x0 = system.InitialStateAD();
    for (int i = 0; i < n && i < static_cast<int>(x0.size()); ++i)
      for (int k = 0; k < np; ++k) S[k * n + i] = Der(x0[i], k);
  }
  // Breakpoints with dt_b/dp (knot times).
  std::vector<SensAD> bps;
  {
    ParameterSeedScope seeds(params, 0, np, read);
    bps = system.BreakpointsAD();
  }
  // Coinciding breakpoints (two profiles kinking at once): one stop; their time derivatives
  // can differ only if knots of different profiles move (then the jump uses the first).
  const double eps_t = cvode_support::StopTolerance(t_end);
  cvode_support::MakeStops(&bps, t0, t_end, eps_t, SensAD(t_end),
                           [](const SensAD& b) { return b.value(); });
  std::vector<double> stops(bps.size());
  for (std::size_t i = 0; i < bps.size(); ++i) stops[i] = bps[i].value();
  if (resume) {
    if (stops != resume->stops || resume->S.size() != S.size() ||
        (read && resume->read.size() != read->size()))
      throw SimulationError("a saved sensitivity run does not fit this one (its stops, states "
                            "or parameters differ)");
    S = resume->S;
    if (read)
      for (std::size_t k = 0; k < read->size(); ++k) (*read)[k] = (*read)[k] || resume->read[k];
  }

  Data d;
  d.read = read;
  d.system = &system;
  d.params = &params;
  d.n = n;
  d.m = m;
  d.np = np;
  d.G = G;
  d.full = x;
  d.ad_x.resize(n);
  d.ad_f.resize(n);
  d.rtol = options.rtol;
  Session s;
  if (SUNContext_Create(nullptr, &s.ctx) != 0) throw SimulationError("SUNContext_Create failed");
  std::vector<double> scale(n, 1.0);
  system.StateScales(scale.data());
  auto pscale = [&](int k) {
    const double a = k < static_cast<int>(param_scale.size()) ? std::abs(param_scale[k]) : 1.0;
    return a > 0.0 && std::isfinite(a) ? a : 1.0;
  };
  d.abstol.assign(static_cast<std::size_t>(n) * G, 0.0);
  for (int i = 0; i < n; ++i) d.abstol[i] = options.atol * scale[i];
  for (int k = 0; k < np; ++k)
    for (int i = 0; i < n; ++i) d.abstol[(k + 1) * n + i] = options.atol * scale[i] / pscale(k);
  // The error test (and the Newton convergence test) on each group apart: the states, the
  // quadratures and each sensitivity must each pass it, as CVODES' own corrector does with
  // sensitivity error control on; off, the states and quadratures alone choose the steps.
  s.y = NewGroupedSerialVector(G, n, m, options.sensitivity_error_control ? G : 1, s.ctx);
  if (!s.y) throw SimulationError("could not allocate the sensitivity state");
  double* Y = N_VGetArrayPointer(s.y);
  auto store = [&]() {  // (x, S) → Y
    std::copy(d.full.begin(), d.full.end(), Y);
    std::copy(S.begin(), S.end(), Y + n);
  };
  auto load = [&]() {  // Y → (x, S)
    std::copy(Y, Y + n, d.full.begin());
    std::copy(Y + n, Y + static_cast<std::size_t>(n) * G, S.begin());
  };
  store();
  s.mem = CVodeCreate(CV_BDF, s.ctx);
  if (!s.mem) throw SimulationError("CVodeCreate failed");
  CVodeSetErrHandlerFn(s.mem, cvode_support::Handler, static_cast<cvode_support::Errors*>(&d));
  Check(CVodeInit(s.mem, Rhs, resume ? resume->at.t : t0, s.y), "CVodeInit", d);
  Check(CVodeWFtolerances(s.mem, ErrorWeights), "CVodeWFtolerances", d);
  Check(CVodeSetUserData(s.mem, &d), "CVodeSetUserData", d);
  s.A = NewCompiledDenseMatrix(m, m, s.ctx);  // CVLS's copy and I − γJ, compiled
  if (!s.A) throw SimulationError("could not allocate the Newton matrix");
  s.LS = SUNLinSolNewEmpty(s.ctx);
  if (!s.LS) throw SimulationError("could not allocate the sensitivity linear solver");
  s.LS->content = &d;
  s.LS->ops->gettype = BlockType;
  s.LS->ops->getid = BlockId;
  s.LS->ops->setup = BlockSetup;
  s.LS->ops->solve = BlockSolve;
  s.LS->ops->free = BlockFree;
  Check(CVodeSetLinearSolver(s.mem, s.LS, s.A), "CVodeSetLinearSolver", d);
  Check(CVodeSetJacFn(s.mem, Jac), "CVodeSetJacFn", d);
  cvode_support::SetStepOptions(s.mem, options, d);
  const int nroots = system.num_roots();
  if (nroots > 0) Check(CVodeRootInit(s.mem, nroots, Root), "CVodeRootInit", d);

  SensitivityStats base = resume ? resume->stats : SensitivityStats{};
  if (resume) {
    base.sens_rhs_evals = 0;  // current() takes them from d.evals
    d.evals = resume->evals;
  }
  auto current = [&]() {
    SensitivityStats c = base;
    Accumulate(s.mem, &c);
    c.sens_rhs_evals = d.evals;
    return c;
  };
  auto restart = [&](double t) {
    SensitivityStats c = current();
    c.sens_rhs_evals = 0;
    base = c;
    store();
    Check(CVodeReInit(s.mem, t, s.y), "CVodeReInit", d);
    if (options.initial_step > 0) CVodeSetInitStep(s.mem, options.initial_step);
    ++base.solver.restarts;
  };
  // s⁺ = x⁺' + (R_x f⁻ − f⁺) dτ/dp, with x⁺' = R_x s⁻ + R_p (derivatives 0..np−1 of the SensAD
  // state after the reset) and R_x f⁻ (derivative np).
  std::vector<double> f_minus(n), f_plus(n);
  auto seed_state = [&](const double* fdir) {
    for (int i = 0; i < n; ++i) {
      SensDerivVector dv(np + 1);
      for (int k = 0; k < np; ++k) dv(k) = S[k * n + i];
      dv(np) = fdir ? fdir[i] : 0.0;
      d.ad_x[i] = SensAD(d.full[i], dv);
    }
  };
  auto apply_jump = [&](double t, const std::vector<double>& dtau) {
    system.Rhs(t, d.full.data(), f_plus.data());
    for (int k = 0; k < np; ++k)
      for (int i = 0; i < n; ++i)
        S[k * n + i] = Der(d.ad_x[i], k) + (Der(d.ad_x[i], np) - f_plus[i]) * dtau[k];
    ++base.jumps;
  };

  double* y = d.full.data();
  std::vector<double> event_D;  // EventRowObserver's D (kept: its capacity)
  // solver.restart_at_kinks false: a switch that leaves the state, its sensitivities, the
  // right-hand side and the root functions as they were is a stop that keeps CVODE's history,
  // by the plain driver's rule (cvode_support::SwitchCheck), so both runs take the same stops
  // and restarts and the sensitivities stay those of the plain run's solution (issue 24: with
  // only the plain run continuing, a fit's Jacobians and its residuals disagreed). The
  // sensitivities' own right-hand side f_x s + f_p may still kink or step there (a command's
  // slope enters f_p through a moving phase start); the error test on them
  // (solver.sensitivity_error_control) then chooses the steps after the stop.
  const bool may_continue = !options.restart_at_kinks && system.InputsContinuousInTime();
  cvode_support::SwitchCheck check(system, n);
  std::vector<double> S_minus;
  auto before_switch = [&](double te) {
    if (!may_continue) return;
    check.Before(te, y);
    S_minus = S;
  };
  // After the switch (and its sensitivity jump): true = re-initialise CVODE; false = the stop
  // changed nothing, CVODE goes on from the state and sensitivities it holds.
  auto restart_needed = [&](double te) {  // after a root
    if (!may_continue) return true;
    if (check.Jumped(te, y, true)) return true;
    for (std::size_t i = 0; i < S.size(); ++i)
      if (!(S[i] == S_minus[i])) return true;  // values: s + 0·dτ may turn −0 into +0
    return false;
  };
  cvode_support::StopLoopDriver driver;
  driver.set_budget = [&](double t, double) {
    long used = 0;
    CVodeGetNumSteps(s.mem, &used);
    const long left = static_cast<long>(options.max_steps) - base.solver.steps - used;
    if (left <= 0)
      throw SimulationError("solver.max_steps = " + std::to_string(options.max_steps) +
                            " steps used up at t = " + FormatTime(t) +
                            " s (sensitivity run); raise solver.max_steps");
    Check(CVodeSetMaxNumSteps(s.mem, left), "CVodeSetMaxNumSteps", d);
  };
  driver.returned = [&](int flag, double t) {
    if (flag < 0) Check(flag, "at t = " + FormatTime(t) + " s: CVode", d);
    load();
  };
  // dτ/dp of root r at t = −(g_x s + g_p)/(g_x f⁻ + g_t), the state seeded (seed_state) with
  // S and the direction f⁻.
  auto event_time_gradient = [&](double t, int r) {
    std::vector<double> dtau(np, 0.0);
    // dg/dt along the trajectory is g_x f⁻ + g_t: g_t (a root with explicit time, e.g. a
    // phase timer t − t_end) by central differences of the plain root functions in t at
    // fixed x (they are linear or smooth in t there).
    const double h = 1e-7 * std::max(1.0, std::abs(t));
    std::vector<double> g_hi(std::max(nroots, 1)), g_lo(std::max(nroots, 1));
    system.Roots(t + h, y, g_hi.data());
    system.Roots(t - h, y, g_lo.data());
    const double g_t = (g_hi[r] - g_lo[r]) / (2.0 * h);
    ParameterSeedScope seeds(params, 0, np + 1, read);
    std::vector<SensAD> g(std::max(nroots, 1));
    system.RootsAD(t, d.ad_x.data(), g.data());
    const double gf = Der(g[r], np) + g_t;  // g_x f⁻ + g_t
    double gs_max = 0.0;
    for (int k = 0; k < np; ++k) gs_max = std::max(gs_max, std::abs(Der(g[r], k)));
    if (std::abs(gf) > 1e-300 && std::isfinite(gf)) {
      for (int k = 0; k < np; ++k) dtau[k] = -Der(g[r], k) / gf;
    } else if (gs_max > 0.0) {
      ++base.tangential_events;
    }
    return dtau;
  };
  // D = S + f dτᵀ: the state's total derivative at a moving time.
  auto moving_time_D = [&](const double* f, const std::vector<double>& dtau) {
    event_D.resize(S.size());
    for (int k = 0; k < np; ++k)
      for (int i = 0; i < n; ++i) event_D[k * n + i] = S[k * n + i] + f[i] * dtau[k];
    return event_D.data();
  };
  driver.root = [&](double t, const int* dirs) {
    ++base.solver.events;
    int r = 0;
    while (r < nroots && dirs[r] == 0) ++r;
    before_switch(t);
    system.Rhs(t, y, f_minus.data());
    seed_state(f_minus.data());
    const std::vector<double> dtau = event_time_gradient(t, r);
    {
      ParameterSeedScope seeds(params, 0, np + 1, read);
      if (event_rows)  // D⁻ = S⁻ + f⁻ dτᵀ
        event_rows(t, y, moving_time_D(f_minus.data(), dtau), dtau, EventRowSide::kBefore);
      system.SetEventTimeGradient(dtau);
      system.OnRootsAD(t, d.ad_x.data(), dirs);
    }
    for (int i = 0; i < n; ++i) d.full[i] = d.ad_x[i].value();
    apply_jump(t, dtau);
    if (event_rows) {  // D⁺ = S⁺ + f⁺ dτᵀ: the jump map's total derivative
      for (int k = 0; k < np; ++k)
        for (int i = 0; i < n; ++i)
          event_D[k * n + i] = Der(d.ad_x[i], k) + Der(d.ad_x[i], np) * dtau[k];
      event_rows(t, y, event_D.data(), dtau, EventRowSide::kAfter);
    }
    if (on_event) on_event(t, dirs, dtau, y, S.data());
    return restart_needed(t);
  };
  // A monitor root (an extremum, no switch): its row, at a time that moves as dτ/dp.
  driver.monitor = [&](double t, const int* dirs) {
    if (!event_rows) return;
    int r = 0;
    while (r < nroots && dirs[r] == 0) ++r;
    system.Rhs(t, y, f_minus.data());
    seed_state(f_minus.data());
    const std::vector<double> dtau = event_time_gradient(t, r);
    event_rows(t, y, moving_time_D(f_minus.data(), dtau), dtau, EventRowSide::kMonitor);
  };
  // A breakpoint: identity reset, a possible mode switch, and τ moves with its knots.
  driver.breakpoint = [&](double t, std::size_t index, bool restart_pending) {
    std::vector<double> dtau(np, 0.0);
    bool moves = false;
    for (int k = 0; k < np; ++k) {
      dtau[k] = Der(bps[index], k);
      moves = moves || dtau[k] != 0.0;
    }
    before_switch(t);
    system.Rhs(t, y, f_minus.data());
    system.OnBreakpoint(t, y);
    if (moves) {
      seed_state(f_minus.data());  // identity reset: x⁺' = s⁻, R_x f⁻ = f⁻
      apply_jump(t, dtau);
    }
    // A moving knot of a continuous command: s⁺ − s⁻ = (f⁻ − f⁺) dτ/dp is rounding, which a
    // continuation (or a restart a root at the same instant asked for) leaves out (S_minus
    // stays CVODE's).
    const bool jumped = !may_continue || check.Jumped(t, y, false);
    if (!jumped && moves) S = S_minus;
    return jumped || restart_pending;
  };
  driver.restart = restart;
  driver.continued = [&] { ++base.solver.continued; };
  driver.emit = [&](double te) {
    if (observer) observer(te, y, [&]() -> const double* { return S.data(); });
  };
  // Saving (SensitivityCheckpoint): only where every switch restarts CVODES (may_continue
  // false), so that nothing of its history crosses the saved one.
  bool save_pending = !resume && checkpoint.save_here && !may_continue;
  if (save_pending)
    driver.at_root = [&](const StopLoopPosition& at) {
      if (!save_pending || !checkpoint.save_here(at.t, at.dirs.data())) return;
      save_pending = false;
      SensitivitySnapshot snap{at, d.full, S, current(), d.evals,
                               read ? *read : std::vector<char>{}, stops};
      snap.stats.sens_rhs_evals = 0;
      checkpoint.saved(std::move(snap));
    };
  cvode_support::RunStopLoop(s.mem, s.y, t0, sample_dt, eps_t, stops, nroots,
                             system.first_monitor_root(), d, driver,
                             resume ? &resume->at : nullptr);
  SensitivityStats out = current();
  std::copy(d.full.begin(), d.full.end(), x.begin());
  return out;
}

}  // namespace wedgeshift
