#pragma once
// The actuator bench of paper §6.1 (MODEL.md §6/§7): one dual-wedge actuator pressing a
// friction plate whose speed is prescribed (the input dyno in speed mode).
// State: θ_wb, θ̇_wb, the WedgeEnergy integrals, and the clutch's friction work.
#include <string>
#include <utility>
#include <vector>

#include "core/sim/autodiff_system.h"
#include "core/sim/model.h"
#include "core/sim/sensitivity_system.h"
#include "core/sim/signal_row.h"
#include "core/sim/scenario.h"
#include "core/sim/sim_result.h"
#include "core/sim/wedge_unit.h"

namespace wedgeshift {

class BenchModel final : public SensitivityModel<BenchModel> {
 public:
  explicit BenchModel(const BenchConfig& config);
  BenchModel(const BenchModel&) = delete;  // points into `config` and into itself
  BenchModel& operator=(const BenchModel&) = delete;

  int size() const override { return kStates; }
  int num_quadratures() const override { return kStates - kEnergy; }  // energies and work
  template <typename T>
  void Eval(double t, const T* x, T* xdot) const;

  void StateScales(double* scale) const override;
  int num_roots() const override { return kDualWedgeRoots; }
  void Roots(double t, const double* x, double* g) override;
  bool OnRoots(double t, double* x, const int* dirs) override;
  void OnBreakpoint(double t, const double* x) override;
  bool InputsContinuousInTime() const override { return true; }  // piecewise-linear Profiles

  // Sensitivities (issue 7): the same Eval, roots and reset maps on AD scalars.
  void RhsAD(double t, const SensAD* x, SensAD* xdot) override { Eval<SensAD>(t, x, xdot); }
  void RootsAD(double, const SensAD* x, SensAD* g) override { wedge_.RootsT<SensAD>(x, g); }
  void OnRootsAD(double t, SensAD* x, const int* dirs) override {
    wedge_.OnRootsT<SensAD>(t, x, dirs, &events_);
  }
  std::vector<SensAD> BreakpointsAD() const override;
  std::vector<SensAD> InitialStateAD() const override;
  // Signals() on any scalar (same code path: with T = double exactly Signals()), into
  // *values with *xdot as scratch: a caller that asks for many rows (the gradient's sample
  // rows, on SensAD 272 bytes a scalar) keeps both buffers' capacity.
  template <typename T>
  void SignalsT(double t, const T* x, std::vector<T>* values, std::vector<T>* xdot) const;

  // Model (core/sim/model.h); ode(), sensitivity_system() and Signals() from SensitivityModel.
  std::vector<double> InitialState() override;
  std::vector<double> Breakpoints() const override;
  std::vector<std::string> SignalNames() const override;
  // Totals at the end of a run (energies, impact loss) for metrics.json.
  std::vector<Metric> FinalMetrics(const double* x) const override;
  // The final metrics that are one state each (energies, work, θ_wb).
  std::vector<std::pair<std::string, int>> FinalStateMetrics() const override;
  const std::vector<ModelEvent>& events() const override { return events_; }
  std::vector<std::string> DefaultGradientMetrics() const override;

  static constexpr int kTheta = 0;
  static constexpr int kEnergy = 2;
  static constexpr int kClutchWork = kEnergy + kWedgeEnergyCount;
  static constexpr int kStates = kClutchWork + 1;

 private:
  // One evaluation: the wedge's signals, the clutch torque and the plate slip.
  template <typename T>
  struct Point {
    DualWedgeSignals<T> s;
    T T_c;
    T slip;
  };
  template <typename T>
  Point<T> EvalImpl(double t, const T* x, T* xdot) const;
  // The signal row, each signal with its name (core/sim/signal_row.h).
  template <typename T>
  void SignalRowT(double t, const T* x, SignalRow<T>* row, T* xdot) const;  // xdot: scratch

  const BenchConfig& config_;
  WedgeUnit wedge_;
  std::vector<ModelEvent> events_;
  double theta0_ = 0, theta_dot0_ = 0;
};

}  // namespace wedgeshift
