#include "core/sim/sensitivity_integrator.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <iomanip>
#include <sstream>
#include <string>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/common/error.h"
#include "core/common/parameter_seed.h"

namespace wedgeshift {
namespace {

struct Data {
  SensitivitySystem* system = nullptr;
  const std::vector<const double*>* params = nullptr;
  int n = 0, m = 0, np = 0;
  std::vector<double> full, full_dot;
  std::vector<SensAD> ad_x, ad_f;
  std::string error, cvode_error;
  long fS_calls = 0;
  std::vector<char>* read = nullptr;
  // The point (t, y, yS) at which ad_f was last evaluated: fQS right after fS at the same
  // point reuses that evaluation instead of running the whole SensAD RHS again.
  bool ad_valid = false;
  double ad_t = 0.0;
  std::vector<double> ad_point;  // y (m entries), then yS_k (m each)
  // The same for the plain RHS (fQ after f at the same t, y).
  bool f_valid = false;
  double f_t = 0.0;
  std::vector<double> f_point;
};

const double* Full(Data* d, N_Vector y) {
  const double* yy = N_VGetArrayPointer(y);
  std::copy(yy, yy + d->m, d->full.begin());
  return d->full.data();
}

double Der(const SensAD& a, int k) {
  return a.derivatives().size() > k ? a.derivatives()(k) : 0.0;
}

// True when (t, y, yS) is the point ad_f was evaluated at (bitwise equal).
bool SameSensPoint(const Data* d, double t, const double* x, N_Vector* yS) {
  if (!d->ad_valid || t != d->ad_t) return false;
  const std::size_t bytes = sizeof(double) * d->m;
  if (std::memcmp(x, d->ad_point.data(), bytes) != 0) return false;
  for (int k = 0; k < d->np; ++k)
    if (std::memcmp(N_VGetArrayPointer(yS[k]), d->ad_point.data() + (k + 1) * d->m, bytes) != 0)
      return false;
  return true;
}

// ad_f = f(t, x + ε Σ_k s_k e_k, p + ε e_k): the directional derivatives f_x s_k + f_p,k.
void EvalDirectional(Data* d, double t, const double* x, N_Vector* yS) {
  const int np = d->np;
  d->ad_valid = false;
  for (int i = 0; i < d->n; ++i) {  // in place: no temporary SensAD per state
    d->ad_x[i].value() = x[i];
    SensDerivVector& dv = d->ad_x[i].derivatives();
    dv.resize(np);
    for (int k = 0; k < np; ++k) dv(k) = i < d->m ? N_VGetArrayPointer(yS[k])[i] : 0.0;
  }
  ParameterSeedScope seeds(*d->params, 0, np, d->read);
  d->system->RhsAD(t, d->ad_x.data(), d->ad_f.data());
  d->ad_t = t;
  std::copy(x, x + d->m, d->ad_point.begin());
  for (int k = 0; k < np; ++k)
    std::copy(N_VGetArrayPointer(yS[k]), N_VGetArrayPointer(yS[k]) + d->m,
              d->ad_point.begin() + (k + 1) * d->m);
  d->ad_valid = true;
}

// The plain RHS at (t, y) into full_dot (ODE rows and quadrature rows), remembering the point:
// fQ right after f at the same point takes the quadrature rows of that evaluation.
void EvalPlain(Data* d, double t, const double* x) {
  d->f_valid = false;
  d->system->Rhs(t, x, d->full_dot.data());
  d->f_t = t;
  std::copy(x, x + d->m, d->f_point.begin());
  d->f_valid = true;
}

int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<Data*>(user);
  try {
    EvalPlain(d, t, Full(d, y));
    std::copy(d->full_dot.begin(), d->full_dot.begin() + d->m, N_VGetArrayPointer(ydot));
  } catch (const std::exception& e) {
    if (d->error.empty()) d->error = e.what();
    return -1;
  }
  const double* f = N_VGetArrayPointer(ydot);
  for (int i = 0; i < d->m; ++i)
    if (!std::isfinite(f[i])) return 1;
  return 0;
}

int Quad(sunrealtype t, N_Vector y, N_Vector yQdot, void* user) {
  auto* d = static_cast<Data*>(user);
  try {
    const double* x = Full(d, y);
    const bool same = d->f_valid && t == d->f_t &&
                      std::memcmp(x, d->f_point.data(), sizeof(double) * d->m) == 0;
    if (!same) EvalPlain(d, t, x);  // else: the quadrature rows of f's evaluation here
    std::copy(d->full_dot.begin() + d->m, d->full_dot.end(), N_VGetArrayPointer(yQdot));
  } catch (const std::exception& e) {
    if (d->error.empty()) d->error = e.what();
    return -1;
  }
  return 0;
}

int Jac(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector,
        N_Vector) {
  auto* d = static_cast<Data*>(user);
  try {
    d->system->Jacobian(t, Full(d, y), SUNDenseMatrix_Data(J));
  } catch (const std::exception& e) {
    if (d->error.empty()) d->error = e.what();
    return -1;
  }
  return 0;
}

int Root(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto* d = static_cast<Data*>(user);
  try {
    d->system->Roots(t, Full(d, y), g);
  } catch (const std::exception& e) {
    if (d->error.empty()) d->error = e.what();
    return -1;
  }
  return 0;
}

// fS: all sensitivities from one SensAD evaluation.
int SensRhs(int np, sunrealtype t, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot,
            void* user, N_Vector, N_Vector) {
  auto* d = static_cast<Data*>(user);
  try {
    ++d->fS_calls;
    EvalDirectional(d, t, Full(d, y), yS);
    for (int k = 0; k < np; ++k) {
      double* out = N_VGetArrayPointer(ySdot[k]);
      for (int i = 0; i < d->m; ++i) out[i] = Der(d->ad_f[i], k);
    }
  } catch (const std::exception& e) {
    if (d->error.empty()) d->error = e.what();
    return -1;
  }
  return 0;
}

// fQS: the quadrature rows of the same evaluation (energies: ∫ h(x, p) dt). CVODES calls it
// once per step at the corrected (y, yS), which is rarely the last point fS saw (≈ 4 % of the
// calls on the 1→2 shift reuse it): most calls are a SensAD evaluation of their own.
int QuadSensRhs(int np, sunrealtype t, N_Vector y, N_Vector* yS, N_Vector, N_Vector* yQSdot,
                void* user, N_Vector, N_Vector) {
  auto* d = static_cast<Data*>(user);
  try {
    const double* x = Full(d, y);
    if (!SameSensPoint(d, t, x, yS)) EvalDirectional(d, t, x, yS);
    for (int k = 0; k < np; ++k) {
      double* out = N_VGetArrayPointer(yQSdot[k]);
      for (int i = d->m; i < d->n; ++i) out[i - d->m] = Der(d->ad_f[i], k);
    }
  } catch (const std::exception& e) {
    if (d->error.empty()) d->error = e.what();
    return -1;
  }
  return 0;
}

void ErrorHandler(int, const char*, const char* function, char* msg, void* user) {
  static_cast<Data*>(user)->cvode_error = std::string(function) + ": " + msg;
}

std::string FormatTime(double t) {
  std::ostringstream o;
  o << std::setprecision(6) << t;
  return o.str();
}

struct Session {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, abstol = nullptr, yQ = nullptr, abstolQ = nullptr;
  N_Vector* yS = nullptr;
  N_Vector* yQS = nullptr;
  N_Vector* abstolS = nullptr;
  N_Vector* abstolQS = nullptr;
  int np = 0;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  ~Session() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    for (N_Vector* v : {yS, yQS, abstolS, abstolQS})
      if (v) N_VDestroyVectorArray(v, np);
    for (N_Vector v : {y, abstol, yQ, abstolQ})
      if (v) N_VDestroy(v);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void Check(int flag, const std::string& call, const Data& d) {
  if (flag >= 0) return;
  std::string msg = "CVODES " + call + " failed (flag " + std::to_string(flag) + ")";
  if (!d.error.empty()) msg += ": " + d.error;
  else if (!d.cvode_error.empty()) msg += ": " + d.cvode_error;
  throw SimulationError(msg);
}

void Accumulate(void* mem, SensitivityStats* s) {
  long v = 0;
  CVodeGetNumSteps(mem, &v); s->solver.steps += v;
  CVodeGetNumRhsEvals(mem, &v); s->solver.rhs_evals += v;
  CVodeGetNumJacEvals(mem, &v); s->solver.jac_evals += v;
  CVodeGetNumGEvals(mem, &v); s->solver.root_evals += v;
  CVodeGetNumNonlinSolvIters(mem, &v); s->solver.nonlinear_iters += v;
  CVodeGetNumErrTestFails(mem, &v); s->solver.error_test_failures += v;
  CVodeGetNumNonlinSolvConvFails(mem, &v); s->solver.convergence_failures += v;
  CVodeGetSensNumErrTestFails(mem, &v); s->sens_error_test_failures += v;
}

}  // namespace

SensitivityStats IntegrateSensitivities(SensitivitySystem& system,
                                        const std::vector<const double*>& params,
                                        const std::vector<double>& param_scale, double t0,
                                        double t_end, std::vector<double>& x,
                                        std::vector<double>& S, const SolverOptions& options,
                                        double sample_dt, const SensitivityObserver& observer,
                                        const EventObserver& on_event, std::vector<char>* read) {
  const int n = system.size();
  const int nq = system.num_quadratures();
  const int m = n - nq;
  const int np = static_cast<int>(params.size());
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
  const double eps_t = 1e-12 * std::max(1.0, std::abs(t_end));
  bps.erase(std::remove_if(bps.begin(), bps.end(),
                           [&](const SensAD& b) {
                             return b.value() <= t0 + eps_t || b.value() >= t_end - eps_t;
                           }),
            bps.end());
  std::sort(bps.begin(), bps.end(), [](const SensAD& a, const SensAD& b) { return a.value() < b.value(); });
  // Coinciding breakpoints (two profiles kinking at once): one stop; their time derivatives
  // can differ only if knots of different profiles move (then the jump uses the first).
  bps.erase(std::unique(bps.begin(), bps.end(),
                        [&](const SensAD& a, const SensAD& b) { return b.value() - a.value() < eps_t; }),
            bps.end());
  bps.push_back(SensAD(t_end));

  Data d;
  d.read = read;
  d.system = &system;
  d.params = &params;
  d.n = n;
  d.m = m;
  d.np = np;
  d.full = x;
  d.full_dot.assign(n, 0.0);
  d.ad_x.resize(n);
  d.ad_f.resize(n);
  d.ad_point.assign(static_cast<std::size_t>(m) * (np + 1), 0.0);
  d.f_point.assign(m, 0.0);

  Session s;
  s.np = np;
  if (SUNContext_Create(nullptr, &s.ctx) != 0) throw SimulationError("SUNContext_Create failed");
  std::vector<double> scale(n, 1.0);
  system.StateScales(scale.data());
  s.y = N_VNew_Serial(m, s.ctx);
  // Fused vector operations: one call per vector array instead of one per sensitivity (the
  // vectors are short, so the call overhead is what costs).
  N_VEnableFusedOps_Serial(s.y, SUNTRUE);
  s.abstol = N_VNew_Serial(m, s.ctx);
  std::copy(x.begin(), x.begin() + m, N_VGetArrayPointer(s.y));
  for (int i = 0; i < m; ++i) N_VGetArrayPointer(s.abstol)[i] = options.atol * scale[i];
  s.yS = N_VCloneVectorArray(np, s.y);
  s.abstolS = N_VCloneVectorArray(np, s.y);
  auto pscale = [&](int k) {
    const double a = k < static_cast<int>(param_scale.size()) ? std::abs(param_scale[k]) : 1.0;
    return a > 0.0 && std::isfinite(a) ? a : 1.0;
  };
  for (int k = 0; k < np; ++k)
    for (int i = 0; i < m; ++i) {
      N_VGetArrayPointer(s.yS[k])[i] = S[k * n + i];
      N_VGetArrayPointer(s.abstolS[k])[i] = options.atol * scale[i] / pscale(k);
    }
  s.mem = CVodeCreate(CV_BDF, s.ctx);
  if (!s.mem) throw SimulationError("CVodeCreate failed");
  CVodeSetErrHandlerFn(s.mem, ErrorHandler, &d);
  Check(CVodeInit(s.mem, Rhs, t0, s.y), "CVodeInit", d);
  Check(CVodeSVtolerances(s.mem, options.rtol, s.abstol), "CVodeSVtolerances", d);
  Check(CVodeSetUserData(s.mem, &d), "CVodeSetUserData", d);
  s.A = SUNDenseMatrix(m, m, s.ctx);
  s.LS = SUNLinSol_Dense(s.y, s.A, s.ctx);
  Check(CVodeSetLinearSolver(s.mem, s.LS, s.A), "CVodeSetLinearSolver", d);
  Check(CVodeSetJacFn(s.mem, Jac), "CVodeSetJacFn", d);
  Check(CVodeSetMaxOrd(s.mem, options.max_order), "CVodeSetMaxOrd", d);
  if (options.max_step > 0) Check(CVodeSetMaxStep(s.mem, options.max_step), "CVodeSetMaxStep", d);
  if (options.initial_step > 0) Check(CVodeSetInitStep(s.mem, options.initial_step), "CVodeSetInitStep", d);
  // Forward sensitivities: user fS (AutoDiff), staggered corrector, error control on.
  Check(CVodeSensInit(s.mem, np, CV_STAGGERED, SensRhs, s.yS), "CVodeSensInit", d);
  Check(CVodeSensSVtolerances(s.mem, options.rtol, s.abstolS), "CVodeSensSVtolerances", d);
  Check(CVodeSetSensErrCon(s.mem, options.sensitivity_error_control ? SUNTRUE : SUNFALSE), "CVodeSetSensErrCon", d);
  if (nq > 0) {
    s.yQ = N_VNew_Serial(nq, s.ctx);
    N_VEnableFusedOps_Serial(s.yQ, SUNTRUE);
    s.abstolQ = N_VNew_Serial(nq, s.ctx);
    std::copy(x.begin() + m, x.end(), N_VGetArrayPointer(s.yQ));
    for (int i = 0; i < nq; ++i) N_VGetArrayPointer(s.abstolQ)[i] = options.atol * scale[m + i];
    Check(CVodeQuadInit(s.mem, Quad, s.yQ), "CVodeQuadInit", d);
    Check(CVodeQuadSVtolerances(s.mem, options.rtol, s.abstolQ), "CVodeQuadSVtolerances", d);
    Check(CVodeSetQuadErrCon(s.mem, SUNTRUE), "CVodeSetQuadErrCon", d);
    s.yQS = N_VCloneVectorArray(np, s.yQ);
    s.abstolQS = N_VCloneVectorArray(np, s.yQ);
    for (int k = 0; k < np; ++k)
      for (int i = 0; i < nq; ++i) {
        N_VGetArrayPointer(s.yQS[k])[i] = S[k * n + m + i];
        N_VGetArrayPointer(s.abstolQS[k])[i] = options.atol * scale[m + i] / pscale(k);
      }
    Check(CVodeQuadSensInit(s.mem, QuadSensRhs, s.yQS), "CVodeQuadSensInit", d);
    Check(CVodeQuadSensSVtolerances(s.mem, options.rtol, s.abstolQS),
          "CVodeQuadSensSVtolerances", d);
    Check(CVodeSetQuadSensErrCon(s.mem, options.sensitivity_error_control ? SUNTRUE : SUNFALSE), "CVodeSetQuadSensErrCon", d);
  }
  const int nroots = system.num_roots();
  std::vector<int> dirs(std::max(nroots, 1), 0);
  if (nroots > 0) Check(CVodeRootInit(s.mem, nroots, Root), "CVodeRootInit", d);

  SensitivityStats base;
  auto current = [&]() {
    SensitivityStats c = base;
    Accumulate(s.mem, &c);
    c.sens_rhs_evals = d.fS_calls;
    return c;
  };
  bool stepped = false;
  // The whole state and S at the current time (ODE part from CVODES, quadratures from
  // CVodeGetQuad/CVodeGetQuadSens at the same time).
  // The sensitivities are interpolated only when asked for (a sample row that needs them,
  // an event, a restart, the end): at most sample rows they are not needed, and fetching them
  // is most of a sample's cost.
  bool s_current = true;
  auto sync_sens = [&]() {
    if (s_current) return;
    double tr = 0.0;
    Check(CVodeGetSens(s.mem, &tr, s.yS), "CVodeGetSens", d);
    for (int k = 0; k < np; ++k)
      for (int i = 0; i < m; ++i) S[k * n + i] = N_VGetArrayPointer(s.yS[k])[i];
    if (nq > 0) {
      Check(CVodeGetQuadSens(s.mem, &tr, s.yQS), "CVodeGetQuadSens", d);
      for (int k = 0; k < np; ++k)
        for (int i = 0; i < nq; ++i) S[k * n + m + i] = N_VGetArrayPointer(s.yQS[k])[i];
    }
    s_current = true;
  };
  auto sync = [&]() {
    double tr = 0.0;
    const double* yy = N_VGetArrayPointer(s.y);
    std::copy(yy, yy + m, d.full.begin());
    if (nq > 0 && stepped) {
      Check(CVodeGetQuad(s.mem, &tr, s.yQ), "CVodeGetQuad", d);
      const double* q = N_VGetArrayPointer(s.yQ);
      std::copy(q, q + nq, d.full.begin() + m);
    }
    if (stepped) s_current = false;
  };
  auto restart = [&](double t) {
    // The mode (and with it f) changed: no cached evaluation survives a restart.
    d.ad_valid = false;
    d.f_valid = false;
    sync_sens();
    SensitivityStats c = current();
    c.sens_rhs_evals = 0;
    base = c;
    std::copy(d.full.begin(), d.full.begin() + m, N_VGetArrayPointer(s.y));
    for (int k = 0; k < np; ++k)
      for (int i = 0; i < m; ++i) N_VGetArrayPointer(s.yS[k])[i] = S[k * n + i];
    Check(CVodeReInit(s.mem, t, s.y), "CVodeReInit", d);
    Check(CVodeSensReInit(s.mem, CV_STAGGERED, s.yS), "CVodeSensReInit", d);
    if (nq > 0) {
      std::copy(d.full.begin() + m, d.full.end(), N_VGetArrayPointer(s.yQ));
      for (int k = 0; k < np; ++k)
        for (int i = 0; i < nq; ++i) N_VGetArrayPointer(s.yQS[k])[i] = S[k * n + m + i];
      Check(CVodeQuadReInit(s.mem, s.yQ), "CVodeQuadReInit", d);
      Check(CVodeQuadSensReInit(s.mem, s.yQS), "CVodeQuadSensReInit", d);
    }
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
  const bool sampling = sample_dt > 0;
  long sample_index = 0;
  auto sample_time = [&](long k) { return t0 + static_cast<double>(k) * sample_dt; };
  double last_emitted = t0;
  auto emit = [&](double te) {
    if (observer) observer(te, y, [&]() -> const double* {
        sync_sens();
        return S.data();
      });
    last_emitted = te;
  };
  emit(t0);
  if (sampling) sample_index = 1;

  double t = t0;
  std::size_t next_bp = 0;
  Check(CVodeSetStopTime(s.mem, bps[next_bp].value()), "CVodeSetStopTime", d);
  while (true) {
    const double stop = bps[next_bp].value();
    while (sampling && t > t0 && sample_time(sample_index) <= t + eps_t &&
           sample_time(sample_index) < stop - eps_t) {
      emit(t);
      ++sample_index;
    }
    double tout = stop;
    if (sampling) {
      const double ts = sample_time(sample_index);
      if (ts < stop - eps_t) tout = ts;
    }
    {
      long used = 0;
      CVodeGetNumSteps(s.mem, &used);
      const long left = static_cast<long>(options.max_steps) - base.solver.steps - used;
      if (left <= 0)
        throw SimulationError("solver.max_steps = " + std::to_string(options.max_steps) +
                              " steps used up at t = " + FormatTime(t) +
                              " s (sensitivity run); raise solver.max_steps");
      Check(CVodeSetMaxNumSteps(s.mem, left), "CVodeSetMaxNumSteps", d);
    }
    const int flag = CVode(s.mem, tout, s.y, &t, CV_NORMAL);
    stepped = true;
    if (flag < 0) Check(flag, "at t = " + FormatTime(t) + " s: CVode", d);
    sync();
    if (flag == CV_ROOT_RETURN) {
      CVodeGetRootInfo(s.mem, dirs.data());
      ++base.solver.events;
      sync_sens();
      int r = 0;
      while (r < nroots && dirs[r] == 0) ++r;
      system.Rhs(t, y, f_minus.data());
      seed_state(f_minus.data());
      std::vector<double> dtau(np, 0.0);
      {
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
        system.SetEventTimeGradient(dtau);
        system.OnRootsAD(t, d.ad_x.data(), dirs.data());
      }
      for (int i = 0; i < n; ++i) d.full[i] = d.ad_x[i].value();
      apply_jump(t, dtau);
      if (on_event) on_event(t, dirs.data(), dtau, y, S.data());
      restart(t);
      Check(CVodeSetStopTime(s.mem, stop), "CVodeSetStopTime", d);
      continue;
    }
    const bool at_stop = (flag == CV_TSTOP_RETURN) || std::abs(t - stop) <= eps_t;
    if (sampling && !at_stop) {
      emit(t);
      ++sample_index;
      continue;
    }
    if (sampling) {
      while (sample_time(sample_index) <= t + eps_t) {
        emit(t);
        ++sample_index;
      }
    }
    if (next_bp + 1 == bps.size() && last_emitted < t - eps_t) emit(t);
    if (next_bp + 1 == bps.size()) break;
    // A breakpoint: identity reset, a possible mode switch, and τ moves with its knots.
    std::vector<double> dtau(np, 0.0);
    bool moves = false;
    for (int k = 0; k < np; ++k) {
      dtau[k] = Der(bps[next_bp], k);
      moves = moves || dtau[k] != 0.0;
    }
    sync_sens();
    system.Rhs(t, y, f_minus.data());
    ++next_bp;
    system.OnBreakpoint(t, y);
    if (moves) {
      seed_state(f_minus.data());  // identity reset: x⁺' = s⁻, R_x f⁻ = f⁻
      apply_jump(t, dtau);
    }
    restart(t);
    Check(CVodeSetStopTime(s.mem, bps[next_bp].value()), "CVodeSetStopTime", d);
  }
  SensitivityStats out = current();
  sync();
  sync_sens();
  std::copy(d.full.begin(), d.full.end(), x.begin());
  return out;
}

}  // namespace wedgeshift
