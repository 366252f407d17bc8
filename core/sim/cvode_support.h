#pragma once
// What both CVODE drivers (core/sim/cvode_integrator.cc, core/sim/sensitivity_integrator.cc)
// need around CVODE's C interface: the errors its callbacks and its own handler leave, the
// guard that keeps exceptions out of C (STYLE.md), the check that turns a failed call into one
// SimulationError naming the call and the first cause, times in messages, and the counters.
#include <algorithm>
#include <cmath>
#include <exception>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <cvodes/cvodes.h>

#include "core/common/error.h"
#include "core/sim/cvode_integrator.h"
#include "core/sim/ode_system.h"
#include "core/sim/solver_options.h"

namespace wedgeshift::cvode_support {

// A driver's callback data derives from this; CVODE's error handler gets it as its own data
// (CVodeSetErrHandlerFn(mem, Handler, static_cast<Errors*>(&data))).
struct Errors {
  std::string error;        // the first exception message from a callback
  std::string cvode_error;  // the last message of CVODE's own error handler
};

inline void Handler(int, const char*, const char* function, char* msg, void* errors) {
  static_cast<Errors*>(errors)->cvode_error = std::string(function) + ": " + msg;
}

// f() inside a C callback: an exception becomes −1 (unrecoverable for CVODE) with its message
// kept for Check.
template <class F>
int Guard(Errors* e, F&& f) {
  try {
    return f();
  } catch (const std::exception& x) {
    if (e->error.empty()) e->error = x.what();
    return -1;
  }
}

inline void Check(int flag, const std::string& call, const Errors& e) {
  if (flag >= 0) return;
  std::string msg = "CVODE " + call + " failed (flag " + std::to_string(flag) + ")";
  if (!e.error.empty()) msg += ": " + e.error;
  else if (!e.cvode_error.empty()) msg += ": " + e.cvode_error;
  throw SimulationError(msg);
}

// Times in messages: 6 significant digits ("3.09", "0.0123", "1e+04").
inline std::string FormatTime(double t) {
  std::ostringstream o;
  o << std::setprecision(6) << t;
  return o.str();
}

// Times closer than this are one instant (s): breakpoints, stop times, samples and the root
// times CVODE returns (which may lie a few ulps either side of a breakpoint at the same
// instant: 0.01 + 0.1 against a t_end_s of 0.11) are coalesced within it (issue 20 §5), and
// CVODE is never asked to integrate over a shorter interval (its CV_TOO_CLOSE).
inline double StopTolerance(double t_end) { return 1e-12 * std::max(1.0, std::abs(t_end)); }

// The right-hand side is continuous across a switch at one (t, x) when the values before and
// after agree within rounding (64 ulps of their size, elementwise): a knot of a piecewise-
// linear command, a phase whose commands start where the last one ended. Then the run goes on
// with CVODE's step and order history (a stop, no CVodeReInit at order 1): only a jump of the
// state or of the right-hand side needs the restart (issue 24).
inline bool ContinuousWithinRounding(const double* f_minus, const double* f_plus, int n) {
  constexpr double kUlps = 64.0 * std::numeric_limits<double>::epsilon();
  for (int i = 0; i < n; ++i) {
    const double d = std::abs(f_plus[i] - f_minus[i]);
    if (!(d <= kUlps * (std::abs(f_plus[i]) + std::abs(f_minus[i])))) return false;  // NaN too
  }
  return true;
}

// A switch at te (the model's OnRoots or OnBreakpoint) is a stop without a restart when it
// changes neither the state, nor the right-hand side beyond rounding, nor the root functions
// (every mode switch of the models changes a root function): a kink of a piecewise-linear
// command. Both drivers decide with this one rule, so a plain run and a sensitivity run take
// the same stops and restarts (issue 24). Before() just before the switch, Jumped() after it;
// buffers sized once.
class SwitchCheck {
 public:
  SwitchCheck(OdeSystem& system, int n)
      : system_(system), nroots_(system.num_roots()), x_(n), f_minus_(n), f_plus_(n),
        g_minus_(std::max(nroots_, 1)), g_plus_(std::max(nroots_, 1)),
        g_after_(std::max(nroots_, 1)) {}
  void Before(double te, const double* x) {
    std::copy(x, x + x_.size(), x_.begin());
    system_.Rhs(te, x, f_minus_.data());
    if (nroots_ > 0) system_.Roots(te, x, g_minus_.data());
  }
  // after_root: the stop is a root CVODE returned. Then a root function that is exactly 0 at
  // te and still 0 just after (at te + δ, the same x: a root function constant at 0) also
  // needs the restart: going on, CVODE's next call would find it 0 at t and at t + smallh
  // (cvRcheck2: "Root found at and very near t", flag −22, seen on the shipped 1→2 shifts at a
  // break-away), where CVodeReInit's first check masks a root that starts at 0. A kink's root
  // t − t_k is 0 at the kink only and does not count.
  bool Jumped(double te, const double* x, bool after_root) {
    if (!std::equal(x_.begin(), x_.end(), x)) return true;
    system_.Rhs(te, x, f_plus_.data());
    if (nroots_ > 0) system_.Roots(te, x, g_plus_.data());
    if (after_root && std::find(g_plus_.begin(), g_plus_.begin() + nroots_, 0.0) !=
                          g_plus_.begin() + nroots_) {
      system_.Roots(te + 1e-13 * std::max(1.0, std::abs(te)), x, g_after_.data());
      for (int i = 0; i < nroots_; ++i)
        if (g_plus_[i] == 0.0 && g_after_[i] == 0.0) return true;
    }
    return !ContinuousWithinRounding(f_minus_.data(), f_plus_.data(),
                                     static_cast<int>(x_.size())) ||
           !std::equal(g_minus_.begin(), g_minus_.end(), g_plus_.begin());
  }

 private:
  OdeSystem& system_;
  int nroots_;
  std::vector<double> x_, f_minus_, f_plus_, g_minus_, g_plus_, g_after_;
};

// The step controls of solver: (BDF order, largest and first step) on a created session.
inline void SetStepOptions(void* mem, const SolverOptions& options, const Errors& e) {
  Check(CVodeSetMaxOrd(mem, options.max_order), "CVodeSetMaxOrd", e);
  if (options.max_step > 0) Check(CVodeSetMaxStep(mem, options.max_step), "CVodeSetMaxStep", e);
  if (options.initial_step > 0)
    Check(CVodeSetInitStep(mem, options.initial_step), "CVodeSetInitStep", e);
}

// Adds the counters of the CVODE session since its last (re)initialisation.
inline void Accumulate(void* mem, SolverStats* s) {
  long v = 0;
  CVodeGetNumSteps(mem, &v); s->steps += v;
  CVodeGetNumRhsEvals(mem, &v); s->rhs_evals += v;
  CVodeGetNumJacEvals(mem, &v); s->jac_evals += v;
  CVodeGetNumGEvals(mem, &v); s->root_evals += v;
  CVodeGetNumNonlinSolvIters(mem, &v); s->nonlinear_iters += v;
  CVodeGetNumErrTestFails(mem, &v); s->error_test_failures += v;
  CVodeGetNumNonlinSolvConvFails(mem, &v); s->convergence_failures += v;
}

}  // namespace wedgeshift::cvode_support
