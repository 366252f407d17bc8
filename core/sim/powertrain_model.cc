#include "core/sim/powertrain_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <type_traits>

#include <Eigen/LU>

#include "core/clutch/friction.h"
#include "core/common/autodiff.h"
#include "core/common/error.h"
#include "core/powertrain/engine.h"
#include "core/powertrain/torque_converter.h"
#include "core/powertrain/vehicle.h"

namespace wedgeshift {
namespace {

// Σ_j row(j) q_j for a double row and scalar-T coordinates (AutoDiff-friendly).
template <typename T>
T Dot(const Eigen::MatrixXd& m, int row, const T* q, int d) {
  T s = m(row, 0) * q[0];
  for (int j = 1; j < d; ++j) s = s + m(row, j) * q[j];
  return s;
}
template <typename T>
T Dot(const Eigen::RowVectorXd& r, const T* q, int d) {
  T s = r(0) * q[0];
  for (int j = 1; j < d; ++j) s = s + r(j) * q[j];
  return s;
}

// Torque-phase end: the off-going torque has fallen to this (N·m).
constexpr double kTorqueZero = 1.0;
// Position tracking: the current saturates smoothly above this fraction of its limit, and the
// integral's anti-windup time constant (s).
constexpr double kSaturationKnee = 0.9;
constexpr double kAntiWindupTime = 0.02;

}  // namespace

namespace {
GearboxKinematics BuildKinematics(const PowertrainConfig& c) {
  try {
    return GearboxKinematics::Build(c.gearbox, c.locked);
  } catch (const InputError& e) {
    throw InputError(std::string("powertrain.locked: ") + e.what());
  }
}
}  // namespace

PowertrainModel::PowertrainModel(const PowertrainConfig& config)
    : c_(config), kin_(BuildKinematics(config)) {
  const std::string where = "powertrain";
  d_ = kin_.dof();
  r_in_ = kin_.input_row();
  r_out_ = kin_.output_row();
  S_ = kin_.clutch_slip_map();
  // Reduced inertia (MODEL.md §4–5): members, turbine + input shaft J_t, output side J_out.
  Eigen::MatrixXd M = kin_.member_inertia();
  M += c_.converter.J_t * r_in_.transpose() * r_in_;
  M += c_.J_out * r_out_.transpose() * r_out_;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (lu.rank() < d_)
    throw InputError(where + ".locked: the gearbox's free motion has no inertia with J_t_kgm2 and "
                             "J_out_kgm2 as given (give members an inertia, J_kgm2)");
  Minv_ = lu.inverse();

  std::set<int> locked;
  for (const auto& name : c_.locked) locked.insert(ClutchIndex(c_.gearbox, name));
  std::map<int, std::string> actuated;  // clutch -> the slot that claimed it
  auto claim = [&](const std::string& clutch, const std::string& key) {
    int k;
    try {
      k = ClutchIndex(c_.gearbox, clutch);
    } catch (const InputError& e) {
      throw InputError(where + "." + key + ".clutch: " + e.what());
    }
    if (locked.count(k))
      throw InputError(where + "." + key + ".clutch: '" + clutch +
                       "' is in powertrain.locked (held rigidly); an actuated clutch sticks and "
                       "slips through its actuator's force: list it in powertrain.held instead");
    if (actuated.count(k))
      throw InputError(where + "." + key + ".clutch: '" + clutch + "' already has an actuator (" +
                       actuated[k] + "); one actuator per clutch");
    actuated[k] = key;
    return k;
  };

  iq_ = 1;
  itwist_ = iq_ + d_;
  iv_ = itwist_ + 1;
  int next = iv_ + 1;
  for (std::size_t i = 0; i < c_.wedge_actuators.size(); ++i) {
    const auto& slot = c_.wedge_actuators[i];
    const std::string key = "wedge_actuators[" + std::to_string(i) + "]";
    if (slot.orientation == 0)
      throw InputError(where + "." + key + ".orientation: must be +1 or -1, got 0");
    Actuated a;
    a.clutch = claim(slot.clutch, key);
    a.wedge = true;
    a.unit = static_cast<int>(wedges_.size());
    WedgeUnit u;
    u.name = slot.clutch;
    u.p = &slot.hardware;
    u.current = &slot.current;
    u.orientation = slot.orientation;
    u.creep = CreepLimitOf(slot.hardware.clutch);
    u.state = next;
    next += 2;
    wedges_.push_back(u);
    wedge_act_.push_back(static_cast<int>(act_.size()));
    act_.push_back(a);
  }
  for (std::size_t i = 0; i < c_.hydraulic_actuators.size(); ++i) {
    const auto& slot = c_.hydraulic_actuators[i];
    Actuated a;
    a.clutch = claim(slot.clutch, "hydraulic_actuators[" + std::to_string(i) + "]");
    a.wedge = false;
    a.unit = static_cast<int>(pistons_.size());
    HydraulicUnit u;
    u.name = slot.clutch;
    u.p = &slot.hardware;
    u.pressure = &slot.pressure;
    u.state = next;
    next += 2;
    pistons_.push_back(u);
    piston_act_.push_back(static_cast<int>(act_.size()));
    act_.push_back(a);
  }
  for (std::size_t i = 0; i < wedges_.size(); ++i) xi_.push_back(next++);
  first_energy_ = next;
  for (auto& u : wedges_) {
    u.energy = next;
    next += kWedgeEnergyCount;
  }
  for (auto& a : act_) a.work = next++;
  n_ = next;
  if (n_ > kMaxStates)
    throw InputError(where + ": " + std::to_string(n_) + " states exceed the model's capacity " +
                     std::to_string(kMaxStates) + " (too many actuators)");
  for (auto& a : act_) {
    const Eigen::RowVectorXd s = S_.row(a.clutch);
    a.a = (s * Minv_ * s.transpose())(0, 0);
  }

  auto actuated_index = [&](const std::string& clutch, const std::string& key) {
    int k;
    try {
      k = ClutchIndex(c_.gearbox, clutch);
    } catch (const InputError& e) {
      throw InputError(where + "." + key + ": " + e.what());
    }
    for (std::size_t i = 0; i < act_.size(); ++i)
      if (act_[i].clutch == k) return static_cast<int>(i);
    throw InputError(where + "." + key + ": clutch '" + clutch +
                     "' has no actuator (wedge_actuators or hydraulic_actuators)");
  };
  for (const auto& h : c_.held) actuated_index(h, "held");

  if (c_.shift.active()) {
    const ShiftCalibration& sc = c_.shift;
    const auto gear = [&](const std::string& name, const char* key) -> const GearSpec& {
      try {
        return FindGear(c_.gearbox, name);
      } catch (const InputError& e) {
        throw InputError(where + ".shift." + key + ": " + e.what());
      }
    };
    const GearSpec& from = gear(sc.from_gear, "from_gear");
    const GearSpec& to = gear(sc.to_gear, "to_gear");
    std::vector<std::string> on, off;
    for (const auto& k : to.locked)
      if (std::find(from.locked.begin(), from.locked.end(), k) == from.locked.end()) on.push_back(k);
    for (const auto& k : from.locked)
      if (std::find(to.locked.begin(), to.locked.end(), k) == to.locked.end()) off.push_back(k);
    if (on.size() != 1 || off.size() != 1)
      throw InputError(where + ".shift: " + sc.from_gear + " -> " + sc.to_gear +
                       " is not a clutch-to-clutch shift (it changes " +
                       std::to_string(on.size()) + " on-coming and " + std::to_string(off.size()) +
                       " off-going clutches; one of each is allowed)");
    for (const auto& k : from.locked)
      if (k != off[0] && !locked.count(ClutchIndex(c_.gearbox, k)))
        throw InputError(where + ".locked: the shift " + sc.from_gear + " -> " + sc.to_gear +
                         " keeps '" + k + "' engaged: list it in powertrain.locked");
    on_ = actuated_index(on[0], "shift.to_gear (its on-coming clutch)");
    off_ = actuated_index(off[0], "shift.from_gear (its off-going clutch)");
    seq_ = ShiftSequencer(&c_.shift);
  }
  W_cmd_.assign(wedges_.size(), 1);

  root_act_ = static_cast<int>(wedges_.size()) * kDualWedgeRoots +
              static_cast<int>(pistons_.size()) * kHydraulicRoots;
  root_shift_ = root_act_ + static_cast<int>(act_.size());
  n_roots_ = root_shift_ + (seq_.active() ? kShiftRoots : 0);
}

int PowertrainModel::Role(int actuated) const {
  if (!seq_.active()) return 0;
  if (actuated == on_) return +1;
  if (actuated == off_) return -1;
  return 0;
}

template <typename T>
T PowertrainModel::Capacity(int k, const T& F_n) const {
  using std::max;
  const Actuated& a = act_[k];
  const ClutchParams& cl = a.wedge ? wedges_[a.unit].p->clutch : pistons_[a.unit].p->clutch;
  const T F_pos = ValueOf(F_n) > 0.0 ? F_n : T(0.0 * F_n);
  return Par<T>(cl.mu_s) * static_cast<double>(cl.N) * Par<T>(cl.R_cp) * F_pos;
}

int PowertrainModel::HeldCount() const {
  int n = 0;
  for (const auto& a : act_) n += a.held ? 1 : 0;
  return n;
}

template <typename T>
ParScalar<T> PowertrainModel::PhaseTimeT(double t) const {
  if constexpr (std::is_same_v<T, SensAD>) {
    // The commanding phase started at an event whose time moves with the parameters.
    const int n = static_cast<int>(c_.shift.phases.size());
    const int i = seq_.phase() < n ? seq_.phase() : n - 1;
    static const std::vector<double> kNone;
    const std::vector<double>& d =
        i >= 0 && i < static_cast<int>(start_grad_.size()) ? start_grad_[i] : kNone;
    return t - KnownGradient<T>(seq_.command_phase_start(), d);
  } else {
    return seq_.PhaseTime(t);
  }
}

template <typename T>
T PowertrainModel::WedgeCommand(int i, double t, const T* x, T* xi_dot,
                                const ParScalar<T>* tau_at) const {
  using std::exp;
  const WedgeUnit& u = wedges_[i];
  const int role = Role(wedge_act_[i]);
  *xi_dot = 0.0 * x[kOmegaE];
  if (role == 0 || !seq_.commanded()) return T(ProfileAt<T>(*u.current, t)) + 0.0 * x[kOmegaE];
  const ShiftPhase& ph = seq_.command_phase();
  const ParScalar<T> tau = tau_at ? *tau_at : PhaseTimeT<T>(t);
  const double W = W_cmd_[i];
  // The calibration's limit, never above the hardware's (DualWedgeDynamics clamps at I_max).
  const double I_lim = c_.shift.current_limit > 0 ? std::min(c_.shift.current_limit, u.p->I_max)
                                                  : u.p->I_max;
  if (c_.shift.control == "current") {
    const T I = T(role > 0 ? ProfileAtTime<T>(ph.oncoming_current, tau)
                           : ProfileAtTime<T>(ph.offgoing_current, tau)) + 0.0 * x[kOmegaE];
    const T WI = W * I;
    if (ValueOf(WI) > I_lim) return T(0.0 * x[kOmegaE]) + I_lim;
    if (ValueOf(WI) < -I_lim) return T(0.0 * x[kOmegaE]) - I_lim;
    return WI;
  }
  // Position tracking: desired F_n -> desired θ_m by the inverse of eq 18 without its dynamic
  // terms (S_cp = F_n / k_wp) and eq 9 on slope W; then PI with rate feedback, saturated.
  const DualWedgeParams& p = *u.p;
  const auto F_d = role > 0 ? ProfileAtTime<T>(ph.oncoming_force, tau)
                            : ProfileAtTime<T>(ph.offgoing_force, tau);
  const auto n = Par<T>(p.n);
  const ParScalar<T> theta_m_d =  // a value, not auto: the expression holds temporaries
      n * W * (Par<T>(p.S_wb0) + F_d / Par<T>(p.k_wp)) / WedgeLeverT<T>(p);
  const T e = theta_m_d - n * x[u.state];
  const TrackingGains& g = c_.shift.tracking;
  const auto Kp = Par<T>(g.Kp), Ki = Par<T>(g.Ki), Kd = Par<T>(g.Kd);
  const T I_raw = Kp * e + Ki * x[xi_[i]] - Kd * n * x[u.state + 1];
  // Saturation that is smooth (C¹): linear up to 90 % of the limit, then an exponential knee
  // towards it. A hard clamp would put a kink in the RHS that Newton iterations straddle at
  // every step while the current rides the limit (seen: 30 000 convergence failures in one
  // saturated run); with the knee the Jacobian stays valid.
  const double a = kSaturationKnee * I_lim, span = I_lim - a;
  T I = I_raw;
  const double Iv = ValueOf(I_raw);
  if (Iv > a) {
    const T over = (I_raw - a) / span;
    I = I_lim - span * exp(-over);
  } else if (Iv < -a) {
    const T over = (-I_raw - a) / span;
    I = -(I_lim - span * exp(-over));
  }
  // Back-calculation anti-windup: the integral bleeds off what the saturation cut, with time
  // constant kAntiWindupTime, so it does not wind up while the limit holds.
  *xi_dot = e + (I - I_raw) / (g.Ki > 0 ? Ki * kAntiWindupTime : KnownGradient<T>(1.0, {}));
  return I;
}

template <typename T>
ParScalar<T> PowertrainModel::PistonCommand(int i, double t) const {
  const int role = Role(piston_act_[i]);
  if (role == 0 || !seq_.commanded()) return ProfileAt<T>(*pistons_[i].pressure, t);
  const ShiftPhase& ph = seq_.command_phase();
  const ParScalar<T> tau = PhaseTimeT<T>(t);
  return role > 0 ? ProfileAtTime<T>(ph.oncoming_pressure, tau)
                  : ProfileAtTime<T>(ph.offgoing_pressure, tau);
}

template <typename T>
void PowertrainModel::EvalImpl(double t, const T* x, T* xdot, AuxT<T>* aux,
                               SignalRow<T>* sig) const {
  const T& omega_e = x[kOmegaE];
  const T* q = x + iq_;
  const T& twist = x[itwist_];
  const T& omega_v = x[iv_];
  const T omega_in = Dot(r_in_, q, d_);
  const T omega_out = Dot(r_out_, q, d_);

  // Engine and converter (A.1–A.6): pump on the crankshaft, turbine on the gearbox input.
  const T throttle = T(ProfileAt<T>(c_.throttle, t)) + 0.0 * omega_e;
  const T T_e = EngineTorque(c_.engine, omega_e, throttle);
  const ConverterTorques<T> tc = TorqueConverter(c_.converter, omega_e, omega_in);
  xdot[kOmegaE] = (T_e - tc.T_p) / Par<T>(c_.engine.J_e);

  // Shaft and vehicle (A.29–A.31).
  const T dw = omega_out - omega_v;
  const T T_v = ShaftTorque(c_.vehicle, twist, dw);
  const T T_L = RoadLoadTorque(c_.vehicle, omega_v);
  xdot[itwist_] = dw;
  xdot[iv_] = (T_v - T_L) / Par<T>(c_.vehicle.J_v);

  // Generalized forces on q: turbine in, shaft out, clutch friction (virtual work).
  T Q[2];
  for (int j = 0; j < d_; ++j) Q[j] = r_in_(j) * tc.T_t - r_out_(j) * T_v;

  // Actuators first (their F_n depends on their state only), then the slipping clutches.
  const int na = static_cast<int>(act_.size());
  T slip[kMaxStates], F_n[kMaxStates], T_c[kMaxStates], I_cmd[kMaxStates];
  std::vector<DualWedgeSignals<T>> wsig;
  for (int i = 0; i < static_cast<int>(wedges_.size()); ++i) {
    const WedgeUnit& u = wedges_[i];
    const int k = wedge_act_[i];
    slip[k] = Dot(S_, act_[k].clutch, q, d_);
    I_cmd[k] = WedgeCommand<T>(i, t, x, &xdot[xi_[i]]);
    const T omega_plate = double(u.orientation) * slip[k];
    const DualWedgeSignals<T> s = u.Eval(x, I_cmd[k], omega_plate, xdot);
    F_n[k] = s.F_n;
    if (sig) wsig.push_back(s);
  }
  for (int i = 0; i < static_cast<int>(pistons_.size()); ++i) {
    const int k = piston_act_[i];
    slip[k] = Dot(S_, act_[k].clutch, q, d_);
    I_cmd[k] = T(PistonCommand<T>(i, t)) + 0.0 * omega_e;
    F_n[k] = pistons_[i].Eval(x, I_cmd[k], xdot);
  }
  int held = -1;
  for (int k = 0; k < na; ++k) {
    const Actuated& a = act_[k];
    if (a.held) {
      held = k;
      continue;
    }
    const ClutchParams& cl = a.wedge ? wedges_[a.unit].p->clutch : pistons_[a.unit].p->clutch;
    T_c[k] = ClutchTorque(cl, slip[k], F_n[k]);  // eq 20, all N interfaces
    for (int j = 0; j < d_; ++j) Q[j] = Q[j] - S_(a.clutch, j) * T_c[k];
    xdot[a.work] = T_c[k] * slip[k];
  }
  if (held >= 0) {
    // Stuck clutch: the reaction that keeps its slip constant, λ = s M⁻¹ Q / (s M⁻¹ sᵀ).
    const Actuated& a = act_[held];
    T num = 0.0 * omega_e;
    for (int i = 0; i < d_; ++i)
      for (int j = 0; j < d_; ++j) num = num + (S_(a.clutch, i) * Minv_(i, j)) * Q[j];
    T_c[held] = num / a.a;
    for (int j = 0; j < d_; ++j) Q[j] = Q[j] - S_(a.clutch, j) * T_c[held];
    xdot[a.work] = 0.0 * omega_e;  // no slip, no friction work
    if (a.wedge) {
      // The reaction per interface in the actuator's frame; the wedge interface carries it
      // through the creep form of MODEL.md §3 (λ/N at rest, damped when the block moves).
      const WedgeUnit& u = wedges_[a.unit];
      const T share = (double(u.orientation) / u.p->clutch.N) * T_c[held];
      const T omega_plate = double(u.orientation) * slip[held];
      const DualWedgeSignals<T> s = u.Eval(x, I_cmd[held], omega_plate, xdot, &share);
      if (sig) wsig[a.unit] = s;
    }
  }

  for (int i = 0; i < d_; ++i) {
    T acc = Minv_(i, 0) * Q[0];
    for (int j = 1; j < d_; ++j) acc = acc + Minv_(i, j) * Q[j];
    xdot[iq_ + i] = acc;
  }

  if (aux) {
    aux->T_c.assign(T_c, T_c + na);
    aux->F_n.assign(F_n, F_n + na);
    aux->slip.assign(slip, slip + na);
  }
  if (sig) {
    using std::abs;
    using std::max;
    const VehicleParams& vp = c_.vehicle;
    const auto R_tr = Par<T>(vp.R_tr), i_d = Par<T>(vp.i_d);
    const T a_v = xdot[iv_] * R_tr / i_d;
    // Jerk from the state derivative, not from differencing samples (so it does not depend
    // on sample_rate_Hz): J_v ω̈_v = Ṫ_v − T_L'(ω_v) ω̇_v, Ṫ_v = k_v Δω + c_v Δω̇ (A.29–A.31).
    T omega_out_dot = 0.0 * omega_e;
    for (int j = 0; j < d_; ++j) omega_out_dot = omega_out_dot + r_out_(j) * xdot[iq_ + j];
    const double h = 1e-6 * std::max(1.0, std::abs(ValueOf(omega_v)));
    const T dTL = (RoadLoadTorque(vp, T(omega_v + h)) - RoadLoadTorque(vp, T(omega_v - h))) / (2 * h);
    const T T_v_dot = Par<T>(vp.k_v) * dw + Par<T>(vp.c_v) * (omega_out_dot - xdot[iv_]);
    const T jerk = (T_v_dot - dTL * xdot[iv_]) / Par<T>(vp.J_v) * R_tr / i_d;
    const T v_kmh = omega_v * R_tr / i_d * 3.6;
    const auto c = [](double v) { return T(v); };
    SignalRow<T>& r = *sig;
    r.Add("time_s", c(t));
    r.Add("throttle_pct", T(ProfileAt<T>(c_.throttle, t) / kPercent));
    r.Add("engine_speed_rpm", T(omega_e / kRpm));
    r.Add("input_speed_rpm", T(omega_in / kRpm));
    r.Add("output_speed_rpm", T(omega_out / kRpm));
    r.Add("vehicle_speed_kmh", v_kmh);
    r.Add("engine_torque_Nm", T_e);
    r.Add("pump_torque_Nm", tc.T_p);
    r.Add("turbine_torque_Nm", tc.T_t);
    r.Add("output_torque_Nm", T_v);
    r.Add("vehicle_accel_m_s2", a_v);
    r.Add("vehicle_jerk_m_s3", jerk);
    r.Add("shaft_twist_rad", twist);
    r.Add("shift_phase", c(static_cast<double>(seq_.phase() + 1)));
    for (int k = 0; k < S_.rows(); ++k)
      r.Add(c_.gearbox.clutches[k].name, "_slip_rpm", T(Dot(S_, k, q, d_) / kRpm));
    for (std::size_t i = 0; i < wedges_.size(); ++i) {
      const WedgeUnit& u = wedges_[i];
      const int k = wedge_act_[i];
      const DualWedgeSignals<T>& s = wsig[i];
      const std::string& n = u.name;
      r.Add(n, "_current_cmd_A", I_cmd[k]);
      r.Add(n, "_current_A", s.I_m);
      r.Add(n, "_theta_m_rad", T(Par<T>(u.p->n) * x[u.state]));
      r.Add(n, "_theta_wb_rad", x[u.state]);
      r.Add(n, "_theta_wb_dot_rad_s", x[u.state + 1]);
      r.Add(n, "_S_wb_m", s.S_wb);
      r.Add(n, "_S_wb_dot_m_s", s.S_wb_dot);
      r.Add(n, "_F_n_N", s.F_n);
      r.Add(n, "_clutch_torque_Nm", T_c[k]);
      r.Add(n, "_P_elec_W", s.P_elec);
      r.Add(n, "_electrical_energy_J", x[u.energy + kEnergyElectrical]);
      r.Add(n, "_friction_work_J", x[act_[k].work]);
      r.Add(n, "_held", c(act_[k].held ? 1.0 : 0.0));
      r.Add(n, "_slope_sign", c(static_cast<double>(u.mode.W)));
    }
    for (std::size_t i = 0; i < pistons_.size(); ++i) {
      const HydraulicUnit& u = pistons_[i];
      const int k = piston_act_[i];
      const std::string& n = u.name;
      r.Add(n, "_pressure_cmd_bar", T(I_cmd[k] / kBar));
      r.Add(n, "_pressure_bar", T(x[u.state] / kBar));
      r.Add(n, "_stroke_m", x[u.state + 1]);
      r.Add(n, "_F_n_N", F_n[k]);
      r.Add(n, "_clutch_torque_Nm", T_c[k]);
      r.Add(n, "_friction_work_J", x[act_[k].work]);
      r.Add(n, "_held", c(act_[k].held ? 1.0 : 0.0));
    }
  }
}

template <typename T>
void PowertrainModel::Eval(double t, const T* x, T* xdot) const {
  EvalImpl<T>(t, x, xdot, nullptr, nullptr);
}
template void PowertrainModel::Eval<double>(double, const double*, double*) const;
template void PowertrainModel::Eval<AD>(double, const AD*, AD*) const;
template void PowertrainModel::Eval<SensAD>(double, const SensAD*, SensAD*) const;

void PowertrainModel::StateScales(double* s) const {
  for (int i = 0; i < n_; ++i) s[i] = 1.0;
  s[kOmegaE] = 100.0;                                  // rad/s
  for (int j = 0; j < d_; ++j) s[iq_ + j] = 100.0;     // rad/s
  s[itwist_] = 0.01;                                   // rad (T_v = k_v φ: 150 N·m per 0.01)
  s[iv_] = 10.0;                                       // rad/s
  for (std::size_t i = 0; i < wedges_.size(); ++i) {
    const WedgeUnit& u = wedges_[i];
    s[u.state] = 0.1;
    s[u.state + 1] = 1.0;
    s[xi_[i]] = 1.0;
    for (int e = 0; e < kWedgeEnergyCount; ++e) s[u.energy + e] = 100.0;
  }
  for (const auto& u : pistons_) {
    s[u.state] = 1e5;       // Pa
    s[u.state + 1] = 1e-3;  // m
  }
  for (const auto& a : act_) s[a.work] = 1000.0;
}

void PowertrainModel::Roots(double t, const double* x, double* g) { RootsT<double>(t, x, g); }

template <typename T>
void PowertrainModel::RootsT(double t, const T* x, T* g) {
  using std::abs;
  constexpr bool kDouble = std::is_same_v<T, double>;
  int r = 0;
  for (const auto& u : wedges_) {
    if constexpr (kDouble) u.Roots(x, g + r);
    else u.template RootsT<T>(x, g + r);
    r += kDualWedgeRoots;
  }
  for (const auto& u : pistons_) {
    if constexpr (kDouble) u.Roots(x, g + r);
    else u.template RootsT<T>(x, g + r);
    r += kHydraulicRoots;
  }
  // Stick/slip: a held clutch breaks away when λ² exceeds its capacity², a slipping one
  // sticks when slip² falls below lock_slip².
  const bool need_aux = HeldCount() > 0 || seq_.end_condition() == "offgoing_torque_zero";
  AuxT<T> local;
  AuxT<T>* aux = &local;
  if constexpr (kDouble) aux = &scratch_aux_;  // Roots() runs every step: no allocation
  if (need_aux) {
    if constexpr (kDouble) {
      scratch_xdot_.resize(n_);
      EvalImpl<double>(t, x, scratch_xdot_.data(), aux, nullptr);
    } else {
      std::vector<T> xdot(n_);
      EvalImpl<T>(t, x, xdot.data(), aux, nullptr);
    }
  }
  const T zero = 0.0 * x[kOmegaE];
  // A constant as a SensAD needs the derivative layout of the seeded scope (KnownGradient): an
  // AutoDiff operand without derivatives inside an expression silently drops them (this lost
  // every lock time's dτ/dp in runs without a shift).
  const auto lock = seq_.active() ? Par<T>(c_.shift.lock_slip) : KnownGradient<T>(1.0 * kRpm, {});
  for (std::size_t k = 0; k < act_.size(); ++k) {
    const Actuated& a = act_[k];
    if (a.held) {
      const T cap = Capacity<T>(static_cast<int>(k), aux->F_n[k]);
      g[root_act_ + k] = cap * cap - aux->T_c[k] * aux->T_c[k];
    } else {
      const T s = Dot(S_, a.clutch, x + iq_, d_);
      g[root_act_ + k] = s * s - lock * lock;
    }
  }
  if (seq_.active()) {
    T* gs = g + root_shift_;
    double gd[kShiftRoots];
    seq_.Roots(t, gd);
    for (int i = 0; i < kShiftRoots; ++i) gs[i] = zero + gd[i];
    if constexpr (!kDouble) {
      // The phase timer t − (t_start + duration): the start moves with the event that began
      // the phase, the duration (or the command time) may be a parameter. The kink root
      // (gs[2]) keeps zero derivatives: the commands are continuous at a kink, so its event
      // time does not enter the jump (f⁺ = f⁻).
      const int n = static_cast<int>(c_.shift.phases.size());
      const int ph = seq_.phase();
      if (!seq_.commanded()) {
        gs[0] = zero + t - Par<T>(c_.shift.command_time);
      } else if (ph < n) {
        const T since = zero + PhaseTimeT<T>(t);  // t − t_start
        gs[0] = since - Par<T>(c_.shift.phases[ph].duration);
      }
    }
    const std::string& cond = seq_.end_condition();
    if (cond == "offgoing_torque_zero") {
      gs[1] = abs(aux->T_c[off_]) - kTorqueZero;
    } else if (cond == "oncoming_slip_below") {
      const T s = Dot(S_, act_[on_].clutch, x + iq_, d_);
      const auto thr = Par<T>(c_.shift.slip_threshold);
      gs[1] = s * s - thr * thr;
    }
  }
}

template <typename T>
bool PowertrainModel::TryLock(int k, double t, T* x) {
  Actuated& a = act_[k];
  if (d_ - HeldCount() <= 1) {
    // Sticking would leave the gearbox no DOF: a tie-up, the clutch keeps slipping.
    events_.push_back({t, c_.gearbox.clutches[a.clutch].name,
                       "cannot stick: the gearbox would lock up (tie-up)", 0.0});
    return false;
  }
  // Plastic lock: project q onto zero slip in the kinetic-energy metric (momentum conserved):
  // q⁺ = q − M⁻¹ sᵀ (s q) / (s M⁻¹ sᵀ), linear in q (so R_x is the projector, R_p = 0).
  std::vector<double> trial(n_);
  for (int i = 0; i < n_; ++i) trial[i] = ValueOf(x[i]);
  Eigen::VectorXd qv = Eigen::Map<Eigen::VectorXd>(trial.data() + iq_, d_);
  const Eigen::RowVectorXd s = S_.row(a.clutch);
  const Eigen::VectorXd q_new = qv - Minv_ * s.transpose() * (s.dot(qv) / a.a);
  for (int j = 0; j < d_; ++j) trial[iq_ + j] = q_new(j);
  a.held = true;
  Aux aux;
  std::vector<double> xdot(n_);
  EvalImpl<double>(t, trial.data(), xdot.data(), &aux, nullptr);
  const double cap = Capacity<double>(k, aux.F_n[k]);
  if (aux.F_n[k] <= 0.0 || std::abs(aux.T_c[k]) > cap) {
    a.held = false;  // not enough force to hold the reaction: keeps slipping
    return false;
  }
  if constexpr (std::is_same_v<T, double>) {
    for (int j = 0; j < d_; ++j) x[iq_ + j] = q_new(j);
  } else {
    T* q = x + iq_;
    T sq = s(0) * q[0];
    for (int j = 1; j < d_; ++j) sq = sq + s(j) * q[j];
    const Eigen::VectorXd m = Minv_ * s.transpose() / a.a;
    std::vector<T> out(d_);
    for (int j = 0; j < d_; ++j) out[j] = q[j] - m(j) * sq;
    for (int j = 0; j < d_; ++j) q[j] = out[j];
  }
  return true;
}

bool PowertrainModel::OnRoots(double t, double* x, const int* dirs) {
  return OnRootsT<double>(t, x, dirs);
}

template <typename T>
bool PowertrainModel::OnRootsT(double t, T* x, const int* dirs) {
  bool changed = false;
  int r = 0;
  for (auto& u : wedges_) {
    changed |= u.template OnRootsT<T>(t, x, dirs + r, &events_);
    r += kDualWedgeRoots;
  }
  for (auto& u : pistons_) {
    changed |= u.template OnRootsT<T>(t, x, dirs + r, &events_);
    r += kHydraulicRoots;
  }
  for (std::size_t k = 0; k < act_.size(); ++k) {
    if (dirs[root_act_ + k] >= 0) continue;  // both switches are falling crossings
    const std::string& name = c_.gearbox.clutches[act_[k].clutch].name;
    if (act_[k].held) {
      act_[k].held = false;
      events_.push_back({t, name, "breaks away", 0.0});
      if (static_cast<int>(k) == off_ && release_time_ < 0 && seq_.commanded()) {
        release_time_ = t;
        release_grad_ = event_dtau_;
      }
    } else if (TryLock<T>(static_cast<int>(k), t, x)) {
      changed = true;
      events_.push_back({t, name, "sticks", 0.0});
      if (static_cast<int>(k) == on_ && lock_time_ < 0 && seq_.commanded()) {
        lock_time_ = t;
        lock_grad_ = event_dtau_;
      }
    }
  }
  if (seq_.active()) {
    // ds[2], a kink of the phase's command profiles, needs nothing here: stopping on it is the
    // point (the integrator restarts after every root).
    const int* ds = dirs + root_shift_;
    const bool timer = ds[0] > 0;
    const bool condition = ds[1] < 0;
    if (timer || condition) {
      const bool was_commanded = seq_.commanded();
      seq_.Advance(t);
      // The phases that start now start at this event's time, with its dτ/dp.
      for (std::size_t i = 0; i < start_grad_.size() && i < seq_.phase_starts().size(); ++i)
        if (seq_.phase_starts()[i] == t) start_grad_[i] = event_dtau_;
      for (int i : seq_.skipped())  // zero-length phases (ShiftSequencer::Advance)
        events_.push_back({t, "shift", "phase skipped (duration_s = 0): " +
                                           c_.shift.phases[i].name, 0.0});
      if (!was_commanded) {
        // The slope rule of paper §4.1: W = sign of the on-coming slip in the actuator's frame
        // at the command; the off-going actuator keeps the slope it works. Position tracking
        // starts bumpless: the integral is set so the first command equals the current before.
        for (std::size_t i = 0; i < wedges_.size(); ++i) {
          const int role = Role(wedge_act_[i]);
          const WedgeUnit& u = wedges_[i];
          const T I_before = T(ProfileAt<T>(*u.current, t)) + 0.0 * x[kOmegaE];
          if (role > 0) {
            const double slip = ValueOf(Dot(S_, act_[wedge_act_[i]].clutch, x + iq_, d_));
            int W = u.orientation * slip >= 0 ? +1 : -1;
            if (c_.shift.wrong_slope) W = -W;
            W_cmd_[i] = W;
          } else if (role < 0) {
            W_cmd_[i] = u.mode.W;
          }
          if (role != 0 && c_.shift.control == "position" && c_.shift.tracking.Ki > 0) {
            // x_ξ⁺ = (I_before − I_0(x⁻)) / K_i with I_0 the first command at phase time 0
            // (zero whatever the event time, so the reset has no explicit time dependence).
            x[xi_[i]] = 0.0 * x[kOmegaE];
            T xi_dot;
            const ParScalar<T> tau0 = KnownGradient<T>(0.0, {});
            const T I0 = WedgeCommand<T>(static_cast<int>(i), t, x, &xi_dot, &tau0);
            x[xi_[i]] = (I_before - I0) / Par<T>(c_.shift.tracking.Ki);
            changed = true;
          }
        }
      }
      const char* what = seq_.done() ? "shift phases done" : "phase starts";
      events_.push_back({t, "shift",
                         seq_.done() ? std::string(what)
                                     : std::string(what) + ": " + seq_.command_phase().name,
                         condition ? 1.0 : 0.0});
    }
    // The command may have started a wedge at the neutral.
    std::vector<double> xv(n_);
    for (int i = 0; i < n_; ++i) xv[i] = ValueOf(x[i]);
    ResetRestingWedges(t, xv.data());
  }
  return changed;
}

void PowertrainModel::OnBreakpoint(double t, const double* x) { ResetRestingWedges(t, x); }

void PowertrainModel::ResetRestingWedges(double t, const double* x) {
  // A wedge resting exactly on the neutral starts on the slope its command is about to drive
  // (WedgeUnit::ResetMode): the command just after t.
  for (std::size_t i = 0; i < wedges_.size(); ++i)
    if (x[wedges_[i].state] == 0.0 && x[wedges_[i].state + 1] == 0.0) {
      double xi_dot;
      const double I = WedgeCommand<double>(static_cast<int>(i), t + kJustAfter, x, &xi_dot);
      wedges_[i].ResetMode(x, I);
    }
}

std::vector<double> PowertrainModel::InitialState() {
  std::vector<double> x(n_, 0.0);
  seq_.Reset();
  lock_time_ = release_time_ = -1.0;
  for (auto& a : act_) a.held = false;
  std::vector<std::string> held = c_.held;
  if (seq_.active() && std::find(held.begin(), held.end(),
                                 c_.gearbox.clutches[act_[off_].clutch].name) == held.end())
    held.push_back(c_.gearbox.clutches[act_[off_].clutch].name);  // the gear before the shift
  for (const auto& h : held)
    for (auto& a : act_)
      if (c_.gearbox.clutches[a.clutch].name == h) a.held = true;
  if (HeldCount() > d_ - 1)
    throw InputError("powertrain.held: " + std::to_string(HeldCount()) +
                     " stuck clutches with " + std::to_string(d_) +
                     " gearbox DOF leave the gearbox unable to turn (at most " +
                     std::to_string(d_ - 1) + ")");

  x[kOmegaE] = c_.engine_speed0;
  x[iv_] = c_.vehicle_speed0 * c_.vehicle.i_d / c_.vehicle.R_tr;  // output-side speed (A.30)
  x[itwist_] = c_.output_torque0 / c_.vehicle.k_v;                 // T_v = k_v φ at equal speeds
  // Gearbox speeds: the output turns with the vehicle (no initial twist); with 2 DOF the
  // second condition is a held clutch's zero slip, or else the given input speed.
  if (d_ == 1) {
    if (std::abs(r_out_(0)) < 1e-12)
      throw InputError("powertrain.locked: the output cannot turn in this locked set");
    x[iq_] = x[iv_] / r_out_(0);
  } else {
    Eigen::Matrix2d A;
    Eigen::Vector2d b(0.0, x[iv_]);
    A.row(1) = r_out_;
    int h = -1;
    for (std::size_t k = 0; k < act_.size(); ++k)
      if (act_[k].held) h = static_cast<int>(k);
    if (h >= 0) {
      A.row(0) = S_.row(act_[h].clutch);
    } else {
      A.row(0) = r_in_;
      b(0) = c_.input_speed0;
    }
    if (std::abs(A.determinant()) < 1e-12)
      throw InputError("powertrain: the initial gearbox speeds are not determined by the output "
                       "speed and " + std::string(h >= 0 ? "the held clutch" : "input_speed0_rpm"));
    const Eigen::Vector2d q = A.inverse() * b;
    x[iq_] = q(0);
    x[iq_ + 1] = q(1);
  }
  for (std::size_t i = 0; i < wedges_.size(); ++i) {
    x[wedges_[i].state] = c_.wedge_actuators[i].theta_wb0;
    x[wedges_[i].state + 1] = c_.wedge_actuators[i].theta_wb_dot0;
    wedges_[i].ResetMode(x.data(), c_.wedge_actuators[i].current(kJustAfter));
    wedges_[i].switch_loss = 0.0;
  }
  for (std::size_t i = 0; i < pistons_.size(); ++i) {
    x[pistons_[i].state] = c_.hydraulic_actuators[i].p0;
    x[pistons_[i].state + 1] = c_.hydraulic_actuators[i].s0;
    pistons_[i].ResetMode(x.data());
  }
  W_cmd_.assign(wedges_.size(), 1);
  events_.clear();
  event_dtau_.clear();
  lock_grad_.clear();
  release_grad_.clear();
  start_grad_.assign(c_.shift.phases.size() + 1, {});
  return x;
}

std::vector<SensAD> PowertrainModel::InitialStateAD() const {
  // x(t0) of InitialState() with the parameters it is built from (speeds, torque, k_v, R_tr,
  // i_d, the actuators' initial states); the gearbox speeds solve the same linear conditions.
  std::vector<SensAD> x(n_);
  const SensAD zero = Par<SensAD>(c_.engine_speed0) * 0.0;
  for (auto& v : x) v = zero;
  const VehicleParams& vp = c_.vehicle;
  x[kOmegaE] = Par<SensAD>(c_.engine_speed0);
  x[iv_] = Par<SensAD>(c_.vehicle_speed0) * Par<SensAD>(vp.i_d) / Par<SensAD>(vp.R_tr);
  x[itwist_] = Par<SensAD>(c_.output_torque0) / Par<SensAD>(vp.k_v);
  if (d_ == 1) {
    x[iq_] = x[iv_] / r_out_(0);
  } else {
    Eigen::Matrix2d A;
    A.row(1) = r_out_;
    int h = -1;
    for (std::size_t k = 0; k < act_.size(); ++k)
      if (act_[k].held) h = static_cast<int>(k);
    SensAD b0 = zero;
    if (h >= 0) {
      A.row(0) = S_.row(act_[h].clutch);
    } else {
      A.row(0) = r_in_;
      b0 = Par<SensAD>(c_.input_speed0);
    }
    const Eigen::Matrix2d Ai = A.inverse();
    x[iq_] = Ai(0, 0) * b0 + Ai(0, 1) * x[iv_];
    x[iq_ + 1] = Ai(1, 0) * b0 + Ai(1, 1) * x[iv_];
  }
  for (std::size_t i = 0; i < wedges_.size(); ++i) {
    x[wedges_[i].state] = Par<SensAD>(c_.wedge_actuators[i].theta_wb0);
    x[wedges_[i].state + 1] = Par<SensAD>(c_.wedge_actuators[i].theta_wb_dot0);
  }
  for (std::size_t i = 0; i < pistons_.size(); ++i) {
    x[pistons_[i].state] = Par<SensAD>(c_.hydraulic_actuators[i].p0);
    x[pistons_[i].state + 1] = Par<SensAD>(c_.hydraulic_actuators[i].s0);
  }
  return x;
}

std::vector<SensAD> PowertrainModel::BreakpointsAD() const {
  std::vector<SensAD> b;
  for (const double& tk : c_.throttle.time) b.push_back(Par<SensAD>(tk));
  for (const auto& s : c_.wedge_actuators)
    for (const double& tk : s.current.time) b.push_back(Par<SensAD>(tk));
  for (const auto& s : c_.hydraulic_actuators)
    for (const double& tk : s.pressure.time) b.push_back(Par<SensAD>(tk));
  return b;
}

std::vector<double> PowertrainModel::Breakpoints() const {
  std::vector<double> b = c_.throttle.breakpoints();
  for (const auto& s : c_.wedge_actuators)
    b.insert(b.end(), s.current.breakpoints().begin(), s.current.breakpoints().end());
  for (const auto& s : c_.hydraulic_actuators)
    b.insert(b.end(), s.pressure.breakpoints().begin(), s.pressure.breakpoints().end());
  return b;
}

std::vector<std::string> PowertrainModel::SignalNames() const {
  // The names come from the same EvalImpl that writes the values (SignalRow): one evaluation
  // at an all-zero state, whose values are discarded (NaN is harmless there).
  std::vector<double> x(n_, 0.0), xdot(n_), values;
  std::vector<std::string> names;
  SignalRow<double> row(&values, &names);
  EvalImpl<double>(0.0, x.data(), xdot.data(), nullptr, &row);
  return names;
}

std::vector<double> PowertrainModel::Signals(double t, const double* x) const {
  return SignalsT<double>(t, x);
}

template <typename T>
std::vector<T> PowertrainModel::SignalsT(double t, const T* x) const {
  std::vector<T> xdot(n_), values;
  values.reserve(96);
  SignalRow<T> row(&values);
  EvalImpl<T>(t, x, xdot.data(), nullptr, &row);
  return values;
}
template std::vector<double> PowertrainModel::SignalsT<double>(double, const double*) const;
template std::vector<SensAD> PowertrainModel::SignalsT<SensAD>(double, const SensAD*) const;

std::vector<std::pair<std::string, int>> PowertrainModel::FinalStateMetrics() const {
  std::vector<std::pair<std::string, int>> m;
  for (std::size_t i = 0; i < wedges_.size(); ++i) {
    const std::string k = "clutch." + wedges_[i].name + ".";
    m.push_back({k + "friction_work_J", act_[wedge_act_[i]].work});
    m.push_back({k + "electrical_energy_J", wedges_[i].energy + kEnergyElectrical});
    m.push_back({k + "motor_work_J", wedges_[i].energy + kEnergyMotor});
  }
  for (std::size_t i = 0; i < pistons_.size(); ++i)
    m.push_back({"clutch." + pistons_[i].name + ".friction_work_J", act_[piston_act_[i]].work});
  return m;
}

std::vector<Metric> PowertrainModel::FinalMetrics(const double* x) const {
  std::vector<Metric> m;
  for (std::size_t i = 0; i < wedges_.size(); ++i) {
    const WedgeUnit& u = wedges_[i];
    const std::string k = "clutch." + u.name + ".";
    m.push_back({k + "friction_work_J", x[act_[wedge_act_[i]].work]});
    m.push_back({k + "electrical_energy_J", x[u.energy + kEnergyElectrical]});
    m.push_back({k + "motor_work_J", x[u.energy + kEnergyMotor]});
    m.push_back({k + "switch_loss_J", u.switch_loss});
  }
  for (std::size_t i = 0; i < pistons_.size(); ++i)
    m.push_back({"clutch." + pistons_[i].name + ".friction_work_J", x[act_[piston_act_[i]].work]});
  m.push_back({"gearbox.dof", static_cast<double>(d_)});
  return m;
}

ShiftTimeline PowertrainModel::timeline() const {
  ShiftTimeline tl;
  if (!seq_.active()) return tl;
  tl.active = true;
  tl.oncoming = c_.gearbox.clutches[act_[on_].clutch].name;
  tl.offgoing = c_.gearbox.clutches[act_[off_].clutch].name;
  tl.command_time = c_.shift.command_time;
  for (const auto& p : c_.shift.phases) tl.phase_names.push_back(p.name);
  tl.phase_starts = seq_.phase_starts();
  tl.lock_time = lock_time_;
  tl.release_time = release_time_;
  tl.oncoming_slope = act_[on_].wedge ? W_cmd_[act_[on_].unit] : 0;
  return tl;
}

}  // namespace wedgeshift
