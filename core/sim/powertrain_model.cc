#include "core/sim/powertrain_model.h"

#include "core/shift/jerk_filter.h"

#include <algorithm>
#include <stdexcept>
#include <cmath>
#include <limits>
#include <cstring>
#include <map>
#include <set>
#include <type_traits>

#include <Eigen/LU>

#include "core/clutch/friction.h"
#include "core/common/autodiff.h"
#include "core/common/eigen.h"
#include "core/common/error.h"
#include "core/powertrain/engine.h"
#include "core/powertrain/torque_converter.h"
#include "core/powertrain/vehicle.h"
#include "core/sim/clutch_actuators.h"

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
    : PowertrainModel(config, {}) {}

PowertrainModel::PowertrainModel(const PowertrainConfig& config, std::vector<NamedActuator> extra)
    : c_(config), kin_(BuildKinematics(config)) {
  RefreshMapSlopes();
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
  std::vector<NamedActuator> units = MakeClutchActuators(c_, where);
  for (NamedActuator& na : extra) units.push_back(std::move(na));
  for (NamedActuator& na : units) {
    Actuated a;
    a.clutch = claim(na.actuator->clutch_name(), na.key);
    a.unit = std::move(na.actuator);
    act_.push_back(std::move(a));
  }
  // The state groups in this order whatever the actuators (the header's state layout).
  std::vector<ActuatorStates> at(act_.size());
  for (std::size_t k = 0; k < act_.size(); ++k) {
    at[k].state = next;
    next += act_[k].unit->num_states();
  }
  for (std::size_t k = 0; k < act_.size(); ++k) {
    at[k].controller = next;
    next += act_[k].unit->num_controller_states();
  }
  ijerk_ = next;  // a_f, j of the jerk filter (core/shift/jerk_filter.h)
  next += 2;
  first_energy_ = next;
  for (std::size_t k = 0; k < act_.size(); ++k) {
    at[k].energy = next;
    next += act_[k].unit->num_energy_states();
    act_[k].unit->Place(at[k]);
    act_[k].controller = at[k].controller;
  }
  for (auto& a : act_) a.work = next++;
  ijerk2_ = next++;  // ∫ j² dt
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
    shift_active_ = true;
    current_control_ = sc.control == "current";
    for (const ShiftPhase& ph : sc.phases)
      phase_end_.push_back(ph.end_when == "offgoing_torque_zero"  ? PhaseEnd::kOffgoingTorqueZero
                           : ph.end_when == "oncoming_slip_below" ? PhaseEnd::kOncomingSlipBelow
                                                                  : PhaseEnd::kDuration);
  }
  root_act_ = 0;
  for (const auto& a : act_) root_act_ += a.unit->num_roots();
  root_shift_ = root_act_ + static_cast<int>(act_.size());
  root_monitor_ = root_shift_ + kShiftRoots;
  n_roots_ = root_shift_ + (shift_active_ ? kShiftRoots + kMonitorRoots : 0);
}

int PowertrainModel::Role(int actuated) const {
  if (!shift_active_) return 0;
  if (actuated == on_) return +1;
  if (actuated == off_) return -1;
  return 0;
}

template <typename T>
T PowertrainModel::Capacity(int k, const T& F_n) const {
  using std::max;
  const ClutchParams& cl = act_[k].unit->clutch_params();
  const T F_pos = ValueOf(F_n) > 0.0 ? F_n : T(0.0 * F_n);
  return Par<T>(cl.mu_s) * static_cast<double>(cl.N) * Par<T>(cl.R_cp) * F_pos;
}

PowertrainModel::PhaseEnd PowertrainModel::CurrentPhaseEnd() const {
  // ShiftSequencer::end_condition() as the enum: before the command and after the last
  // phase, the duration (no condition).
  if (!seq_.commanded() || seq_.done()) return PhaseEnd::kDuration;
  return phase_end_[seq_.phase()];
}

