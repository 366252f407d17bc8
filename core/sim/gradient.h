#pragma once
// Exact gradients of a scenario's outputs with respect to parameters by dotted name (issue 7):
// one run with CVODES forward sensitivities carried across every event (core/sim/
// sensitivity_integrator.h) instead of 2·p + 1 runs of finite differences.
//
// Metrics (names as `wedgeshift gradient --metrics` takes them):
//   final.<signal>        the signal at t_end (energies: final.electrical_energy_J, ...)
//   <signal>@<t>          the signal at sample time t (s), e.g. F_n_N@0.5
//   max.<signal>, min.<signal>
//                         the sampled peak; differentiable where its sample is unique (a peak
//                         flat over samples jumps between them: reported as not
//                         differentiable, no number)
//   event.<what>.time_s   time of the first event `what` (e.g. contact, force<0, open,
//                         "slope A"); event.<what>[k].time_s the k-th (0-based)
//   event.<what>.<signal> the signal just after that event (the row state after the switch)
//   events.count          not differentiable (a count): reported so, no number
//   shift.<metric>        (powertrain shifts) any metric of core/shift/shift_metrics.h, e.g.
//                         shift.shift_time_s, shift.jerk_rms_m_s3, shift.friction_energy.CB26_J;
//                         flags and sample-time metrics are reported as not differentiable
//   plus the model's final metrics that are integrals or states (e.g.
//   actuator.electrical_energy_J, clutch.friction_work_J).
// Gradients are per key unit of each parameter (d metric / d alpha_deg, per degree), the units
// `--set` uses.
#include <memory>
#include <string>
#include <vector>

#include "core/common/parameter_path.h"
#include "core/sim/scenario.h"
#include "core/sim/sensitivity_integrator.h"
#include "core/sim/sim_result.h"

namespace wedgeshift {

// A sensitivity run saved at the model's snapshot root (core/sim/simulate.h, RunSnapshot:
// the powertrain's shift command), read only once saved. A gradient run from it is
// bit-identical to the full one when its scenario differs only in what acts from that root
// on and it asks for the same parameters and metrics (the caller's rule: the sensitivities
// are then zero before the root); what ComputeGradient can see (the model's columns, x(0),
// the parameters' paths, the kept gradient columns, the grid, solver and window) it checks,
// throwing std::invalid_argument.
class GradientSnapshot {
 public:
  struct Data;  // core/sim/gradient.cc
  explicit GradientSnapshot(std::unique_ptr<Data> data);
  ~GradientSnapshot();
  double time_s() const;
  const Data& data() const { return *data_; }

 private:
  std::unique_ptr<Data> data_;
};

struct GradientRequest {
  std::vector<std::string> wrt;      // dotted parameter paths (as `--set`), ≥ 1
  std::vector<std::string> metrics;  // empty: the model's default list
  // Keep every sample row with the gradient of every signal (what a fit's Jacobian needs).
  bool keep_signal_gradients = false;
  // Memory the run may hold for its sample rows (values and gradient slots), estimated up
  // front as rows × 8 bytes × (columns + gradient slots); a scenario that needs more is refused
  // with an InputError naming t_end_s and sample_rate_Hz (issue 21 §3). `gradient
  // --max-memory-GB` sets it.
  double max_stored_bytes = 2.0 * (1 << 30);  // 2 GiB
  // Not null: save the run at the model's snapshot root into *save_snapshot (it stays null
  // where there is none, as SimulateOptions::save_snapshot). Not with keep_signal_gradients.
  std::shared_ptr<const GradientSnapshot>* save_snapshot = nullptr;
  // Not null: go on from this snapshot (GradientSnapshot for what fits).
  const GradientSnapshot* resume = nullptr;
};

struct MetricGradient {
  std::string name;
  double value = 0.0;
  bool differentiable = true;
  std::string note;               // why not, when !differentiable
  std::vector<double> gradient;   // per key unit of each parameter (empty if !differentiable)
};

struct GradientResult {
  std::vector<ParameterRef> parameters;  // resolved, in request order (point into a copy)
  std::vector<double> parameter_values;  // key units
  std::vector<MetricGradient> metrics;
  Trajectory trajectory;                 // rows only with keep_signal_gradients
  // signal_gradients[row][column * np + k] = d signal / d parameter k (key units).
  std::vector<std::vector<double>> signal_gradients;
  std::vector<ModelEvent> events;
  // Parameters no evaluation read through Par: their gradient is 0 (a phase that never ran, or a
  // parameter whose sensitivity the model does not carry: docs/gradients.md lists them).
  std::vector<std::string> unread;
  SensitivityStats stats;
  double wall_time_s = 0.0;
};

// Throws InputError for an unknown parameter or metric name (one line, naming it and what is
// allowed), SimulationError when the run fails.
GradientResult ComputeGradient(const Scenario& scenario, const GradientRequest& request);

// The same metrics from a plain run (what finite differences differentiate); NaN when a
// metric does not exist in that run (an event that did not happen).
double MetricFromRun(const SimResult& run, const std::string& metric);

// Central finite differences of `metrics` with relative step h (absolute where the value is
// 0: h in key units), per key unit, with plain Simulate runs: 2 · wrt.size() runs.
std::vector<std::vector<double>> FiniteDifferenceGradient(const Scenario& scenario,
                                                          const std::vector<std::string>& wrt,
                                                          const std::vector<std::string>& metrics,
                                                          double h);

// Default metrics of a scenario kind.
std::vector<std::string> DefaultGradientMetrics(const Scenario& scenario);

}  // namespace wedgeshift
