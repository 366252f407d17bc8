#pragma once
// What the CVODE adapter integrates: a smooth ODE within the current discrete mode, root
// functions that cross zero at every non-smooth point, and a hook that switches mode (and may
// jump the state, e.g. a plastic impact) when CVODE has located a root.
namespace wedgeshift {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  // The last num_quadratures() states are integrals (energies): their derivatives feed back
  // into nothing, so CVODES integrates them as quadratures, outside the Newton system (the
  // dense LU then works on size() − num_quadratures() unknowns). Jacobian() fills only the
  // leading (size() − num_quadratures()) square block.
  virtual int num_quadratures() const { return 0; }
  // ẋ = f(t, x) in the current mode. May throw; the adapter turns that into a CVODE error.
  virtual void Rhs(double t, const double* x, double* xdot) = 0;
  // ∂f/∂x of the leading n = size() − num_quadratures() states, column-major n × n.
  virtual void Jacobian(double t, const double* x, double* J) = 0;
  // Scale of each state for the absolute tolerance (atol_i = atol · scale_i).
  virtual void StateScales(double* scale) const = 0;
  virtual int num_roots() const = 0;
  virtual void Roots(double t, const double* x, double* g) = 0;
  // CVODE stopped at t on the roots with dirs[i] != 0 (+1 rising, −1 falling). Update the
  // mode; may modify x. Returns true if x was modified.
  virtual bool OnRoots(double t, double* x, const int* dirs) = 0;
  // Re-evaluate modes from the state after a restart at a breakpoint (inputs kinked).
  virtual void OnBreakpoint(double /*t*/, const double* /*x*/) {}
  // The roots from first_monitor_root() on are monitors, not switches (issue 20 §4: "peaks
  // located exactly, a root of the derivative"): a root of a signal's time derivative marks
  // its extremum. They change no mode: the integrator stops there without a restart, keeping
  // CVODE's history, calls OnMonitorRoot instead of OnRoots, and counts no event. A root of
  // a switch at the same instant is handled as a switch (its OnRoots ignores the monitors).
  virtual int first_monitor_root() const { return num_roots(); }
  virtual void OnMonitorRoot(double /*t*/, const double* /*x*/) {}
  // True when every input the right-hand side reads as a function of t is continuous in t
  // (piecewise-linear Profiles: a breakpoint or a kink is a kink, never a step). Only then may
  // the integrator treat a switch that changes neither x, nor f(t, x), nor the root functions
  // as a stop without a restart (core/sim/cvode_integrator.h); false (the default): every
  // breakpoint and every root restarts CVODE.
  virtual bool InputsContinuousInTime() const { return false; }
};

}  // namespace wedgeshift
