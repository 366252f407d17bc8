#include "core/sim/bench_model.h"

#include <cmath>

#include "core/clutch/friction.h"
#include "core/common/autodiff.h"
#include "core/common/parameter_seed.h"
#include "core/common/profile.h"

namespace wedgeshift {

BenchModel::BenchModel(const BenchConfig& config) : config_(config) {
  wedge_.name = "bench";
  wedge_.p = &config_.actuator;
  wedge_.current = &config_.current;
  wedge_.orientation = config_.orientation;
  wedge_.state = kTheta;
  wedge_.energy = kEnergy;
}

template <typename T>
void BenchModel::Eval(double t, const T* x, T* xdot) const {
  EvalImpl<T>(t, x, xdot);
}

template <typename T>
BenchModel::Point<T> BenchModel::EvalImpl(double t, const T* x, T* xdot) const {
  // The plate speed is an input (speed-mode dyno); in the actuator's frame via orientation.
  // Profiles through ProfileAt<T>: with T = AD their knots may be seeded parameters.
  const T slip = ProfileAt<T>(config_.plate_speed, t) + 0.0 * x[kTheta];
  const T omega_plate = static_cast<double>(config_.orientation) * slip;
  const T I_cmd = ProfileAt<T>(config_.current, t) + 0.0 * x[kTheta];
  Point<T> pt{wedge_.Eval(x, I_cmd, omega_plate, xdot), T(), slip};
  // Driveline-side dissipation of the clutch over all N interfaces (eq 20). The bench plate
  // is driven (it never sticks): the slip direction is the sign of the imposed speed.
  pt.T_c = ClutchTorque(config_.actuator.clutch, slip, pt.s.F_n, ValueOf(slip) >= 0.0 ? 1 : -1);
  xdot[kClutchWork] = pt.T_c * slip;
  return pt;
}
template void BenchModel::Eval<double>(double, const double*, double*) const;
template void BenchModel::Eval<AD>(double, const AD*, AD*) const;
template void BenchModel::Eval<SensAD>(double, const SensAD*, SensAD*) const;

std::vector<SensAD> BenchModel::BreakpointsAD() const {
  std::vector<SensAD> b;
  for (const Profile* p : {&config_.current, &config_.plate_speed})
    for (const double& tk : p->time) b.push_back(Par<SensAD>(tk));
  return b;
}

std::vector<SensAD> BenchModel::InitialStateAD() const {
  std::vector<SensAD> x(kStates, SensAD(0.0));
  x[kTheta] = Par<SensAD>(config_.theta_wb0);
  x[kTheta + 1] = Par<SensAD>(config_.theta_wb_dot0);
  return x;
}

void BenchModel::StateScales(double* scale) const {
  scale[kTheta] = 1.0;        // rad
  scale[kTheta + 1] = 10.0;   // rad/s
  for (int i = kEnergy; i < kStates; ++i) scale[i] = 100.0;  // J
}

void BenchModel::Roots(double, const double* x, double* g) { wedge_.Roots(x, g); }

bool BenchModel::OnRoots(double t, double* x, const int* dirs) {
  return wedge_.OnRoots(t, x, dirs, &events_);
}

void BenchModel::OnBreakpoint(double t, const double* x) {
  if (x[kTheta] == 0.0 && x[kTheta + 1] == 0.0) wedge_.ResetMode(x, config_.current(t + kJustAfter));
}

std::vector<double> BenchModel::InitialState() {
  std::vector<double> x(kStates, 0.0);
  x[kTheta] = config_.theta_wb0;
  x[kTheta + 1] = config_.theta_wb_dot0;
  wedge_.ResetMode(x.data(), config_.current(kJustAfter));
  wedge_.switch_loss = 0.0;
  events_.clear();
  theta0_ = x[kTheta];
  theta_dot0_ = x[kTheta + 1];
  return x;
}

std::vector<double> BenchModel::Breakpoints() const {
  std::vector<double> b = config_.current.breakpoints();
  const auto& p = config_.plate_speed.breakpoints();
  b.insert(b.end(), p.begin(), p.end());
  return b;
}

std::vector<std::string> BenchModel::SignalNames() const {
  // From the same code that writes the values (SignalRowT), at an all-zero state.
  std::vector<double> x(kStates, 0.0), values;
  std::vector<std::string> names;
  SignalRow<double> row(&values, &names);
  std::vector<double> xdot(kStates);
  SignalRowT<double>(0.0, x.data(), &row, xdot.data());
  return names;
}

template <typename T>
void BenchModel::SignalsT(double t, const T* x, std::vector<T>* values,
                          std::vector<T>* xdot) const {
  values->clear();
  values->reserve(20);
  xdot->resize(kStates);
  SignalRow<T> row(values);
  SignalRowT<T>(t, x, &row, xdot->data());
}

template <typename T>
void BenchModel::SignalRowT(double t, const T* x, SignalRow<T>* row, T* xdot) const {
  // The signals come from the RHS itself, so plotted and integrated physics cannot disagree.
  const Point<T> pt = EvalImpl<T>(t, x, xdot);
  const DualWedgeSignals<T>& s = pt.s;
  SignalRow<T>& r = *row;
  r.Add("time_s", T(t));
  r.Add("current_cmd_A", ProfileAt<T>(config_.current, t));
  r.Add("current_A", s.I_m);
  r.Add("theta_m_rad", Par<T>(config_.actuator.n) * x[kTheta]);
  r.Add("theta_wb_rad", x[kTheta]);
  r.Add("theta_wb_dot_rad_s", x[kTheta + 1]);
  r.Add("S_wb_m", s.S_wb);
  r.Add("S_wb_dot_m_s", s.S_wb_dot);
  r.Add("S_cp_m", s.S_cp);
  r.Add("F_n_N", s.F_n);
  r.Add("T_fw_Nm", s.T_fw);
  r.Add("clutch_torque_Nm", pt.T_c);
  r.Add("plate_speed_rpm", pt.slip / kRpm);
  r.Add("P_elec_W", s.P_elec);
  r.Add("slope_sign", T(static_cast<double>(wedge_.mode.W)));
  r.Add("electrical_energy_J", x[kEnergy + kEnergyElectrical]);
  r.Add("motor_work_J", x[kEnergy + kEnergyMotor]);
  r.Add("clutch_friction_work_J", x[kClutchWork]);
}

template void BenchModel::SignalsT<double>(double, const double*, std::vector<double>*,
                                           std::vector<double>*) const;
template void BenchModel::SignalsT<SensAD>(double, const SensAD*, std::vector<SensAD>*,
                                           std::vector<SensAD>*) const;

std::vector<Metric> BenchModel::FinalMetrics(const double* x) const {
  const DualWedgeParams& p = config_.actuator;
  // Energy balance of the actuator (MODEL.md §2): work in = stored + dissipated.
  const double work_in = x[kEnergy + kEnergyMotor] + x[kEnergy + kEnergyBlockFriction];
  DualWedgeMode m0 = InitialDualWedgeMode(p, theta0_, theta_dot0_);
  const double stored = StoredEnergy(p, wedge_.mode, x[kTheta], x[kTheta + 1]) -
                        StoredEnergy(p, m0, theta0_, theta_dot0_);
  const double dissipated = x[kEnergy + kEnergyDamping] + x[kEnergy + kEnergyWormLoss] +
                            wedge_.switch_loss;
  return {{"actuator.electrical_energy_J", x[kEnergy + kEnergyElectrical]},
          {"actuator.motor_work_J", x[kEnergy + kEnergyMotor]},
          {"actuator.block_friction_work_J", x[kEnergy + kEnergyBlockFriction]},
          {"actuator.damping_loss_J", x[kEnergy + kEnergyDamping]},
          {"actuator.worm_loss_J", x[kEnergy + kEnergyWormLoss]},
          {"actuator.switch_loss_J", wedge_.switch_loss},
          {"actuator.stored_energy_change_J", stored},
          {"actuator.energy_balance_residual_J", work_in - stored - dissipated},
          {"clutch.friction_work_J", x[kClutchWork]},
          {"final.theta_wb_rad", x[kTheta]}};
}

}  // namespace wedgeshift

namespace wedgeshift {

std::vector<std::pair<std::string, int>> BenchModel::FinalStateMetrics() const {
  return {{"actuator.electrical_energy_J", kEnergy + kEnergyElectrical},
          {"actuator.motor_work_J", kEnergy + kEnergyMotor},
          {"actuator.block_friction_work_J", kEnergy + kEnergyBlockFriction},
          {"actuator.damping_loss_J", kEnergy + kEnergyDamping},
          {"actuator.worm_loss_J", kEnergy + kEnergyWormLoss},
          {"clutch.friction_work_J", kClutchWork},
          {"final.theta_wb_rad", kTheta}};
}

std::vector<std::string> BenchModel::DefaultGradientMetrics() const {
  return {"final.F_n_N", "event.contact.time_s", "max.F_n_N", "actuator.electrical_energy_J",
          "clutch.friction_work_J", "events.count"};
}

}  // namespace wedgeshift
