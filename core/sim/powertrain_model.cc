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

double PowertrainModel::Capacity(int k, double F_n) const {
  const Actuated& a = act_[k];
  const ClutchParams& cl = a.wedge ? wedges_[a.unit].p->clutch : pistons_[a.unit].p->clutch;
  return cl.mu_s * cl.N * cl.R_cp * std::max(0.0, F_n);
}

int PowertrainModel::HeldCount() const {
  int n = 0;
  for (const auto& a : act_) n += a.held ? 1 : 0;
  return n;
}

template <typename T>
T PowertrainModel::WedgeCommand(int i, double t, const T* x, T* xi_dot) const {
  using std::exp;
  const WedgeUnit& u = wedges_[i];
  const int role = Role(wedge_act_[i]);
  *xi_dot = 0.0 * x[kOmegaE];
  if (role == 0 || !seq_.commanded()) return T((*u.current)(t)) + 0.0 * x[kOmegaE];
  const ShiftPhase& ph = seq_.command_phase();
  const double tau = seq_.PhaseTime(t);
  const double W = W_cmd_[i];
  // The calibration's limit, never above the hardware's (DualWedgeDynamics clamps at I_max).
  const double I_lim = c_.shift.current_limit > 0 ? std::min(c_.shift.current_limit, u.p->I_max)
                                                  : u.p->I_max;
  if (c_.shift.control == "current") {
    const double I = role > 0 ? ph.oncoming_current(tau) : ph.offgoing_current(tau);
    return T(std::clamp(W * I, -I_lim, I_lim)) + 0.0 * x[kOmegaE];
  }
  // Position tracking: desired F_n -> desired θ_m by the inverse of eq 18 without its dynamic
  // terms (S_cp = F_n / k_wp) and eq 9 on slope W; then PI with rate feedback, saturated.
  const DualWedgeParams& p = *u.p;
  const double F_d = role > 0 ? ph.oncoming_force(tau) : ph.offgoing_force(tau);
  const double theta_m_d = p.n * W * (p.S_wb0 + F_d / p.k_wp) / WedgeLever(p);
  const T e = theta_m_d - p.n * x[u.state];
  const TrackingGains& g = c_.shift.tracking;
  const T I_raw = g.Kp * e + g.Ki * x[xi_[i]] - g.Kd * p.n * x[u.state + 1];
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
  *xi_dot = e + (I - I_raw) / (g.Ki > 0 ? g.Ki * kAntiWindupTime : 1.0);
  return I;
}

double PowertrainModel::PistonCommand(int i, double t) const {
  const int role = Role(piston_act_[i]);
  if (role == 0 || !seq_.commanded()) return (*pistons_[i].pressure)(t);
  const ShiftPhase& ph = seq_.command_phase();
  const double tau = seq_.PhaseTime(t);
  return role > 0 ? ph.oncoming_pressure(tau) : ph.offgoing_pressure(tau);
}

