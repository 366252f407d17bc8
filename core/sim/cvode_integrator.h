#pragma once
// The one place that talks to CVODES: BDF + Newton + dense direct solver with the system's
// own (AutoDiff) Jacobian, root finding for the non-smooth points, a stop at every input
// breakpoint and a re-init where the state or the right-hand side jumps (an event, a mode
// switch); a kink of a piecewise-linear input is a stop only.
#include <functional>
#include <vector>

#include "core/sim/ode_system.h"
#include "core/sim/solver_options.h"

namespace wedgeshift {

struct SolverStats {
  long steps = 0;
  long rhs_evals = 0;
  long jac_evals = 0;
  long root_evals = 0;
  long nonlinear_iters = 0;
  long error_test_failures = 0;
  long convergence_failures = 0;
  long events = 0;       // roots handled (mode switches)
  long restarts = 0;     // CVodeReInit calls (events + breakpoints where x or ẋ jumps)
  long continued = 0;    // events + breakpoints with no jump: a stop, CVODE's history kept
};

// Called at every sample time with the state there; `after_event` samples are extra rows at an
// event time (the state after the switch) so that plots show the jump.
using SampleObserver = std::function<void(double t, const double* x)>;

// Integrates from t0 to t_end. x holds x(t0) on entry and x(t_end) on return. Samples at
// t0, t0 + dt, ... t_end (dt <= 0: only t_end). Breakpoints (any order, outside (t0, t_end)
// ignored) are stop times, with a restart if the model's OnBreakpoint makes x or ẋ jump;
// breakpoints, roots and t_end closer than 1e-12 max(1, |t_end|) are one instant. options.max_steps is the step budget of the whole
// call (all CVode calls and restarts together).
//
// Throws SimulationError with CVODE's flag and the time on failure; a used-up budget says
// "solver.max_steps = N used up at t = ... s". An exception thrown by the observer (e.g. a
// full disk) propagates unchanged. Either way *stats holds the counters up to the failure and
// x the state at the last time CVODE reached, so a failed run still reports what it did.
void Integrate(OdeSystem& system, double t0, double t_end, std::vector<double>& x,
               const SolverOptions& options, double sample_dt, std::vector<double> breakpoints,
               const SampleObserver& observer, SolverStats* stats);

// The same, returning the counters (nothing of a failed run comes back but the exception).
SolverStats Integrate(OdeSystem& system, double t0, double t_end, std::vector<double>& x,
                      const SolverOptions& options, double sample_dt,
                      std::vector<double> breakpoints, const SampleObserver& observer);

}  // namespace wedgeshift
