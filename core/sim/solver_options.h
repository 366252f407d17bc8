#pragma once
// CVODE settings that a scenario file carries (key `solver`).
#include "core/common/field.h"

namespace wedgeshift {

struct SolverOptions {
  double rtol = 1e-6;
  double atol = 1e-8;        // multiplied by each state's scale (OdeSystem::StateScales)
  double max_step = 0.0;     // s; 0 = no limit
  double initial_step = 0.0; // s; 0 = CVODE's estimate
  int max_steps = 200000;    // per simulation
  int max_order = 5;
  // Error test on the forward sensitivities too (issue 7: on by default). Off, the steps are
  // chosen for the states and energies alone (on the 1→2 shift 1.9× fewer steps); the
  // sensitivities are then as accurate as that step sequence happens to make them.
  bool sensitivity_error_control = true;
  // Where a switch leaves the state, the right-hand side and the root functions continuous (a
  // kink of a piecewise-linear command, core/sim/cvode_integrator.h): false = a stop only,
  // CVODE keeps its step and order history; true = a CVodeReInit at order 1 there too. The
  // plain and the sensitivity integrators decide by the same rule (cvode_support::SwitchCheck),
  // so a fit's Jacobians and residuals come from the same stops. Default true (issue 24,
  // session 9): on the 1→2 shift false saves 2.4 % of the RHS evaluations (1356 against 1389;
  // 5 of 19 stops continue, the others switch a mode or sit on a root that stays 0), and it
  // moves sampled extremes (a raw-jerk peak 0.5 %, a held block's T_fw minimum 0.16 N·m) and
  // friction work up to 3e-4 relative, more than rtol.
  bool restart_at_kinks = true;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Quantity{"rtol", &rtol, kUnit, 1e-12, 1e-1, "CVODE relative tolerance", false});
    a->Visit(Quantity{"atol", &atol, kUnit, 1e-16, 1.0,
                      "CVODE absolute tolerance, times each state's scale", false});
    a->Visit(Quantity{"max_step_s", &max_step, kUnit, 0.0, 10.0, "largest step, 0 = none", false});
    a->Visit(Quantity{"initial_step_s", &initial_step, kUnit, 0.0, 1.0,
                      "first step, 0 = CVODE's estimate", false});
    a->Visit(Count{"max_steps", &max_steps, 10, 100000000, "step budget of one run", false});
    a->Visit(Count{"max_order", &max_order, 1, 5, "highest BDF order", false});
    a->Visit(Flag{"sensitivity_error_control", &sensitivity_error_control,
                  "error test on the parametric sensitivities of `gradient` runs (default true)",
                  false});
    a->Visit(Flag{"restart_at_kinks", &restart_at_kinks,
                  "re-initialise CVODE at order 1 at every kink of a command too, not only where "
                  "the state or the right-hand side jumps (default true; false: the 1->2 shift "
                  "takes 2 % fewer RHS evaluations, sampled extremes move up to 0.5 %)",
                  false});
  }
};

}  // namespace wedgeshift
