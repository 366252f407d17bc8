#pragma once
// The one interface of a scenario's model (issue 19), whatever its kind: bench (paper §6.1),
// powertrain (paper §4 and Appendix) or the generic driveline (issue 25). Simulate, the
// gradient and every library above ask a model through this interface only; the kind of a
// scenario is looked at once, in MakeModel (core/sim/model_factory.h).
//
// As Drake's LeafSystem<T> declares its state, outputs and witness functions once for the
// simulator, a Model gives
//   - the ODE with modes that the CVODE adapter integrates (ode(): an OdeSystem, the hot path,
//     reached through its virtual Rhs/Jacobian/Roots as before), and its sensitivity form when
//     the model carries parametric sensitivities (sensitivity_system(), core/sim/
//     sensitivity_system.h),
//   - its initial state, the breakpoints of its inputs, its signal row and its names, its
//     events and its final metrics,
//   - the rows its window metrics need (the powertrain's shift metrics: a span of sample rows
//     around the shift, core/shift/shift_metrics.h) and those metrics after a run, on double
//     and, for the gradient, on SensAD.
// Virtual functions cannot be templates, so the signal row has one overload per scalar (as
// core/sim/clutch_actuator.h); each model writes it once as a template and forwards.
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/common/autodiff.h"
#include "core/sim/autodiff_system.h"
#include "core/sim/model_event.h"
#include "core/sim/ode_system.h"
#include "core/sim/sensitivity_system.h"
#include "core/sim/sim_result.h"

namespace wedgeshift {

namespace shift_metrics_t {
template <typename T>
struct MetricT;
}  // namespace shift_metrics_t

// The sample rows a model's window metrics read: the last two before t_begin, then every row
// up to t_cap (simulate.h). Inactive (the default): no window metrics.
struct MetricWindow {
  bool active = false;
  double t_begin = std::numeric_limits<double>::infinity();
  double t_cap = -std::numeric_limits<double>::infinity();
  // For the up-front memory check's message: what the window is, with its keys and values
  // ("the shift window (powertrain.shift.time_limit_s = 2 s + 0.3 s)"), and the key to lower.
  std::string what;
  std::string key_to_lower;
};

// What a model keeps of a run outside the state vector (modes, stick/slip, the events so
// far), saved at a snapshot of the run (core/sim/simulate.h, RunSnapshot): each model its own.
struct ModelRunState {
  virtual ~ModelRunState() = default;
};

class Model {
 public:
  virtual ~Model() = default;

  // --- The ODE ---------------------------------------------------------------------------
  // What the integrator runs (the model itself).
  virtual OdeSystem& ode() = 0;
  // The same with parametric sensitivities, or nullptr for a model without them.
  virtual SensitivitySystem* sensitivity_system() { return nullptr; }
  // Cross checks of a run of length t_end (s) that no config section can make alone; throws
  // InputError before any integration. Default: none.
  virtual void CheckRun(double /*t_end*/) const {}

  // --- One run ---------------------------------------------------------------------------
  // x(0), with the initial modes resolved (starts a run: the events are cleared).
  virtual std::vector<double> InitialState() = 0;
  // Times where an input has a corner or a step (stops of the integrator).
  virtual std::vector<double> Breakpoints() const = 0;
  // The signal columns, unit-suffixed, time_s first; Signals() writes them in this order.
  virtual std::vector<std::string> SignalNames() const = 0;
  virtual std::vector<double> Signals(double t, const double* x) const = 0;
  // The same row into *values, with *xdot as scratch (a caller that asks for many rows keeps
  // both buffers' capacity). The SensAD overload (models with sensitivities) gives the
  // derivatives of every signal with respect to the seeded parameters.
  virtual void Signals(double t, const double* x, std::vector<double>* values,
                       std::vector<double>* xdot) const;
  virtual void Signals(double t, const SensAD* x, std::vector<SensAD>* values,
                       std::vector<SensAD>* xdot) const;
  virtual const std::vector<ModelEvent>& events() const = 0;
  // Totals at the end of a run (energies, balances) for metrics.json.
  virtual std::vector<Metric> FinalMetrics(const double* x) const = 0;
  // The final metrics that are one state each (key, state index): their gradients are rows of
  // the sensitivity matrix. Default: none.
  virtual std::vector<std::pair<std::string, int>> FinalStateMetrics() const { return {}; }

  // --- Window metrics --------------------------------------------------------------------
  virtual MetricWindow metric_window() const { return {}; }
  // After a run: its metrics from the window's rows (columns as SignalNames()). *error is set
  // when the run ended before the window did (metrics of part of it). Default: none.
  virtual void AppendWindowMetrics(const Trajectory& /*window*/, double /*t_end*/,
                                   std::vector<Metric>* /*metrics*/,
                                   std::string* /*error*/) const {}
  // The columns the window metrics read (after a run), and the same metrics on SensAD from
  // those columns' window rows with their derivatives (series[j]: column columns[j]);
  // params: the seeded parameters' addresses (a parameter that moves the window, such as the
  // shift command time, is found by address). Throws SimulationError for a cut window.
  virtual std::vector<std::string> WindowMetricColumns() const { return {}; }
  virtual std::vector<shift_metrics_t::MetricT<SensAD>> WindowMetricsAD(
      const std::vector<std::string>& columns, const std::vector<std::vector<SensAD>>& series,
      const std::vector<const double*>& params, double t_end) const;

  // --- Saving a run part-way (core/sim/simulate.h, RunSnapshot) --------------------------
  // True at the root return (t, dirs: the crossings, before their switch) where a run may be
  // saved: the first instant at which the inputs a calibration problem varies can act (the
  // powertrain: the shift command). Default: none.
  virtual bool IsSnapshotRoot(double /*t*/, const int* /*dirs*/) const { return false; }
  // The run state outside x, at such a root; nullptr: this model cannot be saved.
  virtual std::shared_ptr<const ModelRunState> SaveRunState() const { return nullptr; }
  // Puts a saved run state back, into a model of the same structure just set up by
  // InitialState(); throws std::invalid_argument for a state of another model or structure.
  virtual void RestoreRunState(const ModelRunState& /*state*/);

  // The metrics `gradient` reports when none are asked for (core/sim/gradient.h).
  virtual std::vector<std::string> DefaultGradientMetrics() const { return {}; }
};

// The base of a model with parametric sensitivities, written once on the scalar (CRTP).
// Derived provides Eval<T> (core/sim/autodiff_system.h) and
//   template <typename T>
//   void SignalsT(double t, const T* x, std::vector<T>* values, std::vector<T>* xdot) const;
// the ODE, its sensitivity form and the per-scalar signal rows come from here.
template <class Derived>
class SensitivityModel : public AutoDiffOdeSystem<Derived, SensitivitySystem>, public Model {
 public:
  OdeSystem& ode() override { return *this; }
  SensitivitySystem* sensitivity_system() override { return this; }
  std::vector<double> Signals(double t, const double* x) const override {
    std::vector<double> values, xdot;
    self().template SignalsT<double>(t, x, &values, &xdot);
    return values;
  }
  void Signals(double t, const double* x, std::vector<double>* values,
               std::vector<double>* xdot) const override {
    self().template SignalsT<double>(t, x, values, xdot);
  }
  void Signals(double t, const SensAD* x, std::vector<SensAD>* values,
               std::vector<SensAD>* xdot) const override {
    self().template SignalsT<SensAD>(t, x, values, xdot);
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace wedgeshift
