#pragma once
// A model that also gives forward parametric sensitivities s = ∂x/∂p (issue 7): the same RHS,
// roots and reset maps as OdeSystem, evaluated on AutoDiff scalars while the parameters are
// seeded (core/common/parameter_seed.h). The integrator (core/sim/sensitivity_integrator.h)
// seeds the state with the current sensitivities, so one SensAD evaluation returns the
// directional derivatives f_x s_k + f_p,k of every parameter k at once, and the same for the
// root functions (g_x s + g_p) and the reset maps (R_x s + R_p) at the events.
#include <vector>

#include "core/common/autodiff.h"
#include "core/sim/ode_system.h"

namespace wedgeshift {

class SensitivitySystem : public OdeSystem {
 public:
  // ẋ = f(t, x, p) in the current mode, on SensAD scalars (parameters read through Par<SensAD>).
  virtual void RhsAD(double t, const SensAD* x, SensAD* xdot) = 0;
  // The root functions of the current mode on SensAD scalars. Must have the same values as Roots.
  virtual void RootsAD(double t, const SensAD* x, SensAD* g) = 0;
  // Exactly what OnRoots does (mode switch and state reset x⁺ = R(x⁻, p)), on SensAD scalars, so
  // the derivatives of x⁺ are R_x ẋ + R_p for the seeded directions.
  virtual void OnRootsAD(double t, SensAD* x, const int* dirs) = 0;
  // The breakpoints with their derivatives with respect to the seeded parameters (a profile
  // knot time moves its breakpoint): the same times as the plain run's breakpoints.
  virtual std::vector<SensAD> BreakpointsAD() const = 0;
  // ∂x(t0)/∂p, for the seeded directions (an initial state that is a parameter).
  virtual std::vector<SensAD> InitialStateAD() const = 0;
  // Called at an event just before OnRootsAD with dτ/dp (one entry per parameter) of the event
  // time τ: a model whose later dynamics depend on when the event happened (a shift phase that
  // starts at τ, so its profiles run in t − τ) keeps it. Default: nothing depends on it.
  virtual void SetEventTimeGradient(const std::vector<double>& /*dtau_dp*/) {}
};

}  // namespace wedgeshift
