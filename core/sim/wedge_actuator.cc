#include "core/sim/wedge_actuator.h"

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "core/common/field.h"

namespace wedgeshift {
namespace {

// Position tracking: the current saturates smoothly above this fraction of its limit, and the
// integral's anti-windup time constant (s).
constexpr double kSaturationKnee = 0.9;
constexpr double kAntiWindupTime = 0.02;

}  // namespace

WEDGESHIFT_CLUTCH_ACTUATOR_FORWARDS(WedgeActuator)

WedgeActuator::WedgeActuator(const WedgeActuatorSlot& slot, const std::string& where)
    : slot_(slot) {
  if (slot.orientation == 0)
    throw InputError(where + ".orientation: must be +1 or -1, got 0");
  unit_.name = slot.clutch;
  unit_.p = &slot.hardware;
  unit_.current = &slot.current;
  unit_.orientation = slot.orientation;
}

void WedgeActuator::Place(const ActuatorStates& at) {
  unit_.state = at.state;
  xi_ = at.controller;
  unit_.energy = at.energy;
}

void WedgeActuator::StateScales(double* s) const {
  s[unit_.state] = 0.1;
  s[unit_.state + 1] = 1.0;
  s[xi_] = 1.0;
  for (int e = 0; e < kWedgeEnergyCount; ++e) s[unit_.energy + e] = 100.0;
}

void WedgeActuator::InitialState(double* x) {
  x[unit_.state] = slot_.theta_wb0;
  x[unit_.state + 1] = slot_.theta_wb_dot0;
  unit_.ResetMode(x, slot_.current(kJustAfter));
  unit_.switch_loss = 0.0;
  W_cmd_ = 1;
  held_ = false;
}

std::shared_ptr<const ActuatorRunState> WedgeActuator::SaveRunState() const {
  return std::make_shared<ActuatorRunStateOf<RunState>>(
      RunState{unit_.mode, unit_.switch_loss, W_cmd_, held_});
}

void WedgeActuator::RestoreRunState(const ActuatorRunState& state) {
  const RunState& s = ActuatorRunStateOf<RunState>::From(state, slot_.clutch);
  unit_.mode = s.mode;
  unit_.switch_loss = s.switch_loss;
  W_cmd_ = s.W_cmd;
  held_ = s.held;
}

void WedgeActuator::InitialStateAD(SensAD* x) const {
  x[unit_.state] = Par<SensAD>(slot_.theta_wb0);
  x[unit_.state + 1] = Par<SensAD>(slot_.theta_wb_dot0);
}

void WedgeActuator::AppendBreakpoints(std::vector<double>* b) const {
  b->insert(b->end(), slot_.current.breakpoints().begin(), slot_.current.breakpoints().end());
}

void WedgeActuator::AppendBreakpointsAD(std::vector<SensAD>* b) const {
  for (const double& tk : slot_.current.time) b->push_back(Par<SensAD>(tk));
}

template <typename T>
T WedgeActuator::CommandT(const ActuatorCommandContext<T>& c, const T* x, T* xi_dot) const {
  using std::exp;
  *xi_dot = c.zero;
  if (c.role == 0) return T(ProfileAt<T>(slot_.current, c.t)) + c.zero;
  const ShiftCalibration& shift = *c.shift;
  const ShiftPhase& ph = *c.phase;
  const ParScalar<T>& tau = c.tau;
  const double W = W_cmd_;
  const DualWedgeParams& p = slot_.hardware;
  // The calibration's limit, never above the hardware's (DualWedgeDynamics clamps at I_max);
  // a parameter either way (issue 7: d/d current_limit_A, d/d I_max_A where it binds).
  const bool own = shift.current_limit > 0 && !(p.I_max < shift.current_limit);
  const ParScalar<T> I_lim = own ? Par<T>(shift.current_limit) : Par<T>(p.I_max);
  if (c.current_control) {
    const T I = T(c.role > 0 ? ProfileAtTime<T>(ph.oncoming_current, tau)
                             : ProfileAtTime<T>(ph.offgoing_current, tau)) + c.zero;
    const T WI = W * I;
    if (ValueOf(WI) > ValueOf(I_lim)) return T(c.zero) + I_lim;
    if (ValueOf(WI) < -ValueOf(I_lim)) return T(c.zero) - I_lim;
    return WI;
  }
  // Position tracking: desired F_n -> desired θ_m by the inverse of eq 18 without its dynamic
  // terms (S_cp = F_n / k_wp) and eq 9 on slope W; then PI with rate feedback, saturated.
  const auto F_d = c.role > 0 ? ProfileAtTime<T>(ph.oncoming_force, tau)
                              : ProfileAtTime<T>(ph.offgoing_force, tau);
  const auto n = Par<T>(p.n);
  const ParScalar<T> theta_m_d =  // a value, not auto: the expression holds temporaries
      n * W * (Par<T>(p.S_wb0) + F_d / Par<T>(p.k_wp)) / WedgeLeverT<T>(p);
  const T e = theta_m_d - n * x[unit_.state];
  const TrackingGains& g = shift.tracking;
  const auto Kp = Par<T>(g.Kp), Ki = Par<T>(g.Ki), Kd = Par<T>(g.Kd);
  const T I_raw = Kp * e + Ki * x[xi_] - Kd * n * x[unit_.state + 1];
  // Saturation that is smooth (C¹): linear up to 90 % of the limit, then an exponential knee
  // towards it. A hard clamp would put a kink in the RHS that Newton iterations straddle at
  // every step while the current rides the limit (seen: 30 000 convergence failures in one
  // saturated run); with the knee the Jacobian stays valid.
  const ParScalar<T> a = kSaturationKnee * I_lim;
  const ParScalar<T> span = I_lim - a;
  T I = I_raw;
  const double Iv = ValueOf(I_raw);
  if (Iv > ValueOf(a)) {
    const T over = (I_raw - a) / span;
    I = I_lim - span * exp(-over);
  } else if (Iv < -ValueOf(a)) {
    const T over = (-I_raw - a) / span;
    I = -(I_lim - span * exp(-over));
  }
  // Back-calculation anti-windup: the integral bleeds off what the saturation cut, with time
  // constant kAntiWindupTime, so it does not wind up while the limit holds.
  *xi_dot = e + (I - I_raw) / (g.Ki > 0 ? Ki * kAntiWindupTime : KnownGradient<T>(1.0, {}));
  return I;
}

template <typename T>
T WedgeActuator::DynamicsT(const T* x, const T& I_cmd, const T& slip, const T* lambda,
                           T* xdot) const {
  // Held (λ given): the block's interface with the stuck plate is the hybrid of MODEL.md §3,
  // stuck or sliding by the unit's mode; it does not need λ itself (the plate is at rest).
  const T omega_plate = double(unit_.orientation) * slip;
  return unit_.Eval(x, I_cmd, omega_plate, xdot, lambda != nullptr).F_n;
}

template <typename T>
void WedgeActuator::AddSignalsT(SignalRow<T>* row, const T* x, const ActuatorPoint<T>& pt) const {
  // The block's signals from the same dynamics the RHS ran (held: with the reaction's share).
  const T omega_plate = double(unit_.orientation) * pt.slip;
  const DualWedgeSignals<T> s = DualWedgeDynamics(*unit_.p, unit_.mode, x[unit_.state],
                                                  x[unit_.state + 1], pt.command, omega_plate,
                                                  pt.held);
  const auto c = [](double v) { return T(v); };
  SignalRow<T>& r = *row;
  const std::string& n = unit_.name;
  r.Add(n, "_current_cmd_A", pt.command);
  r.Add(n, "_current_A", s.I_m);
  r.Add(n, "_theta_m_rad", T(Par<T>(unit_.p->n) * x[unit_.state]));
  r.Add(n, "_theta_wb_rad", x[unit_.state]);
  r.Add(n, "_theta_wb_dot_rad_s", x[unit_.state + 1]);
  r.Add(n, "_S_wb_m", s.S_wb);
  r.Add(n, "_S_wb_dot_m_s", s.S_wb_dot);
  r.Add(n, "_F_n_N", s.F_n);
  r.Add(n, "_clutch_torque_Nm", pt.T_c);
  r.Add(n, "_P_elec_W", s.P_elec);
  r.Add(n, "_T_fw_Nm", s.T_fw);
  r.Add(n, "_P_interface_loss_W", s.P_interface_loss);
  r.Add(n, "_electrical_energy_J", x[unit_.energy + kEnergyElectrical]);
  r.Add(n, "_friction_work_J", x[pt.work]);
  r.Add(n, "_held", c(pt.held ? 1.0 : 0.0));
  r.Add(n, "_slope_sign", c(static_cast<double>(unit_.mode.W)));
}

template <typename T>
bool WedgeActuator::OnShiftCommandT(const ActuatorCommandContext<T>& c, T* x, double slip) {
  // The slope rule of paper §4.1: W = sign of the on-coming slip in the actuator's frame at
  // the command; the off-going actuator keeps the slope it works.
  const T I_before = T(ProfileAt<T>(slot_.current, c.t)) + c.zero;
  if (c.role > 0) {
    int W = unit_.orientation * slip >= 0 ? +1 : -1;
    if (c.shift->wrong_slope) W = -W;
    W_cmd_ = W;
  } else if (c.role < 0) {
    W_cmd_ = unit_.mode.W;
  }
  if (c.role == 0 || c.shift->control != "position" || !(c.shift->tracking.Ki > 0)) return false;
  // Position tracking starts bumpless: x_ξ⁺ = (I_before − I_0(x⁻)) / K_i with I_0 the first
  // command at phase time 0 (zero whatever the event time, so the reset has no explicit time
  // dependence).
  x[xi_] = c.zero;
  T xi_dot;
  const T I0 = CommandT<T>(c, x, &xi_dot);
  x[xi_] = (I_before - I0) / Par<T>(c.shift->tracking.Ki);
  return true;
}

void WedgeActuator::OnRestart(const ActuatorCommandContext<double>& c, const double* x) {
  // c is the command's context just after the restart. On a held clutch a stuck block that
  // the command's step pushes beyond its static capacity breaks away now (WedgeUnit::
  // OnRestartHeld). A wedge resting exactly on the neutral starts on the slope its command is
  // about to drive (WedgeUnit::ResetMode).
  const bool neutral = x[unit_.state] == 0.0 && x[unit_.state + 1] == 0.0;
  if (!held_ && !neutral) return;
  double xi_dot;
  const double I_cmd = CommandT<double>(c, x, &xi_dot);  // depends on c and x, not the mode
  if (held_) unit_.OnRestartHeld(x, I_cmd);
  if (neutral) unit_.ResetMode(x, I_cmd);
}

void WedgeActuator::OnClutchHeld(bool held, const double* x, double I_cmd) {
  held_ = held;
  if (held) unit_.OnClutchHeld(x, I_cmd);
}

void WedgeActuator::AppendFinalMetrics(const double* x, int work, std::vector<Metric>* m) const {
  const std::string k = "clutch." + unit_.name + ".";
  m->push_back({k + "friction_work_J", x[work]});
  m->push_back({k + "electrical_energy_J", x[unit_.energy + kEnergyElectrical]});
  m->push_back({k + "motor_work_J", x[unit_.energy + kEnergyMotor]});
  m->push_back({k + "switch_loss_J", unit_.switch_loss});
}

void WedgeActuator::AppendFinalStateMetrics(int work,
                                            std::vector<std::pair<std::string, int>>* m) const {
  const std::string k = "clutch." + unit_.name + ".";
  m->push_back({k + "friction_work_J", work});
  m->push_back({k + "electrical_energy_J", unit_.energy + kEnergyElectrical});
  m->push_back({k + "motor_work_J", unit_.energy + kEnergyMotor});
}

}  // namespace wedgeshift