bool PowertrainModel::MemoHit(double t, const double* x) const {
  if (!memo_.valid || memo_.t != t) return false;
  // Bits, not values: −0.0 and 0.0 may give different results (a sign taken of a slip).
  return std::memcmp(memo_.x, x, sizeof(double) * first_energy_) == 0;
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
ActuatorCommandContext<T> PowertrainModel::CommandContext(int k, double t, const T& zero) const {
  ActuatorCommandContext<T> c;
  c.t = t;
  c.zero = zero;
  c.shift = &c_.shift;
  c.current_control = current_control_;
  const int role = Role(k);
  if (role != 0 && seq_.commanded()) {
    c.role = role;
    c.phase = &seq_.command_phase();
    c.tau = PhaseTimeT<T>(t);
  }
  return c;
}

template <typename T>
void PowertrainModel::EvalImpl(double t, const T* x, T* xdot, AuxT<T>* aux,
                               SignalRow<T>* sig, EvalMemo* memo) const {
  const T& omega_e = x[kOmegaE];
  const T* q = x + iq_;
  const T& twist = x[itwist_];
  const T& omega_v = x[iv_];
  const T omega_in = Dot(r_in_, q, d_);
  const T omega_out = Dot(r_out_, q, d_);

  // Engine and converter (A.1–A.6): pump on the crankshaft, turbine on the gearbox input.
  const T throttle = T(ProfileAt<T>(c_.throttle, t)) + 0.0 * omega_e;
  const T T_e = EngineTorque(c_.engine, omega_e, throttle,
                             engine_slopes_.empty() ? nullptr : &engine_slopes_);
  const ConverterTorques<T> tc =
      TorqueConverter(c_.converter, omega_e, omega_in,
                      converter_slopes_.K_factor.empty() ? nullptr : &converter_slopes_);
  xdot[kOmegaE] = (T_e - tc.T_p) / Par<T>(c_.engine.J_e);

  // Shaft and vehicle (A.29–A.31).
  const T dw = omega_out - omega_v;
  const T T_v = ShaftTorque(c_.vehicle, twist, dw);
  const T T_L = RoadLoadTorque(c_.vehicle, omega_v);
  xdot[itwist_] = dw;
  xdot[iv_] = (T_v - T_L) / Par<T>(c_.vehicle.J_v);

  // M⁻¹: the precomputed matrix, or with an inertia seeded (SensAD) M(p)⁻¹ (issue 7).
  SensAD Mi[2][2];
  bool var_inertia = false;
  if constexpr (std::is_same_v<T, SensAD>) var_inertia = ReducedInertiaInverse(Mi);

  // Generalized forces on q: turbine in, shaft out, clutch friction (virtual work).
  T Q[2];
  for (int j = 0; j < d_; ++j) Q[j] = r_in_(j) * tc.T_t - r_out_(j) * T_v;

  // Actuators first (their F_n depends on their state only), then the slipping clutches.
  const int na = static_cast<int>(act_.size());
  const T zero = 0.0 * omega_e;
  T slip[kMaxStates], F_n[kMaxStates], T_c[kMaxStates], cmd[kMaxStates];
  for (int k = 0; k < na; ++k) {
    const Actuated& a = act_[k];
    slip[k] = Dot(S_, a.clutch, q, d_);
    const ClutchActuator& u = *a.unit;
    // ξ and the other controller states sit at the actuator's first controller state.
    cmd[k] = u.Command(CommandContext<T>(k, t, zero), x, xdot + a.controller);
    F_n[k] = u.Dynamics(x, cmd[k], slip[k], nullptr, xdot);
  }
  int held = -1;
  for (int k = 0; k < na; ++k) {
    const Actuated& a = act_[k];
    if (a.held) {
      held = k;
      continue;
    }
    T_c[k] = ClutchTorque(a.unit->clutch_params(), slip[k], F_n[k], a.dir);  // eq 20, all N
    for (int j = 0; j < d_; ++j) Q[j] = Q[j] - S_(a.clutch, j) * T_c[k];
    xdot[a.work] = T_c[k] * slip[k];
  }
  if (held >= 0) {
    // Stuck clutch: the reaction that keeps its slip constant, λ = s M⁻¹ Q / (s M⁻¹ sᵀ).
    const Actuated& a = act_[held];
    T num = 0.0 * omega_e;
    if constexpr (std::is_same_v<T, SensAD>) {
      if (var_inertia) {
        SensAD a_p = 0.0 * omega_e;  // s M(p)⁻¹ sᵀ
        for (int i = 0; i < d_; ++i)
          for (int j = 0; j < d_; ++j) {
            num = num + (S_(a.clutch, i) * Mi[i][j]) * Q[j];
            a_p = a_p + (S_(a.clutch, i) * S_(a.clutch, j)) * Mi[i][j];
          }
        T_c[held] = num / a_p;
      }
    }
    if (!var_inertia) {
      for (int i = 0; i < d_; ++i)
        for (int j = 0; j < d_; ++j) num = num + (S_(a.clutch, i) * Minv_(i, j)) * Q[j];
      T_c[held] = num / a.a;
    }
    for (int j = 0; j < d_; ++j) Q[j] = Q[j] - S_(a.clutch, j) * T_c[held];
    xdot[a.work] = 0.0 * omega_e;  // no slip, no friction work
    // The actuator again, now held (MODEL.md §3: a dual wedge's block on the stuck plate is
    // stuck or sliding by its own mode).
    a.unit->Dynamics(x, cmd[held], slip[held], &T_c[held], xdot);
  }

  for (int i = 0; i < d_; ++i) {
    if constexpr (std::is_same_v<T, SensAD>) {
      if (var_inertia) {
        T acc = Mi[i][0] * Q[0];
        for (int j = 1; j < d_; ++j) acc = acc + Mi[i][j] * Q[j];
        xdot[iq_ + i] = acc;
        continue;
      }
    }
    T acc = Minv_(i, 0) * Q[0];
    for (int j = 1; j < d_; ++j) acc = acc + Minv_(i, j) * Q[j];
    xdot[iq_ + i] = acc;
  }

  // The shift-quality jerk: a_v through the filter of core/shift/jerk_filter.h (states in the
  // ODE: the jerk is a state, its square a quadrature).
  const T a_v = xdot[iv_] * Par<T>(c_.vehicle.R_tr) / Par<T>(c_.vehicle.i_d);
  JerkFilterRhs(a_v, x[ijerk_], x[ijerk_ + 1], &xdot[ijerk_], &xdot[ijerk_ + 1]);
  xdot[ijerk2_] = x[ijerk_ + 1] * x[ijerk_ + 1];

  if constexpr (std::is_same_v<T, double>) {
    if (memo) {
      std::copy(T_c, T_c + na, memo->T_c);
      std::copy(F_n, F_n + na, memo->F_n);
      std::copy(slip, slip + na, memo->slip);
      std::copy(cmd, cmd + na, memo->cmd);
    }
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
    // The raw jerk from the state derivative: J_v ω̈_v = Ṫ_v − T_L'(ω_v) ω̇_v,
    // Ṫ_v = k_v Δω + c_v Δω̇ (A.29–A.31). It steps (and a_v's steps make it a Dirac pulse) at
    // a lock or break-away: the shift metrics use the filtered jerk instead.
    const double h = 1e-6 * std::max(1.0, std::abs(ValueOf(omega_v)));
    const T dTL = (RoadLoadTorque(vp, T(omega_v + h)) - RoadLoadTorque(vp, T(omega_v - h))) / (2 * h);
    const T T_v_dot = OutputTorqueRate<T>(xdot);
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
    r.Add("vehicle_jerk_raw_m_s3", jerk);
    r.Add("vehicle_accel_filtered_m_s2", x[ijerk_]);
    r.Add("vehicle_jerk_m_s3", x[ijerk_ + 1]);  // filtered, core/shift/jerk_filter.h
    r.Add("vehicle_jerk_sq_integral_m2_s5", x[ijerk2_]);
    r.Add("shaft_twist_rad", twist);
    r.Add("shift_phase", c(static_cast<double>(seq_.phase() + 1)));
    for (int k = 0; k < S_.rows(); ++k)
      r.Add(c_.gearbox.clutches[k].name, "_slip_rpm", T(Dot(S_, k, q, d_) / kRpm));
    if constexpr (!std::is_same_v<T, AD>) {  // rows exist on double and SensAD only
      for (int k = 0; k < na; ++k) {
        const Actuated& a = act_[k];
        a.unit->AddSignals(sig, x, {cmd[k], slip[k], F_n[k], T_c[k], a.held, a.work});
      }
    }
  }
}

template <typename T>
void PowertrainModel::Eval(double t, const T* x, T* xdot) const {
  if constexpr (std::is_same_v<T, double>) {
    // Keep what the roots need (EvalMemo): CVODE's root functions at t_n follow the
    // quadratures' evaluation at the same (t_n, y_n).
    memo_.valid = false;
    EvalImpl<double>(t, x, xdot, nullptr, nullptr, &memo_);
    std::memcpy(memo_.x, x, sizeof(double) * first_energy_);
    std::memcpy(memo_.xdot, xdot, sizeof(double) * n_);
    memo_.t = t;
    memo_.valid = true;
  } else {
    EvalImpl<T>(t, x, xdot, nullptr, nullptr);
  }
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
  for (const auto& a : act_) a.unit->StateScales(s);
  for (const auto& a : act_) s[a.work] = 1000.0;
  s[ijerk_] = 1.0;        // m/s²
  s[ijerk_ + 1] = 10.0;   // m/s³
  s[ijerk2_] = 100.0;     // m²/s⁵
}

void PowertrainModel::Roots(double t, const double* x, double* g) { RootsT<double>(t, x, g); }

template <typename T>
void PowertrainModel::RootsT(double t, const T* x, T* g) {
  using std::abs;
  constexpr bool kDouble = std::is_same_v<T, double>;
  // Stick/slip: a held clutch breaks away when λ² exceeds its capacity², a slipping one
  // sticks when d·slip falls through 0 (stick_slip law) or, with the smooth law, counts as
  // locked when slip² falls below lock_slip². λ and F_n come from an evaluation of the model
  // at (t, x): on double the one the quadratures just ran there (EvalMemo), else a new one.
  const PhaseEnd end = CurrentPhaseEnd();
  // The monitor roots need ẋ (and F_n) from the command on.
  const bool monitors = shift_active_ && seq_.commanded();
  const bool need_aux = HeldCount() > 0 || end == PhaseEnd::kOffgoingTorqueZero || monitors;
  const T* T_c = nullptr;
  const T* F_n = nullptr;
  const T* f = nullptr;    // ẋ at (t, x), when the evaluation ran
  const T* cmd = nullptr;  // each actuator's command at t, when the evaluation ran
  AuxT<T> local;
  std::vector<T> local_xdot;
  if constexpr (kDouble) {
    if (MemoHit(t, x)) {
      cmd = memo_.cmd;
    } else if (need_aux) {
      memo_.valid = false;
      scratch_xdot_.resize(n_);
      EvalImpl<double>(t, x, scratch_xdot_.data(), nullptr, nullptr, &memo_);
      std::memcpy(memo_.x, x, sizeof(double) * first_energy_);
      std::memcpy(memo_.xdot, scratch_xdot_.data(), sizeof(double) * n_);
      memo_.t = t;
      memo_.valid = true;
      cmd = memo_.cmd;
    }
    T_c = memo_.T_c;
    F_n = memo_.F_n;
    f = memo_.xdot;
  } else {
    if (need_aux) {
      local_xdot.resize(n_);
      EvalImpl<T>(t, x, local_xdot.data(), &local, nullptr);
      T_c = local.T_c.data();
      F_n = local.F_n.data();
      f = local_xdot.data();
    }
  }
  int r = 0;
  {
    // Each actuator's roots with its command at t (the controller derivatives are scratch).
    T u_dot[kMaxStates];
    const T zero0 = 0.0 * x[kOmegaE];
    for (std::size_t k = 0; k < act_.size(); ++k) {
      const Actuated& a = act_[k];
      const T c = cmd ? cmd[k]
                      : a.unit->Command(CommandContext<T>(static_cast<int>(k), t, zero0), x, u_dot);
      a.unit->Roots(x, c, g + r);
      r += a.unit->num_roots();
    }
  }
  const T zero = 0.0 * x[kOmegaE];
  // A constant as a SensAD needs the derivative layout of the seeded scope (KnownGradient): an
  // AutoDiff operand without derivatives inside an expression silently drops them (this lost
  // every lock time's dτ/dp in runs without a shift).
  const auto lock = shift_active_ ? Par<T>(c_.shift.lock_slip) : KnownGradient<T>(1.0 * kRpm, {});
  for (std::size_t k = 0; k < act_.size(); ++k) {
    const Actuated& a = act_[k];
    if (a.held) {
      const T cap = Capacity<T>(static_cast<int>(k), F_n[k]);
      g[root_act_ + k] = cap * cap - T_c[k] * T_c[k];
    } else if (a.unit->clutch_params().smooth()) {
      const T s = Dot(S_, a.clutch, x + iq_, d_);
      g[root_act_ + k] = s * s - lock * lock;
    } else {
      g[root_act_ + k] = double(a.dir) * Dot(S_, a.clutch, x + iq_, d_);
    }
  }
  if (shift_active_) {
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
    if (end == PhaseEnd::kOffgoingTorqueZero) {
      gs[1] = abs(T_c[off_]) - kOffgoingTorqueZeroNm;
    } else if (end == PhaseEnd::kOncomingSlipBelow) {
      const T s = Dot(S_, act_[on_].clutch, x + iq_, d_);
      const auto thr = Par<T>(c_.shift.slip_threshold);
      gs[1] = s * s - thr * thr;
    }
    T* gm = g + root_monitor_;
    if (monitors) {
      MonitorRootsT<T>(t, x, f, F_n[on_], gm);
    } else {
      for (int i = 0; i < kMonitorRoots; ++i) gm[i] = zero + 1.0;  // before the command
    }
  }
}

template <typename T>
T PowertrainModel::OutputTorqueRate(const T* xdot) const {
  const VehicleParams& vp = c_.vehicle;
  T omega_out_dot = 0.0 * xdot[kOmegaE];
  for (int j = 0; j < d_; ++j) omega_out_dot = omega_out_dot + r_out_(j) * xdot[iq_ + j];
  return Par<T>(vp.k_v) * xdot[itwist_] + Par<T>(vp.c_v) * (omega_out_dot - xdot[iv_]);
}

template <typename T>
void PowertrainModel::MonitorRootsT(double t, const T* x, const T* xdot, const T& F_n_on,
                                    T* g) const {
  // A root function exactly 0 over an interval would stop CVODE at every step ("root found at
  // and very near t"); a flat signal has no extremum to locate, so +0 is taken as positive.
  const auto nonzero = [](T v) { return ValueOf(v) == 0.0 ? T(v + 1e-300) : v; };
  g[0] = nonzero(OutputTorqueRate<T>(xdot));
  // Ḟ_n of the on-coming clutch in the last phase (the end phase of the metrics), by a forward
  // difference along the trajectory, (F_n(t + h, x + h f) − F_n(t, x)) / h: F_n is the
  // actuator's (any kind, through ClutchActuator). Its root lies h/2 = 5e-8 s (at t ≈ 1 s)
  // before Ḟ_n's, the same in the plain and the sensitivity runs, so the metric it locates is
  // smooth and its gradient exact; h = 1e-7 s keeps the rounding of the difference 1e-8 of
  // Ḟ_n (at h = 1e-9 s the time of a flat peak moved by 4 % of its derivative between runs).
  const int n_ph = static_cast<int>(c_.shift.phases.size());
  if (seq_.done() || seq_.phase() != n_ph - 1) {
    g[1] = T(0.0 * x[kOmegaE] + 1.0);
    return;
  }
  const double h = 1e-7 * std::max(1.0, std::abs(t));
  if constexpr (std::is_same_v<T, double>) {
    scratch_x2_.resize(n_);
    scratch_xdot2_.resize(n_);
    for (int i = 0; i < n_; ++i) scratch_x2_[i] = x[i] + h * xdot[i];
    EvalMemo at;  // F_n there (no allocation: the memo's arrays)
    EvalImpl<double>(t + h, scratch_x2_.data(), scratch_xdot2_.data(), nullptr, nullptr, &at);
    g[1] = nonzero((at.F_n[on_] - F_n_on) / h);
  } else {
    std::vector<T> x2(n_), xdot2(n_);
    for (int i = 0; i < n_; ++i) x2[i] = x[i] + h * xdot[i];
    AuxT<T> at;
    EvalImpl<T>(t + h, x2.data(), xdot2.data(), &at, nullptr);
    g[1] = nonzero(T((at.F_n[on_] - F_n_on) / h));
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
  // q⁺ = q − M⁻¹ sᵀ (s q) / (s M⁻¹ sᵀ), linear in q (so R_x is the projector; R_p = 0 unless
  // an inertia is a seeded parameter, then M(p) gives it).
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
    std::vector<T> out(d_);
    SensAD Mi[2][2];
    if (ReducedInertiaInverse(Mi)) {
      // M(p): the projection's R_p, m = M⁻¹ sᵀ / (s M⁻¹ sᵀ) with the seeded inertias.
      SensAD a_p = 0.0 * sq, m[2];
      for (int i = 0; i < d_; ++i)
        for (int j = 0; j < d_; ++j) a_p = a_p + (s(i) * s(j)) * Mi[i][j];
      for (int j = 0; j < d_; ++j) {
        m[j] = 0.0 * sq;
        for (int l = 0; l < d_; ++l) m[j] = m[j] + Mi[j][l] * s(l);
        m[j] = m[j] / a_p;
      }
      for (int j = 0; j < d_; ++j) out[j] = q[j] - m[j] * sq;
    } else {
      const Eigen::VectorXd m = Minv_ * s.transpose() / a.a;
      for (int j = 0; j < d_; ++j) out[j] = q[j] - m(j) * sq;
    }
    for (int j = 0; j < d_; ++j) q[j] = out[j];
  }
  return true;
}

bool PowertrainModel::OnRoots(double t, double* x, const int* dirs) {
  return OnRootsT<double>(t, x, dirs);
}

template <typename T>
bool PowertrainModel::OnRootsT(double t, T* x, const int* dirs) {
  memo_.valid = false;  // the modes switch
  bool changed = false;
  int r = 0;
  T u_dot[kMaxStates];
  const T zero0 = 0.0 * x[kOmegaE];
  for (std::size_t k = 0; k < act_.size(); ++k) {
    Actuated& a = act_[k];
    const T cmd = a.unit->Command(CommandContext<T>(static_cast<int>(k), t, zero0), x, u_dot);
    changed |= a.unit->OnRoots(t, x, cmd, dirs + r, &events_);
    r += a.unit->num_roots();
  }
  // The command of actuator k at t on the values of x (for its held-interface modes).
  const auto command_value = [&](int k, const double* xv) {
    double ud[kMaxStates];
    return act_[k].unit->Command(CommandContext<double>(k, t, 0.0), xv, ud);
  };
  for (std::size_t k = 0; k < act_.size(); ++k) {
    if (dirs[root_act_ + k] >= 0) continue;  // both switches are falling crossings
    const std::string& name = c_.gearbox.clutches[act_[k].clutch].name;
    if (act_[k].held) {
      // It slips in the direction of its reaction: then μ(0±) N R_cp F_n = λ (continuous).
      Aux aux;
      std::vector<double> xv(n_), xdot(n_);
      for (int i = 0; i < n_; ++i) xv[i] = ValueOf(x[i]);
      EvalImpl<double>(t, xv.data(), xdot.data(), &aux, nullptr);
      act_[k].dir = aux.T_c[k] >= 0.0 ? +1 : -1;
      act_[k].held = false;
      act_[k].unit->OnClutchHeld(false, xv.data(), command_value(static_cast<int>(k), xv.data()));
      events_.push_back({t, name, "breaks away", 0.0});
      if (static_cast<int>(k) == off_ && release_time_ < 0 && seq_.commanded()) {
        release_time_ = t;
        release_grad_ = event_dtau_;
      }
    } else if (act_[k].unit->clutch_params().smooth()) {
      // The paper's law never sticks: the first fall below lock_slip is the lock time.
      if (static_cast<int>(k) == on_ && lock_time_ < 0 && seq_.commanded()) {
        events_.push_back({t, name, "slip below lock_slip (smooth law: no stick state)", 0.0});
        lock_time_ = t;
        lock_grad_ = event_dtau_;
      }
    } else if (TryLock<T>(static_cast<int>(k), t, x)) {
      changed = true;
      std::vector<double> xv(n_);
      for (int i = 0; i < n_; ++i) xv[i] = ValueOf(x[i]);
      act_[k].unit->OnClutchHeld(true, xv.data(), command_value(static_cast<int>(k), xv.data()));
      events_.push_back({t, name, "sticks", 0.0});
      if (static_cast<int>(k) == on_ && lock_time_ < 0 && seq_.commanded()) {
        lock_time_ = t;
        lock_grad_ = event_dtau_;
      }
    } else {
      // At zero slip without the capacity to hold: the slip reverses, so does its friction.
      act_[k].dir = -act_[k].dir;
      events_.push_back({t, name, "slip reverses", 0.0});
    }
  }
  if (shift_active_) {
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
        // Each actuator with a role starts its shift commands (the dual wedge: the slope rule
        // of paper §4.1 and a bumpless start of position tracking), at phase time 0.
        const T zero = 0.0 * x[kOmegaE];
        for (std::size_t k = 0; k < act_.size(); ++k) {
          if (Role(static_cast<int>(k)) == 0) continue;
          ActuatorCommandContext<T> c0 = CommandContext<T>(static_cast<int>(k), t, zero);
          c0.tau = KnownGradient<T>(0.0, {});
          const double slip = ValueOf(Dot(S_, act_[k].clutch, x + iq_, d_));
          changed |= act_[k].unit->OnShiftCommand(c0, x, slip);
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
    OnRestart(t, xv.data());
  }
  return changed;
}

void PowertrainModel::OnBreakpoint(double t, const double* x) { OnRestart(t, x); }

bool PowertrainModel::ReducedInertiaInverse(SensAD Mi[2][2]) const {
  // M = Gᵀ diag(J_m) G + J_t r_inᵀ r_in + J_out r_outᵀ r_out (MODEL.md §4–5), on SensAD only
  // when one of its inertias is seeded; else the caller keeps the precomputed M⁻¹.
  bool seeded = IsSeeded(c_.converter.J_t) || IsSeeded(c_.J_out);
  for (const auto& m : c_.gearbox.members) seeded = seeded || IsSeeded(m.J);
  if (!seeded) return false;
  const Eigen::MatrixXd& G = kin_.member_speed_map();
  const SensAD J_t = Par<SensAD>(c_.converter.J_t), J_out = Par<SensAD>(c_.J_out);
  SensAD M[2][2];
  for (int i = 0; i < d_; ++i)
    for (int j = 0; j < d_; ++j) {
      SensAD v = J_t * (r_in_(i) * r_in_(j)) + J_out * (r_out_(i) * r_out_(j));
      for (int m = 0; m < G.rows(); ++m)
        v = v + Par<SensAD>(c_.gearbox.members[m].J) * (G(m, i) * G(m, j));
      M[i][j] = v;
    }
  if (d_ == 1) {
    Mi[0][0] = 1.0 / M[0][0];
    return true;
  }
  const SensAD det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
  Mi[0][0] = M[1][1] / det;
  Mi[0][1] = -M[0][1] / det;
  Mi[1][0] = -M[1][0] / det;
  Mi[1][1] = M[0][0] / det;
  return true;
}

void PowertrainModel::OnRestart(double t, const double* x) {
  memo_.valid = false;  // directions and actuator modes may switch
  // A slip phase's direction follows its slip at every restart (a safety net: a zero slip
  // that CVODE could not report as a crossing). Only a slip beyond the rounding of s = S q
  // counts: just after a break-away the slip is zero up to that rounding (≈ 1e-13 rad/s at
  // 400 rad/s), and following its sign flipped d at random — the friction then pushed the
  // wrong way, and the plain and sensitivity runs took different event paths (issue 20).
  for (auto& a : act_) {
    const double s = Dot(S_, a.clutch, x + iq_, d_);
    double scale = 0.0;
    for (int j = 0; j < d_; ++j) scale += std::abs(S_(a.clutch, j) * x[iq_ + j]);
    const double rounding = 1e3 * std::numeric_limits<double>::epsilon() * scale;
    if (!a.held && s * a.dir < -rounding) a.dir = s > 0.0 ? +1 : -1;
  }
  // Each actuator sees the command that is about to act, just after t (a dual wedge resting
  // on the neutral takes the slope it drives, WedgeUnit::ResetMode).
  for (std::size_t k = 0; k < act_.size(); ++k)
    act_[k].unit->OnRestart(CommandContext<double>(static_cast<int>(k), t + kJustAfter, 0.0), x);
}

void PowertrainModel::RefreshMapSlopes() {
  // Only for tables the interpolation can read (validated ones: ≥ 2 points, rows as long as
  // the axis); otherwise the slopes stay empty and the maps compute their own (as before).
  const EngineParams& e = c_.engine;
  bool engine_ok = e.speed.size() >= 2;
  for (const auto& row : e.torque) engine_ok = engine_ok && row.size() == e.speed.size();
  engine_slopes_ = engine_ok ? EngineMapSlopes(e) : std::vector<std::vector<double>>{};
  const TorqueConverterParams& cv = c_.converter;
  const bool converter_ok = cv.lambda.size() >= 2 && cv.K_factor.size() == cv.lambda.size() &&
                            cv.torque_ratio.size() == cv.lambda.size();
  converter_slopes_ = converter_ok ? ConverterTableSlopes(cv) : ConverterSlopes{};
}

std::vector<double> PowertrainModel::InitialState() {
  RefreshMapSlopes();
  std::vector<double> x(n_, 0.0);
  memo_.valid = false;
  seq_.Reset();
  lock_time_ = release_time_ = -1.0;
  for (auto& a : act_) a.held = false;
  std::vector<std::string> held = c_.held;
  if (shift_active_ && std::find(held.begin(), held.end(),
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
    zero_slip0_ = h;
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
  for (auto& a : act_) {
    a.dir = Dot(S_, a.clutch, x.data() + iq_, d_) >= 0.0 ? +1 : -1;
    // The smooth law has no stick state: a clutch listed as held only starts at zero slip.
    if (a.unit->clutch_params().smooth()) a.held = false;
  }
  for (auto& a : act_) a.unit->InitialState(x.data());
  // The jerk filter at rest on the initial acceleration (it does not feed back).
  {
    std::vector<double> xdot(n_);
    EvalImpl<double>(0.0, x.data(), xdot.data(), nullptr, nullptr);
    x[ijerk_] = xdot[iv_] * c_.vehicle.R_tr / c_.vehicle.i_d;
    x[ijerk_ + 1] = 0.0;
    // A slipping clutch that starts at exactly zero slip slips the way its slip accelerates
    // (its root d·slip is zero at t0, where CVODE does not report a crossing).
    for (auto& a : act_)
      if (!a.held && Dot(S_, a.clutch, x.data() + iq_, d_) == 0.0)
        a.dir = Dot(S_, a.clutch, xdot.data() + iq_, d_) >= 0.0 ? +1 : -1;
  }
  for (std::size_t k = 0; k < act_.size(); ++k) {
    // The held ones start their held interface with the first command (just after t0).
    double ud[kMaxStates];
    const double cmd = act_[k].unit->Command(
        CommandContext<double>(static_cast<int>(k), kJustAfter, 0.0), x.data(), ud);
    act_[k].unit->OnClutchHeld(act_[k].held, x.data(), cmd);
  }
  events_.clear();
  event_dtau_.clear();
  lock_grad_.clear();
  release_grad_.clear();
  start_grad_.assign(c_.shift.phases.size() + 1, {});
  return x;
}

// Before the shift command's switch: the sequencer is where Reset() left it (InitialState,
// so a restored model's own is right, and it holds pointers into its own calibration); the
// memo is an exact cache of (t, x) within one mode, dropped on restore.
struct PowertrainModel::RunState : ModelRunState {
  std::vector<bool> held;
  std::vector<int> dir;
  std::vector<std::shared_ptr<const ActuatorRunState>> units;
  double lock_time = -1.0, release_time = -1.0;
  int zero_slip0 = -1;
  std::vector<ModelEvent> events;
  std::vector<double> event_dtau, lock_grad, release_grad;
  std::vector<std::vector<double>> start_grad;
};

bool PowertrainModel::IsSnapshotRoot(double /*t*/, const int* dirs) const {
  return shift_active_ && !seq_.commanded() && dirs[root_shift_] > 0;  // timer root: t − t_cmd
}

std::shared_ptr<const ModelRunState> PowertrainModel::SaveRunState() const {
  if (seq_.commanded()) return nullptr;  // only before the command (RunState)
  auto s = std::make_shared<RunState>();
  for (const Actuated& a : act_) {
    s->held.push_back(a.held);
    s->dir.push_back(a.dir);
    s->units.push_back(a.unit->SaveRunState());
    if (!s->units.back()) return nullptr;
  }
  s->lock_time = lock_time_;
  s->release_time = release_time_;
  s->zero_slip0 = zero_slip0_;
  s->events = events_;
  s->event_dtau = event_dtau_;
  s->lock_grad = lock_grad_;
  s->release_grad = release_grad_;
  s->start_grad = start_grad_;
  return s;
}

void PowertrainModel::RestoreRunState(const ModelRunState& state) {
  const auto* s = dynamic_cast<const RunState*>(&state);
  if (!s || s->held.size() != act_.size() || s->start_grad.size() != start_grad_.size())
    throw std::invalid_argument("a saved powertrain run state of another structure");
  if (seq_.commanded())
    throw std::invalid_argument("a powertrain run state restores only before the shift command");
  for (std::size_t k = 0; k < act_.size(); ++k) {
    act_[k].held = s->held[k];
    act_[k].dir = s->dir[k];
    act_[k].unit->RestoreRunState(*s->units[k]);
  }
  lock_time_ = s->lock_time;
  release_time_ = s->release_time;
  zero_slip0_ = s->zero_slip0;
  events_ = s->events;
  event_dtau_ = s->event_dtau;
  lock_grad_ = s->lock_grad;
  release_grad_ = s->release_grad;
  start_grad_ = s->start_grad;
  memo_.valid = false;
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
    const int h = zero_slip0_;  // as InitialState() chose it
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
  for (const auto& a : act_) a.unit->InitialStateAD(x.data());
  std::vector<SensAD> xdot(n_, zero);
  EvalImpl<SensAD>(0.0, x.data(), xdot.data(), nullptr, nullptr);
  x[ijerk_] = xdot[iv_] * Par<SensAD>(vp.R_tr) / Par<SensAD>(vp.i_d);
  return x;
}

std::vector<SensAD> PowertrainModel::BreakpointsAD() const {
  std::vector<SensAD> b;
  for (const double& tk : c_.throttle.time) b.push_back(Par<SensAD>(tk));
  for (const auto& a : act_) a.unit->AppendBreakpointsAD(&b);
  return b;
}

std::vector<double> PowertrainModel::Breakpoints() const {
  std::vector<double> b = c_.throttle.breakpoints();
  for (const auto& a : act_) a.unit->AppendBreakpoints(&b);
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

template <typename T>
void PowertrainModel::SignalsT(double t, const T* x, std::vector<T>* values,
                               std::vector<T>* xdot) const {
  values->clear();
  values->reserve(96);
  xdot->resize(n_);
  SignalRow<T> row(values);
  EvalImpl<T>(t, x, xdot->data(), nullptr, &row);
}
template void PowertrainModel::SignalsT<double>(double, const double*, std::vector<double>*,
                                                std::vector<double>*) const;
template void PowertrainModel::SignalsT<SensAD>(double, const SensAD*, std::vector<SensAD>*,
                                                std::vector<SensAD>*) const;

std::vector<std::pair<std::string, int>> PowertrainModel::FinalStateMetrics() const {
  std::vector<std::pair<std::string, int>> m;
  for (const auto& a : act_) a.unit->AppendFinalStateMetrics(a.work, &m);
  return m;
}

std::vector<Metric> PowertrainModel::FinalMetrics(const double* x) const {
  std::vector<Metric> m;
  for (const auto& a : act_) a.unit->AppendFinalMetrics(x, a.work, &m);
  m.push_back({"gearbox.dof", static_cast<double>(d_)});
  return m;
}

ShiftTimeline PowertrainModel::timeline() const {
  ShiftTimeline tl;
  if (!shift_active_) return tl;
  tl.active = true;
  tl.oncoming = c_.gearbox.clutches[act_[on_].clutch].name;
  tl.offgoing = c_.gearbox.clutches[act_[off_].clutch].name;
  tl.command_time = c_.shift.command_time;
  for (const auto& p : c_.shift.phases) tl.phase_names.push_back(p.name);
  tl.phase_starts = seq_.phase_starts();
  tl.lock_time = lock_time_;
  tl.release_time = release_time_;
  tl.oncoming_slope = act_[on_].unit->commanded_slope();
  return tl;
}

}  // namespace wedgeshift