template <typename T>
void PowertrainModel::EvalImpl(double t, const T* x, T* xdot, Aux* aux,
                               std::vector<double>* sig) const {
  constexpr bool kDouble = std::is_same_v<T, double>;
  const T& omega_e = x[kOmegaE];
  const T* q = x + iq_;
  const T& twist = x[itwist_];
  const T& omega_v = x[iv_];
  const T omega_in = Dot(r_in_, q, d_);
  const T omega_out = Dot(r_out_, q, d_);

  // Engine and converter (A.1–A.6): pump on the crankshaft, turbine on the gearbox input.
  const T throttle = T(c_.throttle(t)) + 0.0 * omega_e;
  const T T_e = EngineTorque(c_.engine, omega_e, throttle);
  const ConverterTorques<T> tc = TorqueConverter(c_.converter, omega_e, omega_in);
  xdot[kOmegaE] = (T_e - tc.T_p) / c_.engine.J_e;

  // Shaft and vehicle (A.29–A.31).
  const T dw = omega_out - omega_v;
  const T T_v = ShaftTorque(c_.vehicle, twist, dw);
  const T T_L = RoadLoadTorque(c_.vehicle, omega_v);
  xdot[itwist_] = dw;
  xdot[iv_] = (T_v - T_L) / c_.vehicle.J_v;

  // Generalized forces on q: turbine in, shaft out, clutch friction (virtual work).
  T Q[2];
  for (int j = 0; j < d_; ++j) Q[j] = r_in_(j) * tc.T_t - r_out_(j) * T_v;

  // Actuators first (their F_n depends on their state only), then the slipping clutches.
  const int na = static_cast<int>(act_.size());
  T slip[kMaxStates], F_n[kMaxStates], T_c[kMaxStates], I_cmd[kMaxStates];
  std::vector<DualWedgeSignals<double>> wsig;
  for (int i = 0; i < static_cast<int>(wedges_.size()); ++i) {
    const WedgeUnit& u = wedges_[i];
    const int k = wedge_act_[i];
    slip[k] = Dot(S_, act_[k].clutch, q, d_);
    I_cmd[k] = WedgeCommand(i, t, x, &xdot[xi_[i]]);
    const T omega_plate = double(u.orientation) * slip[k];
    const DualWedgeSignals<T> s = u.Eval(x, I_cmd[k], omega_plate, xdot);
    F_n[k] = s.F_n;
    if constexpr (kDouble) {
      if (sig) wsig.push_back(s);
    }
  }
  for (int i = 0; i < static_cast<int>(pistons_.size()); ++i) {
    const int k = piston_act_[i];
    slip[k] = Dot(S_, act_[k].clutch, q, d_);
    I_cmd[k] = T(PistonCommand(i, t)) + 0.0 * omega_e;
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
      if constexpr (kDouble) {
        if (sig) wsig[a.unit] = s;
      }
    }
  }

  for (int i = 0; i < d_; ++i) {
    T acc = Minv_(i, 0) * Q[0];
    for (int j = 1; j < d_; ++j) acc = acc + Minv_(i, j) * Q[j];
    xdot[iq_ + i] = acc;
  }

  if constexpr (kDouble) {
    if (aux) {
      aux->T_c.assign(T_c, T_c + na);
      aux->F_n.assign(F_n, F_n + na);
      aux->slip.assign(slip, slip + na);
    }
    if (sig) {
      const VehicleParams& vp = c_.vehicle;
      const double a_v = xdot[iv_] * vp.R_tr / vp.i_d;
      // Jerk from the state derivative, not from differencing samples (so it does not depend
      // on sample_rate_Hz): J_v ω̈_v = Ṫ_v − T_L'(ω_v) ω̇_v, Ṫ_v = k_v Δω + c_v Δω̇ (A.29–A.31).
      double omega_out_dot = 0.0;
      for (int j = 0; j < d_; ++j) omega_out_dot += r_out_(j) * xdot[iq_ + j];
      const double h = 1e-6 * std::max(1.0, std::abs(omega_v));
      const double dTL = (RoadLoadTorque(vp, omega_v + h) - RoadLoadTorque(vp, omega_v - h)) / (2 * h);
      const double T_v_dot = vp.k_v * dw + vp.c_v * (omega_out_dot - xdot[iv_]);
      const double jerk = (T_v_dot - dTL * xdot[iv_]) / vp.J_v * vp.R_tr / vp.i_d;
      sig->insert(sig->end(),
                  {t, c_.throttle(t) / kPercent, omega_e / kRpm, omega_in / kRpm, omega_out / kRpm,
                   VehicleSpeed_kmh(vp, omega_v), T_e, tc.T_p, tc.T_t, T_v, a_v, jerk, twist,
                   static_cast<double>(seq_.phase() + 1)});
      for (int k = 0; k < S_.rows(); ++k) sig->push_back(Dot(S_, k, q, d_) / kRpm);
      for (std::size_t i = 0; i < wedges_.size(); ++i) {
        const WedgeUnit& u = wedges_[i];
        const int k = wedge_act_[i];
        const DualWedgeSignals<double>& s = wsig[i];
        sig->insert(sig->end(), {I_cmd[k], s.I_m, u.p->n * x[u.state], x[u.state], x[u.state + 1],
                                 s.S_wb, s.S_wb_dot, s.F_n, T_c[k], s.P_elec,
                                 x[u.energy + kEnergyElectrical], x[act_[k].work],
                                 act_[k].held ? 1.0 : 0.0, static_cast<double>(u.mode.W)});
      }
      for (std::size_t i = 0; i < pistons_.size(); ++i) {
        const HydraulicUnit& u = pistons_[i];
        const int k = piston_act_[i];
        sig->insert(sig->end(), {I_cmd[k] / kBar, x[u.state] / kBar, x[u.state + 1], F_n[k], T_c[k],
                                 x[act_[k].work], act_[k].held ? 1.0 : 0.0});
      }
    }
  }
}

