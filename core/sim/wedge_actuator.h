#pragma once
// The dual-wedge actuator on a powertrain clutch (paper §2–4): a WedgeUnit (the block's state,
// mode and energy bookkeeping, core/sim/wedge_unit.h) plus its command: the slot's current
// profile, or in a shift the phase's current (Slope A sign times the slope in use) or desired
// F_n through position tracking (a PI with rate feedback and a smooth current limit, whose
// integral ξ is this actuator's controller state).
#include <string>
#include <utility>
#include <vector>

#include "core/sim/clutch_actuator.h"
#include "core/sim/scenario.h"
#include "core/sim/unit_roots.h"
#include "core/sim/wedge_unit.h"

namespace wedgeshift {

class WedgeActuator final : public ClutchActuator {
 public:
  // where: the slot's key for errors (e.g. "powertrain.wedge_actuators[0]").
  WedgeActuator(const WedgeActuatorSlot& slot, const std::string& where);

  const std::string& clutch_name() const override { return slot_.clutch; }
  const ClutchParams& clutch_params() const override { return slot_.hardware.clutch; }
  int num_states() const override { return 2; }                 // θ_wb, θ̇_wb
  int num_controller_states() const override { return 1; }      // ξ = ∫ e dt (tracking)
  int num_energy_states() const override { return kWedgeEnergyCount; }
  void Place(const ActuatorStates& at) override;
  void StateScales(double* scale) const override;
  void InitialState(double* x) override;
  void InitialStateAD(SensAD* x) const override;
  void AppendBreakpoints(std::vector<double>* b) const override;
  void AppendBreakpointsAD(std::vector<SensAD>* b) const override;
  // The unit's mode switches, then the block's held-interface root (WedgeUnit::HeldBlockRoot).
  int num_roots() const override { return kDualWedgeRoots + 1; }
  void OnClutchHeld(bool held, const double* x, double I_cmd) override;
  void OnRestart(const ActuatorCommandContext<double>& c, const double* x) override;
  void AppendFinalMetrics(const double* x, int work, std::vector<Metric>* m) const override;
  void AppendFinalStateMetrics(int work,
                               std::vector<std::pair<std::string, int>>* m) const override;
  int commanded_slope() const override { return W_cmd_; }
  std::shared_ptr<const ActuatorRunState> SaveRunState() const override;
  void RestoreRunState(const ActuatorRunState& state) override;

  WEDGESHIFT_CLUTCH_ACTUATOR_OVERRIDES

 private:
  template <typename T>
  T CommandT(const ActuatorCommandContext<T>& c, const T* x, T* xi_dot) const;
  template <typename T>
  T DynamicsT(const T* x, const T& I_cmd, const T& slip, const T* lambda, T* xdot) const;
  template <typename T>
  void AddSignalsT(SignalRow<T>* row, const T* x, const ActuatorPoint<T>& pt) const;
  template <typename T>
  void RootsT(const T* x, const T& I_cmd, T* g) const {
    UnitRoots(unit_, x, g);
    g[kDualWedgeRoots] = unit_.HeldBlockRoot<T>(x, I_cmd, held_);
  }
  template <typename T>
  bool OnRootsT(double t, T* x, const T& I_cmd, const int* dirs, std::vector<ModelEvent>* log) {
    bool changed = unit_.OnRootsT<T>(t, x, dirs, log);
    if (held_ && dirs[kDualWedgeRoots] < 0)
      changed |= unit_.OnHeldBlockRoot<T>(t, x, ValueOf(I_cmd), log);
    return changed;
  }
  template <typename T>
  bool OnShiftCommandT(const ActuatorCommandContext<T>& c, T* x, double slip);
  // What SaveRunState keeps: every field below that a run changes.
  struct RunState {
    DualWedgeMode mode;
    double switch_loss = 0.0;
    int W_cmd = 1;
    bool held = false;
  };
  const WedgeActuatorSlot& slot_;
  WedgeUnit unit_;
  int xi_ = 0;      // state index of the tracking integral
  int W_cmd_ = 1;   // slope sign its shift commands use
  bool held_ = false;  // its clutch is stuck (the model's stick/slip, OnClutchHeld)
};

}  // namespace wedgeshift
