#pragma once
// The hydraulic piston on a powertrain clutch (the paper's baseline, Figs 11–13 (3.x)): a
// HydraulicUnit (pressure, stroke, fill mode; core/sim/hydraulic_unit.h) commanded by the
// slot's pressure profile, or in a shift by the phase's on-coming/off-going pressure.
#include <string>
#include <utility>
#include <vector>

#include "core/sim/clutch_actuator.h"
#include "core/sim/hydraulic_unit.h"
#include "core/sim/scenario.h"
#include "core/sim/unit_roots.h"

namespace wedgeshift {

class HydraulicActuator final : public ClutchActuator {
 public:
  explicit HydraulicActuator(const HydraulicActuatorSlot& slot);

  const std::string& clutch_name() const override { return slot_.clutch; }
  const ClutchParams& clutch_params() const override { return slot_.hardware.clutch; }
  int num_states() const override { return 2; }  // p, s
  void Place(const ActuatorStates& at) override { unit_.state = at.state; }
  void StateScales(double* scale) const override;
  void InitialState(double* x) override;
  void InitialStateAD(SensAD* x) const override;
  void AppendBreakpoints(std::vector<double>* b) const override;
  void AppendBreakpointsAD(std::vector<SensAD>* b) const override;
  int num_roots() const override { return kHydraulicRoots; }
  // Its run state is the piston's mode (fill, filled, at the stop).
  std::shared_ptr<const ActuatorRunState> SaveRunState() const override {
    return std::make_shared<ActuatorRunStateOf<HydraulicMode>>(unit_.mode);
  }
  void RestoreRunState(const ActuatorRunState& state) override {
    unit_.mode = ActuatorRunStateOf<HydraulicMode>::From(state, slot_.clutch);
  }
  void AppendFinalMetrics(const double* x, int work, std::vector<Metric>* m) const override;
  void AppendFinalStateMetrics(int work,
                               std::vector<std::pair<std::string, int>>* m) const override;

  WEDGESHIFT_CLUTCH_ACTUATOR_OVERRIDES

 private:
  template <typename T>
  T CommandT(const ActuatorCommandContext<T>& c, const T* x, T* u_dot) const;
  // The piston's F_n does not depend on the clutch's slip or on its reaction while held.
  template <typename T>
  T DynamicsT(const T* x, const T& p_cmd, const T&, const T*, T* xdot) const {
    return unit_.Eval(x, p_cmd, xdot);
  }
  template <typename T>
  void AddSignalsT(SignalRow<T>* row, const T* x, const ActuatorPoint<T>& pt) const;
  template <typename T>
  void RootsT(const T* x, const T& /*p_cmd*/, T* g) const { UnitRoots(unit_, x, g); }
  template <typename T>
  bool OnRootsT(double t, T* x, const T& /*p_cmd*/, const int* dirs,
                std::vector<ModelEvent>* log) {
    return unit_.OnRootsT<T>(t, x, dirs, log);
  }
  // Nothing to set at the command: the piston follows the phase's pressure from then on.
  template <typename T>
  bool OnShiftCommandT(const ActuatorCommandContext<T>&, T*, double) { return false; }

  const HydraulicActuatorSlot& slot_;
  HydraulicUnit unit_;
};

}  // namespace wedgeshift
