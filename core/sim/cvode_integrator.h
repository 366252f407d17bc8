#pragma once
// The one place that talks to CVODES: BDF + Newton + dense direct solver with the system's
// own (AutoDiff) Jacobian, root finding for the non-smooth points, a stop at every input
// breakpoint and a re-init where the state or the right-hand side jumps (an event, a mode
// switch); a kink of a piecewise-linear input is a stop only.
#include <functional>
#include <vector>

#include "core/sim/ode_system.h"
#include "core/sim/solver_options.h"
#include "core/sim/stop_loop_position.h"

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

// A run saved at a root return, before its switch (IntegrateCheckpoint): the whole state
// there (quadratures included, as the switch sees it), the counters up to it, where the loop
// stands, and the run's stops (a run that goes on from it must have the same).
struct IntegratorSnapshot {
  StopLoopPosition at;
  std::vector<double> x;
  SolverStats stats;
  std::vector<double> stops;
};

// Saving a run at one root and going on from there. A run resumed from a snapshot is
// bit-identical to the run it was saved from continued, because the saved switch restarts
// CVODE (CVodeReInit: order 1, a new first step, a new Jacobian, the counters of the next
// leg from zero), so nothing of CVODE's history crosses it: the resumed run sets up a fresh
// CVODE at the root's time on the saved state and takes up the switch there
// (tests/core/sim/integrator_checkpoint_test.cc). Saving is offered only where every switch
// restarts (solver.restart_at_kinks, or a system whose inputs can step, OdeSystem::InputsContinuousInTime).
struct IntegrateCheckpoint {
  // Asked at every root return (t, dirs of the crossings) before the switch, until it says
  // true once: save the run here. Empty: never save.
  std::function<bool(double t, const int* dirs)> save_here;
  // Receives the snapshot (during the run, before the switch it saved).
  std::function<void(IntegratorSnapshot&& snapshot)> saved;
  // Not null: go on from this snapshot (read only; any number of runs at once) instead of
  // starting at t0 from x. t0, t_end, sample_dt, the options and the breakpoints must be the
  // run's that saved it; x is ignored (the snapshot's is used) and comes back as x(t_end).
  const IntegratorSnapshot* resume = nullptr;
};
void Integrate(OdeSystem& system, double t0, double t_end, std::vector<double>& x,
               const SolverOptions& options, double sample_dt, std::vector<double> breakpoints,
               const SampleObserver& observer, SolverStats* stats,
               const IntegrateCheckpoint& checkpoint);

// The same, returning the counters (nothing of a failed run comes back but the exception).
SolverStats Integrate(OdeSystem& system, double t0, double t_end, std::vector<double>& x,
                      const SolverOptions& options, double sample_dt,
                      std::vector<double> breakpoints, const SampleObserver& observer);

}  // namespace wedgeshift