template <typename T>
void PowertrainModel::Eval(double t, const T* x, T* xdot) const {
  EvalImpl<T>(t, x, xdot, nullptr, nullptr);
}
template void PowertrainModel::Eval<double>(double, const double*, double*) const;
template void PowertrainModel::Eval<AD>(double, const AD*, AD*) const;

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

void PowertrainModel::Roots(double t, const double* x, double* g) {
  int r = 0;
  for (const auto& u : wedges_) {
    u.Roots(x, g + r);
    r += kDualWedgeRoots;
  }
  for (const auto& u : pistons_) {
    u.Roots(x, g + r);
    r += kHydraulicRoots;
  }
  // Stick/slip: a held clutch breaks away when λ² exceeds its capacity², a slipping one
  // sticks when slip² falls below lock_slip².
  const bool need_aux = HeldCount() > 0 || seq_.end_condition() == "offgoing_torque_zero";
  Aux& aux = scratch_aux_;
  if (need_aux) {
    scratch_xdot_.resize(n_);
    EvalImpl<double>(t, x, scratch_xdot_.data(), &aux, nullptr);
  }
  const double lock = seq_.active() ? c_.shift.lock_slip : 1.0 * kRpm;
  for (std::size_t k = 0; k < act_.size(); ++k) {
    const Actuated& a = act_[k];
    if (a.held) {
      const double cap = Capacity(k, aux.F_n[k]);
      g[root_act_ + k] = cap * cap - aux.T_c[k] * aux.T_c[k];
    } else {
      const double s = Dot(S_, a.clutch, x + iq_, d_);
      g[root_act_ + k] = s * s - lock * lock;
    }
  }
  if (seq_.active()) {
    double* gs = g + root_shift_;
    seq_.Roots(t, gs);
    const std::string& cond = seq_.end_condition();
    if (cond == "offgoing_torque_zero") {
      gs[1] = std::abs(aux.T_c[off_]) - kTorqueZero;
    } else if (cond == "oncoming_slip_below") {
      const double s = Dot(S_, act_[on_].clutch, x + iq_, d_);
      gs[1] = s * s - c_.shift.slip_threshold * c_.shift.slip_threshold;
    }
  }
}

bool PowertrainModel::TryLock(int k, double t, double* x) {
  Actuated& a = act_[k];
  if (d_ - HeldCount() <= 1) {
    // Sticking would leave the gearbox no DOF: a tie-up, the clutch keeps slipping.
    events_.push_back({t, c_.gearbox.clutches[a.clutch].name,
                       "cannot stick: the gearbox would lock up (tie-up)", 0.0});
    return false;
  }
  // Plastic lock: project q onto zero slip in the kinetic-energy metric (momentum conserved).
  double* q = x + iq_;
  Eigen::VectorXd qv = Eigen::Map<Eigen::VectorXd>(q, d_);
  const Eigen::RowVectorXd s = S_.row(a.clutch);
  const Eigen::VectorXd q_new = qv - Minv_ * s.transpose() * (s.dot(qv) / a.a);
  std::vector<double> trial(x, x + n_);
  for (int j = 0; j < d_; ++j) trial[iq_ + j] = q_new(j);
  a.held = true;
  Aux aux;
  std::vector<double> xdot(n_);
  EvalImpl<double>(t, trial.data(), xdot.data(), &aux, nullptr);
  const double cap = Capacity(k, aux.F_n[k]);
  if (aux.F_n[k] <= 0.0 || std::abs(aux.T_c[k]) > cap) {
    a.held = false;  // not enough force to hold the reaction: keeps slipping
    return false;
  }
  for (int j = 0; j < d_; ++j) q[j] = q_new(j);
  return true;
}

