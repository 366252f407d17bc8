#include "core/sim/cvode_integrator.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/common/error.h"
#include "core/sim/cvode_stop_loop.h"
#include "core/sim/cvode_support.h"
#include "core/sim/dense_linear_solver.h"
#include "core/sim/serial_vector_ops.h"

namespace wedgeshift {
namespace {

using cvode_support::Accumulate;
using cvode_support::Check;
using cvode_support::FormatTime;
using cvode_support::Guard;

// Everything CVODE's C callbacks need; exceptions never cross into C (STYLE.md), the errors
// (cvode_support::Errors) are what Check reports.
struct CallbackData : cvode_support::Errors {
  OdeSystem* system = nullptr;
  int n_ode = 0;                // unknowns CVODE solves for; the rest are quadratures
  std::vector<double> full;     // the whole state: ODE part from CVODE, quadratures last known
  std::vector<double> full_dot;
};

// The model works on the whole state; CVODE holds the ODE part in y.
const double* Full(CallbackData* data, N_Vector y) {
  const double* yy = N_VGetArrayPointer(y);
  std::copy(yy, yy + data->n_ode, data->full.begin());
  return data->full.data();
}

int RhsCallback(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* data = static_cast<CallbackData*>(user);
  return Guard(data, [&] {
    data->system->Rhs(t, Full(data, y), data->full_dot.data());
    std::copy(data->full_dot.begin(), data->full_dot.begin() + data->n_ode,
              N_VGetArrayPointer(ydot));
    const sunindextype n = N_VGetLength(ydot);
    const double* f = N_VGetArrayPointer(ydot);
    for (sunindextype i = 0; i < n; ++i)
      if (!std::isfinite(f[i])) return 1;  // recoverable: CVODE retries with a smaller step
    return 0;
  });
}

int QuadCallback(sunrealtype t, N_Vector y, N_Vector yQdot, void* user) {
  auto* data = static_cast<CallbackData*>(user);
  return Guard(data, [&] {
    data->system->Rhs(t, Full(data, y), data->full_dot.data());
    std::copy(data->full_dot.begin() + data->n_ode, data->full_dot.end(),
              N_VGetArrayPointer(yQdot));
    return 0;
  });
}

int JacCallback(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user,
                N_Vector, N_Vector, N_Vector) {
  auto* data = static_cast<CallbackData*>(user);
  return Guard(data, [&] {
    data->system->Jacobian(t, Full(data, y), SUNDenseMatrix_Data(J));
    return 0;
  });
}

int RootCallback(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto* data = static_cast<CallbackData*>(user);
  return Guard(data, [&] {
    data->system->Roots(t, Full(data, y), g);
    return 0;
  });
}

// RAII for the SUNDIALS objects of one run.
struct CvodeSession {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, abstol = nullptr, yQ = nullptr, abstolQ = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  ~CvodeSession() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (abstol) N_VDestroy(abstol);
    if (yQ) N_VDestroy(yQ);
    if (abstolQ) N_VDestroy(abstolQ);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

}  // namespace

void Integrate(OdeSystem& system, double t0, double t_end, std::vector<double>& x,
               const SolverOptions& options, double sample_dt, std::vector<double> breakpoints,
               const SampleObserver& observer, SolverStats* stats_out) {
  Integrate(system, t0, t_end, x, options, sample_dt, std::move(breakpoints), observer,
            stats_out, IntegrateCheckpoint{});
}

void Integrate(OdeSystem& system, double t0, double t_end, std::vector<double>& x,
               const SolverOptions& options, double sample_dt, std::vector<double> breakpoints,
               const SampleObserver& observer, SolverStats* stats_out,
               const IntegrateCheckpoint& checkpoint) {
  *stats_out = SolverStats{};
  const IntegratorSnapshot* resume = checkpoint.resume;
  if (resume) x = resume->x;
  const int n = system.size();
  if (static_cast<int>(x.size()) != n)
    throw SimulationError("initial state has " + std::to_string(x.size()) + " entries, model " +
                          std::to_string(n));
  if (!(t_end > t0)) throw InputError("t_end_s must be greater than the start time");

  // Only the breakpoints strictly inside (t0, t_end) matter; the end is a stop of its own.
  const double eps_t = cvode_support::StopTolerance(t_end);
  cvode_support::MakeStops(&breakpoints, t0, t_end, eps_t, t_end, [](double b) { return b; });
  if (resume && breakpoints != resume->stops)
    throw SimulationError("a saved run does not fit this one: its stops (input breakpoints) "
                          "differ");
  // CVODE starts at the saved root's time when resuming (the loop's t0 stays the run's).
  const double t_start = resume ? resume->at.t : t0;

  const int nq = system.num_quadratures();
  const int m = n - nq;
  CallbackData data;
  data.system = &system;
  data.n_ode = m;
  data.full = x;
  data.full_dot.assign(n, 0.0);
  CvodeSession s;
  if (SUNContext_Create(nullptr, &s.ctx) != 0) throw SimulationError("SUNContext_Create failed");
  s.y = N_VNew_Serial(m, s.ctx);
  UseCompiledSerialOps(s.y);  // before CVodeInit clones it (core/sim/serial_vector_ops.h)
  s.abstol = N_VNew_Serial(m, s.ctx);
  std::copy(x.begin(), x.begin() + m, N_VGetArrayPointer(s.y));
  if (nq > 0) {
    s.yQ = N_VNew_Serial(nq, s.ctx);
    UseCompiledSerialOps(s.yQ);
    std::copy(x.begin() + m, x.end(), N_VGetArrayPointer(s.yQ));
  }
  {
    std::vector<double> scale(n, 1.0);
    system.StateScales(scale.data());
    double* a = N_VGetArrayPointer(s.abstol);
    for (int i = 0; i < m; ++i) a[i] = options.atol * scale[i];
  }
  s.mem = CVodeCreate(CV_BDF, s.ctx);
  if (!s.mem) throw SimulationError("CVodeCreate failed");
  CVodeSetErrHandlerFn(s.mem, cvode_support::Handler, static_cast<cvode_support::Errors*>(&data));
  Check(CVodeInit(s.mem, RhsCallback, t_start, s.y), "CVodeInit", data);
  Check(CVodeSVtolerances(s.mem, options.rtol, s.abstol), "CVodeSVtolerances", data);
  Check(CVodeSetUserData(s.mem, &data), "CVodeSetUserData", data);
  if (nq > 0) {
    Check(CVodeQuadInit(s.mem, QuadCallback, s.yQ), "CVodeQuadInit", data);
    // The energies are checked by balances (MODEL.md §2), so they get the same error
    // control as the states, with their own scales.
    s.abstolQ = N_VNew_Serial(nq, s.ctx);
    std::vector<double> scale(n, 1.0);
    system.StateScales(scale.data());
    for (int i = 0; i < nq; ++i) N_VGetArrayPointer(s.abstolQ)[i] = options.atol * scale[m + i];
    Check(CVodeQuadSVtolerances(s.mem, options.rtol, s.abstolQ), "CVodeQuadSVtolerances", data);
    Check(CVodeSetQuadErrCon(s.mem, SUNTRUE), "CVodeSetQuadErrCon", data);
  }
  s.A = NewCompiledDenseMatrix(m, m, s.ctx);  // core/sim/dense_linear_solver.h
  if (!s.A) throw SimulationError("could not allocate the Newton matrix");
  s.LS = NewCompiledDenseSolver(s.y, s.A, s.ctx);
  if (!s.LS) throw SimulationError("could not allocate the dense linear solver");
  Check(CVodeSetLinearSolver(s.mem, s.LS, s.A), "CVodeSetLinearSolver", data);
  Check(CVodeSetJacFn(s.mem, JacCallback), "CVodeSetJacFn", data);
  cvode_support::SetStepOptions(s.mem, options, data);
  const int nroots = system.num_roots();
  if (nroots > 0) Check(CVodeRootInit(s.mem, nroots, RootCallback), "CVodeRootInit", data);

  // The counters of the CVODE calls since the last CVodeReInit (which zeroes them) are added
  // to `base`, the counters before it; events and restarts are counted in `base` directly.
  SolverStats base = resume ? resume->stats : SolverStats{};
  auto current = [&]() {
    SolverStats c = base;
    Accumulate(s.mem, &c);
    return c;
  };
  // solver.max_steps is the budget of the whole run: before every CVode call the call's own
  // limit (CVODE's mxstep counts the steps of one call) is set to what is left of it.
  auto budget_error = [&](double t) {
    return SimulationError("solver.max_steps = " + std::to_string(options.max_steps) +
                           " steps (the budget of the whole run) used up at t = " +
                           FormatTime(t) + " s of t_end_s = " + FormatTime(t_end) +
                           " s; raise solver.max_steps, or loosen solver.rtol or "
                           "solver.max_step_s");
  };
  auto set_budget = [&](double t, double tout) {
    long used = 0;
    CVodeGetNumSteps(s.mem, &used);
    long left = static_cast<long>(options.max_steps) - base.steps - used;
    if (left <= 0) {
      // Budget spent: only a sample inside the last step (interpolated, no step) is allowed.
      double tn = t;
      CVodeGetCurrentTime(s.mem, &tn);
      if (!(used > 0 && tout <= tn)) throw budget_error(t);
      left = 1;  // CVODE takes no step for it
    }
    Check(CVodeSetMaxNumSteps(s.mem, left), "CVodeSetMaxNumSteps", data);
  };
  auto restart = [&](double t) {
    base = current();
    std::copy(data.full.begin(), data.full.begin() + m, N_VGetArrayPointer(s.y));
    Check(CVodeReInit(s.mem, t, s.y), "CVodeReInit", data);
    if (nq > 0) {
      std::copy(data.full.begin() + m, data.full.end(), N_VGetArrayPointer(s.yQ));
      Check(CVodeQuadReInit(s.mem, s.yQ), "CVodeQuadReInit", data);
    }
    if (options.initial_step > 0) CVodeSetInitStep(s.mem, options.initial_step);
    ++base.restarts;
  };

  // The whole state at the current time: the ODE part from CVODE, the quadratures from
  // CVodeGetQuad (interpolated to the same time).
  bool stepped = resume != nullptr;  // the quadratures of a resumed run are the snapshot's
  auto sync = [&]() {
    const double* yy = N_VGetArrayPointer(s.y);
    std::copy(yy, yy + m, data.full.begin());
    if (nq > 0 && stepped) {
      double tq = 0.0;
      Check(CVodeGetQuad(s.mem, &tq, s.yQ), "CVodeGetQuad", data);
      const double* q = N_VGetArrayPointer(s.yQ);
      std::copy(q, q + nq, data.full.begin() + m);
    }
    return data.full.data();
  };
  // On a failure (any exception out of the loop below: CVODE, the budget, the observer, a
  // mode switch) the caller still gets the counters so far and, in x, the state at the last
  // time CVODE reached (its y(t_n) after a failed call, else the last returned state), so the
  // final metrics of a failed run are of that time.
  std::vector<double> last_good(data.full);
  bool failed_at_tn = false;
  struct OnFailure {
    std::function<void()> report;
    int uncaught = std::uncaught_exceptions();
    ~OnFailure() {
      if (std::uncaught_exceptions() > uncaught) report();
    }
  } on_failure{[&]() noexcept {
    *stats_out = current();
    if (failed_at_tn) {
      try {
        sync();
        last_good.assign(data.full.begin(), data.full.end());
      } catch (...) {
        // keep the last returned state
      }
    }
    std::copy(last_good.begin(), last_good.end(), x.begin());
  }};
  double* y = data.full.data();
  // In a model whose time inputs are continuous (OdeSystem::InputsContinuousInTime: piecewise-
  // linear profiles, whose knots are kinks; pchip would be C¹ and need no stop at all), a
  // switch (the model's OnRoots or OnBreakpoint at t) that changes neither the state, nor the
  // right-hand side (within rounding), nor the root functions at t is no discontinuity: a
  // kink of a piecewise-linear command. The run then goes on with CVODE's step and order
  // history instead of a CVodeReInit at order 1 (issue 24). At a root CVODE's last step may
  // reach past t, so the RHS there must be the same function: the unchanged root functions
  // say no mode switched (every mode switch of the models changes a root function).
  cvode_support::SwitchCheck check(system, n);
  auto jumps = [&](double te, bool after_root, const std::function<void()>& apply) {
    if (options.restart_at_kinks || !system.InputsContinuousInTime()) {
      apply();
      return true;
    }
    check.Before(te, y);
    apply();
    return check.Jumped(te, y, after_root);
  };

  cvode_support::StopLoopDriver driver;
  driver.set_budget = set_budget;
  driver.returned = [&](int flag, double t) {
    stepped = true;
    if (flag < 0) {
      failed_at_tn = true;
      if (flag == CV_TOO_MUCH_WORK) throw budget_error(t);  // our mxstep: the budget's rest
      Check(flag, "at t = " + FormatTime(t) + " s: CVode", data);
    }
    sync();
    last_good.assign(data.full.begin(), data.full.end());
  };
  driver.root = [&](double t, const int* dirs) {
    ++base.events;
    return jumps(t, true, [&] { system.OnRoots(t, y, dirs); });
  };
  driver.monitor = [&](double t, const int*) { system.OnMonitorRoot(t, y); };
  driver.breakpoint = [&](double t, std::size_t, bool restart_pending) {
    return jumps(t, false, [&] { system.OnBreakpoint(t, y); }) || restart_pending;
  };
  driver.restart = restart;
  driver.continued = [&] { ++base.continued; };
  driver.emit = [&](double te) {
    if (observer) observer(te, y);
  };
  // Saving (IntegrateCheckpoint): only where every switch restarts CVODE, so that nothing of
  // its history crosses the saved one.
  bool save_pending = !resume && checkpoint.save_here &&
                      (options.restart_at_kinks || !system.InputsContinuousInTime());
  if (save_pending)
    driver.at_root = [&](const StopLoopPosition& at) {
      if (!save_pending || !checkpoint.save_here(at.t, at.dirs.data())) return;
      save_pending = false;
      checkpoint.saved(IntegratorSnapshot{at, data.full, current(), breakpoints});
    };
  cvode_support::RunStopLoop(s.mem, s.y, t0, sample_dt, eps_t, breakpoints, nroots,
                             system.first_monitor_root(), data, driver,
                             resume ? &resume->at : nullptr);
  *stats_out = current();
  sync();
  std::copy(data.full.begin(), data.full.end(), x.begin());
}

SolverStats Integrate(OdeSystem& system, double t0, double t_end, std::vector<double>& x,
                      const SolverOptions& options, double sample_dt,
                      std::vector<double> breakpoints, const SampleObserver& observer) {
  SolverStats stats;
  Integrate(system, t0, t_end, x, options, sample_dt, std::move(breakpoints), observer, &stats);
  return stats;
}

}  // namespace wedgeshift
