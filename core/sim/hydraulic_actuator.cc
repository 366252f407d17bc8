#include "core/sim/hydraulic_actuator.h"

#include "core/common/field.h"

namespace wedgeshift {

WEDGESHIFT_CLUTCH_ACTUATOR_FORWARDS(HydraulicActuator)

HydraulicActuator::HydraulicActuator(const HydraulicActuatorSlot& slot) : slot_(slot) {
  unit_.name = slot.clutch;
  unit_.p = &slot.hardware;
  unit_.pressure = &slot.pressure;
}

void HydraulicActuator::StateScales(double* s) const {
  s[unit_.state] = 1e5;       // Pa
  s[unit_.state + 1] = 1e-3;  // m
}

void HydraulicActuator::InitialState(double* x) {
  x[unit_.state] = slot_.p0;
  x[unit_.state + 1] = slot_.s0;
  unit_.ResetMode(x);
}

void HydraulicActuator::InitialStateAD(SensAD* x) const {
  x[unit_.state] = Par<SensAD>(slot_.p0);
  x[unit_.state + 1] = Par<SensAD>(slot_.s0);
}

void HydraulicActuator::AppendBreakpoints(std::vector<double>* b) const {
  b->insert(b->end(), slot_.pressure.breakpoints().begin(), slot_.pressure.breakpoints().end());
}

void HydraulicActuator::AppendBreakpointsAD(std::vector<SensAD>* b) const {
  for (const double& tk : slot_.pressure.time) b->push_back(Par<SensAD>(tk));
}

template <typename T>
T HydraulicActuator::CommandT(const ActuatorCommandContext<T>& c, const T*, T*) const {
  if (c.role == 0) return T(ProfileAt<T>(slot_.pressure, c.t)) + c.zero;
  return T(c.role > 0 ? ProfileAtTime<T>(c.phase->oncoming_pressure, c.tau)
                      : ProfileAtTime<T>(c.phase->offgoing_pressure, c.tau)) + c.zero;
}

template <typename T>
void HydraulicActuator::AddSignalsT(SignalRow<T>* row, const T* x,
                                    const ActuatorPoint<T>& pt) const {
  const auto c = [](double v) { return T(v); };
  SignalRow<T>& r = *row;
  const std::string& n = unit_.name;
  r.Add(n, "_pressure_cmd_bar", T(pt.command / kBar));
  r.Add(n, "_pressure_bar", T(x[unit_.state] / kBar));
  r.Add(n, "_stroke_m", x[unit_.state + 1]);
  r.Add(n, "_F_n_N", pt.F_n);
  r.Add(n, "_clutch_torque_Nm", pt.T_c);
  r.Add(n, "_friction_work_J", x[pt.work]);
  r.Add(n, "_held", c(pt.held ? 1.0 : 0.0));
}

void HydraulicActuator::AppendFinalMetrics(const double* x, int work,
                                           std::vector<Metric>* m) const {
  m->push_back({"clutch." + unit_.name + ".friction_work_J", x[work]});
}

void HydraulicActuator::AppendFinalStateMetrics(
    int work, std::vector<std::pair<std::string, int>>* m) const {
  m->push_back({"clutch." + unit_.name + ".friction_work_J", work});
}

}  // namespace wedgeshift
