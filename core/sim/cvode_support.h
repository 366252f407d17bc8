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

#include <cvodes/cvodes.h>

#include "core/common/error.h"
#include "core/sim/cvode_integrator.h"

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