bool PowertrainModel::OnRoots(double t, double* x, const int* dirs) {
  bool changed = false;
  int r = 0;
  for (auto& u : wedges_) {
    changed |= u.OnRoots(t, x, dirs + r, &events_);
    r += kDualWedgeRoots;
  }
  for (auto& u : pistons_) {
    changed |= u.OnRoots(t, x, dirs + r, &events_);
    r += kHydraulicRoots;
  }
  for (std::size_t k = 0; k < act_.size(); ++k) {
    if (dirs[root_act_ + k] >= 0) continue;  // both switches are falling crossings
    const std::string& name = c_.gearbox.clutches[act_[k].clutch].name;
    if (act_[k].held) {
      act_[k].held = false;
      events_.push_back({t, name, "breaks away", 0.0});
      if (static_cast<int>(k) == off_ && release_time_ < 0 && seq_.commanded()) release_time_ = t;
    } else if (TryLock(k, t, x)) {
      changed = true;
      events_.push_back({t, name, "sticks", 0.0});
      if (static_cast<int>(k) == on_ && lock_time_ < 0 && seq_.commanded()) lock_time_ = t;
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
          const double I_before = (*u.current)(t);
          if (role > 0) {
            const double slip = Dot(S_, act_[wedge_act_[i]].clutch, x + iq_, d_);
            int W = u.orientation * slip >= 0 ? +1 : -1;
            if (c_.shift.wrong_slope) W = -W;
            W_cmd_[i] = W;
          } else if (role < 0) {
            W_cmd_[i] = u.mode.W;
          }
          if (role != 0 && c_.shift.control == "position" && c_.shift.tracking.Ki > 0) {
            x[xi_[i]] = 0.0;
            double xi_dot;
            const double I0 = WedgeCommand(static_cast<int>(i), t, x, &xi_dot);
            x[xi_[i]] = (I_before - I0) / c_.shift.tracking.Ki;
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
    ResetRestingWedges(t, x);  // the command may have started a wedge at the neutral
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
      const double I = WedgeCommand(static_cast<int>(i), t + kJustAfter, x, &xi_dot);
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
  return x;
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
  std::vector<std::string> n = {"time_s",           "throttle_pct",      "engine_speed_rpm",
                                "input_speed_rpm",  "output_speed_rpm",  "vehicle_speed_kmh",
                                "engine_torque_Nm", "pump_torque_Nm",    "turbine_torque_Nm",
                                "output_torque_Nm", "vehicle_accel_m_s2", "vehicle_jerk_m_s3",
                                "shaft_twist_rad",
                                "shift_phase"};
  for (const auto& cl : c_.gearbox.clutches) n.push_back(cl.name + "_slip_rpm");
  for (const auto& u : wedges_)
    for (const char* s : {"_current_cmd_A", "_current_A", "_theta_m_rad", "_theta_wb_rad",
                          "_theta_wb_dot_rad_s", "_S_wb_m", "_S_wb_dot_m_s", "_F_n_N",
                          "_clutch_torque_Nm", "_P_elec_W", "_electrical_energy_J",
                          "_friction_work_J", "_held", "_slope_sign"})
      n.push_back(u.name + s);
  for (const auto& u : pistons_)
    for (const char* s : {"_pressure_cmd_bar", "_pressure_bar", "_stroke_m", "_F_n_N",
                          "_clutch_torque_Nm", "_friction_work_J", "_held"})
      n.push_back(u.name + s);
  return n;
}

std::vector<double> PowertrainModel::Signals(double t, const double* x) const {
  std::vector<double> xdot(n_), row;
  row.reserve(96);
  EvalImpl<double>(t, x, xdot.data(), nullptr, &row);
  return row;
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
