#include "core/driveline/driveline_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/autodiff.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/shift/jerk_filter.h"
#include "core/sim/hydraulic_actuator.h"
#include "core/sim/wedge_actuator.h"
#include "core/sim/signal_row.h"

namespace wedgeshift {
namespace {

// Relative margin on the static capacity: a reaction within cap · (1 + kCapTol) holds (the
// reaction at a located break-away root is the capacity to round-off).
constexpr double kCapTol = 1e-9;

const char* ModeWord(int mode) {
  switch (mode) {
    case DrivelineModel::kBackward: return "backward";
    case DrivelineModel::kStuck: return "stuck";
    case DrivelineModel::kForward: return "forward";
    default: return "free";
  }
}

}  // namespace

namespace {
const DrivelineConfig& Validated(const DrivelineConfig& config, const std::string& where) {
  config.Validate(where);
  return config;
}
}  // namespace

DrivelineModel::DrivelineModel(const DrivelineConfig& config_in, const std::string& where)
    : config_(Validated(config_in, where).WithComponentElements()) {
  const DrivelineConfig& config = config_;
  n_ = static_cast<int>(config.members.size());
  nc_ = static_cast<int>(config.clutches.size());
  ne_ = static_cast<int>(config.engines.size());
  ncv_ = static_cast<int>(config.converters.size());
  nv_ = static_cast<int>(config.vehicles.size());
  if (nc_ > 63)
    throw InputError(where + ".clutches: " + std::to_string(nc_) +
                     " clutches; allowed: at most 63");
  for (const DrivelineClutch& c : config.clutches)
    clutch_ref_.push_back({config.MemberIndex(c.a, where), config.MemberIndex(c.b, where)});
  for (const DrivelineShaft& s : config.shafts)
    shaft_ref_.push_back({config.MemberIndex(s.a, where), config.MemberIndex(s.b, where)});
  for (const DrivelineTorque& tq : config.torques)
    torque_member_.push_back(config.MemberIndex(tq.member, where));
  for (const DrivelineEngine& e : config.engines)
    engine_member_.push_back(config.MemberIndex(e.member, where));
  for (const DrivelineConverter& c : config.converters)
    converter_ref_.push_back({config.MemberIndex(c.pump, where),
                              config.MemberIndex(c.turbine, where)});
  for (const DrivelineVehicle& v : config.vehicles)
    vehicle_member_.push_back(config.MemberIndex(v.member, where));
  for (int k = 0; k < nc_; ++k) locked_.push_back(config.IsLocked(k));
  // Actuators: dynamic states after the members, controller states after those, energy
  // integrals after the other quadratures (sizes first, then the places).
  for (const HydraulicActuatorSlot& h : config.hydraulic_actuators)
    act_.push_back(std::make_unique<HydraulicActuator>(h));
  for (std::size_t i = 0; i < config.wedge_actuators.size(); ++i)
    act_.push_back(std::make_unique<WedgeActuator>(
        config.wedge_actuators[i], where + ".wedge_actuators[" + std::to_string(i) + "]"));
  for (int k = 0; k < nc_; ++k) act_of_.push_back(config.ActuatorOf(k));
  for (const auto& a : act_) {
    act_root_.push_back(4 * nc_ + nar_);
    nas_ += a->num_states();
    ncs_ += a->num_controller_states();
    nes_ += a->num_energy_states();
    nar_ += a->num_roots();
  }
  if (config.shift.active()) {  // validated: the vehicle exists
    while (config.vehicles[++jerk_vehicle_].name != config.shift.vehicle) {}
    nj_ = 2;
    njq_ = 1;
  }
  int st = actuator_state_index(), ctl = st + nas_,
      en = q0() + nc_ + 2 + num_components() + njq_;
  for (const auto& a : act_) {
    act_ctl_.push_back(ctl);
    a->Place({st, ctl, en});
    st += a->num_states();
    ctl += a->num_controller_states();
    en += a->num_energy_states();
  }
  for (int k = 0; k < nc_; ++k) mode_.push_back(locked_[k] ? kStuck : kFree);
  root_shift_ = 4 * nc_ + nar_;
  const DrivelineShift& sh = config.shift;
  if (sh.sequenced()) {  // validated: both clutches exist and have an actuator
    for (int k = 0; k < nc_; ++k) {
      if (config.clutches[k].name == sh.oncoming) on_clutch_ = k;
      if (config.clutches[k].name == sh.offgoing) off_clutch_ = k;
    }
    on_act_ = act_of_[on_clutch_];
    off_act_ = act_of_[off_clutch_];
    seq_ = ShiftSequencer(&sh.calibration);
    sequenced_ = true;
    current_control_ = sh.calibration.control == "current";
    for (const ShiftPhase& ph : sh.calibration.phases)
      phase_end_.push_back(ph.end_when == "offgoing_torque_zero"  ? PhaseEnd::kOffgoingTorqueZero
                           : ph.end_when == "oncoming_slip_below" ? PhaseEnd::kOncomingSlipBelow
                                                                  : PhaseEnd::kDuration);
  }
}

int DrivelineModel::Role(int a) const {
  if (!sequenced_) return 0;
  return a == on_act_ ? +1 : a == off_act_ ? -1 : 0;
}

template <typename T>
ActuatorCommandContext<T> DrivelineModel::Context(int a, double t, const T* x) const {
  ActuatorCommandContext<T> c;
  c.t = t;
  c.zero = 0.0 * x[n_];
  c.shift = &config_.shift.calibration;
  c.current_control = current_control_;
  const int role = Role(a);
  if (role != 0 && seq_.commanded()) {  // before the command: the slot's own profile
    c.role = role;
    c.phase = &seq_.command_phase();
    c.tau = seq_.PhaseTime(t);
  }
  return c;
}

template <typename T>
void DrivelineModel::ActuatorForces(double t, const T* x, T* F_n, T* xdot) const {
  const T* w = x + n_;
  for (int k = 0; k < nc_; ++k) {
    const int a = act_of_[k];
    if (a < 0) continue;
    const MemberRef r = clutch_ref_[k];
    const T slip = r.b >= 0 ? T(w[r.a] - w[r.b]) : T(w[r.a]);
    // ξ and the other controller states sit at the actuator's first controller state (a
    // dual wedge's tracking integral, written only in a sequenced shift's position control).
    const T cmd = act_[a]->Command(Context<T>(a, t, x), x, xdot + act_ctl_[a]);
    // A stuck clutch holds its plate: a dual wedge's block then slides or sticks on a plate at
    // rest (its held interface, MODEL.md §3), which needs no value of the reaction (a non-null
    // pointer says "held"); a piston's F_n depends on its own states only.
    const T no_reaction = 0.0 * slip;
    F_n[a] = act_[a]->Dynamics(x, cmd, slip, mode_[k] == kStuck ? &no_reaction : nullptr, xdot);
  }
}

double DrivelineModel::Command(int a, double t, const double* x) const {
  std::vector<double> u_dot(std::max(1, ncs_));
  return act_[a]->Command(Context<double>(a, t, x), x, u_dot.data());
}

double DrivelineModel::Fn(int k, double t, const double* x) const {
  const int a = act_of_[k];
  if (a < 0) return config_.clutches[k].fn(t);
  std::vector<double> F(act_.size()), xdot(size());
  ActuatorForces<double>(t, x, F.data(), xdot.data());
  return F[a];
}

std::uint64_t DrivelineModel::StuckMask() const {
  std::uint64_t m = 0;
  for (int k = 0; k < nc_; ++k)
    if (mode_[k] == kStuck) m |= std::uint64_t(1) << k;
  return m;
}

const DrivelineKinematics& DrivelineModel::KinFor(std::uint64_t mask) const {
  auto it = kin_.find(mask);
  if (it != kin_.end()) return it->second;
  std::vector<bool> stuck(nc_);
  for (int k = 0; k < nc_; ++k) stuck[k] = (mask >> k) & 1;
  return kin_.emplace(mask, DrivelineKinematics::Build(config_, stuck)).first->second;
}

const DrivelineKinematics& DrivelineModel::Kin() const { return KinFor(StuckMask()); }

double DrivelineModel::Capacity(int k, double t, const double* x) const {
  const DrivelineClutch& c = config_.clutches[k];
  return c.friction.StaticMu() * c.cgeo * Fn(k, t, x);
}

double DrivelineModel::Slip(int k, const double* x) const {
  const double* w = x + n_;
  return w[clutch_ref_[k].a] - (clutch_ref_[k].b >= 0 ? w[clutch_ref_[k].b] : 0.0);
}

template <typename T>
void DrivelineModel::Torques(double t, const T* x, T* tau, T* clutch_T, T* power,
                             T* xdot) const {
  const T* phi = x;
  const T* w = x + n_;
  std::vector<T> F_act(act_.size());
  if (!act_.empty()) {
    std::vector<T> scratch;
    if (!xdot) scratch.resize(size());
    ActuatorForces<T>(t, x, F_act.data(), xdot ? xdot : scratch.data());
  }
  for (int i = 0; i < n_; ++i) tau[i] = T(0.0) + 0.0 * w[i];
  for (std::size_t j = 0; j < torque_member_.size(); ++j)
    tau[torque_member_[j]] += config_.torques[j].torque(t);
  // The components (driveline_sources.h), through the powertrain's own models.
  int q = 0;
  for (int j = 0; j < ne_; ++j, ++q) {
    const DrivelineEngine& e = config_.engines[j];
    const int m = engine_member_[j];
    const T throttle = T(e.throttle(t)) + 0.0 * w[m];
    const T T_e = EngineTorque(e.data, w[m], throttle);  // eq A.1
    tau[m] += T_e;
    if (power) power[q] = T_e * w[m];
  }
  for (int j = 0; j < ncv_; ++j, ++q) {
    const MemberRef r = converter_ref_[j];
    const ConverterTorques<T> tc = TorqueConverter(config_.converters[j].data, w[r.a], w[r.b]);
    tau[r.a] -= tc.T_p;  // eqs A.2–A.4: the pump absorbs T_p, the turbine delivers T_t
    tau[r.b] += tc.T_t;
    if (power) power[q] = tc.T_p * w[r.a] - tc.T_t * w[r.b];
  }
  for (int j = 0; j < nv_; ++j, ++q) {
    const int m = vehicle_member_[j];
    const T T_L = RoadLoadTorque(config_.vehicles[j].data, w[m]);  // eq A.30
    tau[m] -= T_L;
    if (power) power[q] = -T_L * w[m];
  }
  for (std::size_t j = 0; j < shaft_ref_.size(); ++j) {
    const DrivelineShaft& s = config_.shafts[j];
    const MemberRef r = shaft_ref_[j];
    const T dphi = r.b >= 0 ? T(phi[r.a] - phi[r.b]) : T(phi[r.a]);
    const T dw = r.b >= 0 ? T(w[r.a] - w[r.b]) : T(w[r.a]);
    const T Ts = s.c * (dphi - s.phi_rel0) + s.d * dw;
    tau[r.a] -= Ts;
    if (r.b >= 0) tau[r.b] += Ts;
  }
  for (int k = 0; k < nc_; ++k) {
    clutch_T[k] = T(0.0);
    const int md = mode_[k];
    if (md != kForward && md != kBackward) continue;
    const DrivelineClutch& c = config_.clutches[k];
    const MemberRef r = clutch_ref_[k];
    const T slip = r.b >= 0 ? T(w[r.a] - w[r.b]) : T(w[r.a]);
    const double dir = md;
    // MSL's table_signs: μ read at dir · slip (≥ 0 in the mode, a few ulps below at a root).
    const T F_n = act_of_[k] >= 0 ? F_act[act_of_[k]] : T(c.fn(t)) + 0.0 * slip;
    const T Tc = dir * c.friction.Mu(T(dir * slip)) * (c.cgeo * F_n);
    clutch_T[k] = Tc;
    tau[r.a] -= Tc;
    if (r.b >= 0) tau[r.b] += Tc;
  }
}

template <typename T>
void DrivelineModel::Eval(double t, const T* x, T* xdot) const {
  std::vector<T> tau(n_), clutch_T(nc_), power(num_components());
  Torques<T>(t, x, tau.data(), clutch_T.data(), power.data(), xdot);
  const Eigen::MatrixXd& P = Kin().acceleration_map();
  const T* w = x + n_;
  for (int i = 0; i < n_; ++i) {
    xdot[kPhi + i] = w[i];
    T acc = T(0.0) + 0.0 * w[i];
    for (int j = 0; j < n_; ++j)
      if (P(i, j) != 0.0) acc += P(i, j) * tau[j];
    xdot[n_ + i] = acc;
  }
  for (int k = 0; k < nc_; ++k) {
    const MemberRef r = clutch_ref_[k];
    const T slip = r.b >= 0 ? T(w[r.a] - w[r.b]) : T(w[r.a]);
    xdot[friction_work_index(k)] = clutch_T[k] * slip;
  }
  T ext = T(0.0);
  for (std::size_t j = 0; j < torque_member_.size(); ++j)
    ext += config_.torques[j].torque(t) * w[torque_member_[j]];
  xdot[external_work_index()] = ext;
  T damp = T(0.0);
  for (std::size_t j = 0; j < shaft_ref_.size(); ++j) {
    const MemberRef r = shaft_ref_[j];
    const T dw = r.b >= 0 ? T(w[r.a] - w[r.b]) : T(w[r.a]);
    damp += config_.shafts[j].d * dw * dw;
  }
  xdot[damping_loss_index()] = damp;
  for (int j = 0; j < num_components(); ++j) xdot[component_index(j)] = power[j];
  if (nj_ > 0) {
    // The shift-quality jerk: the vehicle's acceleration (eq A.30, a_v = ω̇_v R_tr / i_d)
    // through the powertrain's filter (core/shift/jerk_filter.h); the jerk is a state, its
    // square a quadrature. It does not feed back.
    const VehicleParams& p = config_.vehicles[jerk_vehicle_].data;
    const T a_v = xdot[n_ + vehicle_member_[jerk_vehicle_]] * (p.R_tr / p.i_d);
    const int ij = jerk_index();
    JerkFilterRhs(a_v, x[ij], x[ij + 1], &xdot[ij], &xdot[ij + 1]);
    xdot[jerk_sq_index()] = x[ij + 1] * x[ij + 1];
  }
}

template void DrivelineModel::Eval<double>(double, const double*, double*) const;
template void DrivelineModel::Eval<AD>(double, const AD*, AD*) const;

void DrivelineModel::StateScales(double* scale) const {
  for (int i = 0; i < size(); ++i) scale[i] = 1.0;
  for (const auto& a : act_) a->StateScales(scale);
  if (nj_ > 0) {  // as the powertrain's (PowertrainModel::StateScales)
    scale[jerk_index()] = 1.0;       // m/s²
    scale[jerk_index() + 1] = 10.0;  // m/s³
    scale[jerk_sq_index()] = 100.0;  // m²/s⁵
  }
}

std::vector<double> DrivelineModel::ClutchTorques(double t, const double* x) const {
  std::vector<double> tau(n_), T(nc_);
  Torques<double>(t, x, tau.data(), T.data());
  const DrivelineKinematics& kin = Kin();
  if (!kin.stuck_clutches().empty()) {
    const Eigen::VectorXd r =
        kin.reaction_map() * Eigen::Map<const Eigen::VectorXd>(tau.data(), n_);
    for (std::size_t i = 0; i < kin.stuck_clutches().size(); ++i)
      T[kin.stuck_clutches()[i]] = r(static_cast<int>(i));
  }
  return T;
}

void DrivelineModel::Roots(double t, const double* x, double* g) {
  const std::vector<double> T = ClutchTorques(t, x);
  double wmax = 1.0;
  for (int i = 0; i < n_; ++i) wmax = std::max(wmax, std::abs(x[n_ + i]));
  const double slip_delta = 1e-10 * wmax;
  for (int k = 0; k < nc_; ++k) {
    if (locked_[k]) {  // rigid: no event of its own
      for (int i = 0; i < 4; ++i) g[4 * k + i] = 1.0;
      continue;
    }
    const int md = mode_[k];
    // dir · slip: positive while it slips its way; only a falling crossing is a lock attempt
    // (OnRoots). Just after a break-away the slip is zero up to the rounding of the
    // projection (≈ 1e-13 rad/s) and of either sign: a root on the slip itself saw it "cross"
    // at once and re-locked the clutch, which then held past its capacity (seen on the
    // off-going CB1R of the paper's 1->2; the powertrain's root is d · slip for the same
    // reason, PowertrainModel::RootsT).
    // The root is offset by δ = 1e-10 max(1, max|ω|), Resolve's zero-slip tolerance: the
    // slip grows from the rounding only as t² after a break-away near the capacity, and a root
    // on dir · slip itself crossed and re-crossed zero in that noise, each crossing a CVODE
    // root return (seen: the 5->6's C35R, 200000 steps within 1e-8 s).
    g[4 * k + 0] = (md == kForward || md == kBackward) ? md * Slip(k, x) + slip_delta : 1.0;
    const double cap = Capacity(k, t, x);
    g[4 * k + 1] = md == kStuck ? cap - T[k] : 1.0;
    g[4 * k + 2] = md == kStuck ? cap + T[k] : 1.0;
    g[4 * k + 3] = Fn(k, t, x);
  }
  for (std::size_t a = 0; a < act_.size(); ++a)
    act_[a]->Roots(x, Command(static_cast<int>(a), t, x), g + act_root_[a]);
  if (sequenced_) {
    // The sequencer's phase timer and kink roots, and the phase's end condition as the
    // powertrain's (PowertrainModel::RootsT): the off-going torque (its reaction while stuck)
    // falling to kOffgoingTorqueZeroNm, or the on-coming slip below slip_threshold.
    double* gs = g + root_shift_;
    seq_.Roots(t, gs);
    const PhaseEnd end = !seq_.commanded() || seq_.done() ? PhaseEnd::kDuration
                                                          : phase_end_[seq_.phase()];
    if (end == PhaseEnd::kOffgoingTorqueZero) {
      gs[1] = std::abs(T[off_clutch_]) - kOffgoingTorqueZeroNm;
    } else if (end == PhaseEnd::kOncomingSlipBelow) {
      const double s = Slip(on_clutch_, x), thr = config_.shift.calibration.slip_threshold;
      gs[1] = s * s - thr * thr;
    }
    // The monitors, from the command on, as the powertrain's (PowertrainModel::MonitorRootsT,
    // the same formulas): Ṫ_v of the shift vehicle's shaft (eq A.31, linear in x: the shaft
    // law applied to ẋ), and in the last phase the forward difference of the on-coming F_n
    // along the trajectory, h = 1e-7 s × max(1, t). +0 counts as positive.
    double* gm = gs + kShiftRoots;
    gm[0] = gm[1] = 1.0;
    if (seq_.commanded()) {
      const auto nonzero = [](double v) { return v == 0.0 ? v + 1e-300 : v; };
      monitor_xdot_.resize(size());
      Eval(t, x, monitor_xdot_.data());
      const double* f = monitor_xdot_.data();
      const VehicleParams& p = config_.vehicles[jerk_vehicle_].data;
      const MemberRef r = shaft_ref_[shaft_ref_.size() - nv_ + jerk_vehicle_];
      gm[0] = nonzero(ShaftTorque(p, f[r.a] - f[r.b], f[n_ + r.a] - f[n_ + r.b]));
      const int n_ph = static_cast<int>(config_.shift.calibration.phases.size());
      if (!seq_.done() && seq_.phase() == n_ph - 1) {
        const double h = 1e-7 * std::max(1.0, std::abs(t));
        monitor_x2_.resize(size());
        for (int i = 0; i < size(); ++i) monitor_x2_[i] = x[i] + h * f[i];
        gm[1] = nonzero((Fn(on_clutch_, t + h, monitor_x2_.data()) - Fn(on_clutch_, t, x)) / h);
      }
    }
  }
}

bool DrivelineModel::Resolve(double t, const double* x, double* x_out,
                             const std::vector<bool>& slip_zero,
                             const std::vector<bool>& break_away) {
  const double te = t + kJustAfter;  // the inputs about to act (a step at t included)
  const std::vector<int> old = mode_;
  double wmax = 1.0;
  for (int i = 0; i < n_; ++i) wmax = std::max(wmax, std::abs(x[n_ + i]));
  const double zero_tol = 1e-10 * wmax;
  std::vector<bool> candidate(nc_, false), forced(nc_, false);
  // An actuator's F_n is a state function that may sit at exactly 0 at its own event (a
  // piston landing on the pack: F_n = k_pack (s − s_fill) from 0). Whether the clutch is
  // engaged is read a moment ahead, x + kJustAfter ẋ: so a piston that has just touched
  // engages, and one that has just lifted off is free.
  std::vector<double> x_ahead;
  if (!act_.empty()) {
    x_ahead.assign(x, x + size());
    std::vector<double> xdot(size());
    Eval<double>(t, x, xdot.data());
    for (int i = 0; i < size(); ++i) x_ahead[i] += kJustAfter * xdot[i];
  }
  for (int k = 0; k < nc_; ++k) {
    if (locked_[k]) {
      candidate[k] = true;
      continue;
    }
    if (!(Fn(k, te, act_of_[k] >= 0 ? x_ahead.data() : x) > 0.0)) {
      mode_[k] = kFree;
      continue;
    }
    const double s = Slip(k, x);
    if (old[k] == kFree) {
      if (std::abs(s) > zero_tol) mode_[k] = s > 0 ? kForward : kBackward;
      else candidate[k] = true;
    } else if (old[k] == kStuck) {
      candidate[k] = true;
      forced[k] = break_away[k];
    } else if (slip_zero[k]) {
      candidate[k] = true;
    }
  }
  // Project the speeds on every candidate's zero slip (all are at zero to the root's
  // accuracy), keeping momentum; the few ulps of relative kinetic energy go to lock_loss_.
  std::vector<double> xp(x, x + size());
  std::uint64_t cmask = 0;
  for (int k = 0; k < nc_; ++k)
    if (candidate[k]) cmask |= std::uint64_t(1) << k;
  bool changed = false;
  if (x_out && cmask != 0) {
    const double ke0 = KineticEnergy(x);
    const Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(x + n_, n_);
    const Eigen::VectorXd wp = KinFor(cmask).projection() * w;
    for (int i = 0; i < n_; ++i) xp[n_ + i] = wp(i);
    lock_loss_ += ke0 - KineticEnergy(xp.data());
    changed = true;
  }
  // Release the worst over-loaded candidate until the rest hold.
  for (int k = 0; k < nc_; ++k)
    if (candidate[k]) mode_[k] = kStuck;
  while (true) {
    const std::vector<double> T = ClutchTorques(te, xp.data());
    int worst = -1;
    double worst_ratio = 1.0 + kCapTol;
    for (int k = 0; k < nc_; ++k) {
      if (mode_[k] != kStuck || locked_[k]) continue;
      const double cap = Capacity(k, te, xp.data());
      const double ratio = forced[k] ? std::numeric_limits<double>::infinity()
                                     : std::abs(T[k]) / std::max(cap, 1e-300);
      if (ratio > worst_ratio && std::abs(T[k]) > 0.0) {
        worst_ratio = ratio;
        worst = k;
      }
    }
    if (worst < 0) break;
    mode_[worst] = T[worst] > 0 ? kForward : kBackward;
    forced[worst] = false;
  }
  if (x_out && changed) std::copy(xp.begin(), xp.end(), x_out);
  const std::vector<double> T = ClutchTorques(te, xp.data());
  for (int k = 0; k < nc_; ++k) {
    if (mode_[k] == old[k]) continue;
    std::string what;
    if (mode_[k] == kFree) what = "free";
    else if (old[k] == kFree) what = std::string("engage ") + ModeWord(mode_[k]);
    else if (mode_[k] == kStuck) what = "lock";
    else if (old[k] == kStuck) what = std::string("break-away ") + ModeWord(mode_[k]);
    else what = std::string("reverse ") + ModeWord(mode_[k]);
    events_.push_back({t, config_.clutches[k].name, what, T[k]});
    // The actuator learns when its clutch starts or stops holding (a dual wedge's block
    // starts its held interface, WedgeUnit; a piston ignores it).
    const int a = act_of_[k];
    if (a >= 0 && (mode_[k] == kStuck) != (old[k] == kStuck)) {
      const double* xs = xp.data();
      act_[a]->OnClutchHeld(mode_[k] == kStuck, xs, Command(a, te, xs));
    }
  }
  return changed;
}

bool DrivelineModel::OnRoots(double t, double* x, const int* dirs) {
  std::vector<bool> slip_zero(nc_, false), brk(nc_, false);
  for (int k = 0; k < nc_; ++k) {
    slip_zero[k] = dirs[4 * k] < 0;  // dir · slip fell to 0 (Roots)
    brk[k] = dirs[4 * k + 1] != 0 || dirs[4 * k + 2] != 0;
  }
  // The actuators' own switches first (their F_n may change mode), then the clutches'.
  bool changed = false;
  for (std::size_t a = 0; a < act_.size(); ++a)
    changed |= act_[a]->OnRoots(t, x, Command(static_cast<int>(a), t, x),
                                dirs + act_root_[a], &events_);
  changed = Resolve(t, x, x, slip_zero, brk) || changed;
  if (sequenced_) {
    // ds[2], a kink of the phase's command profiles, needs nothing: stopping on it is the
    // point (the integrator restarts after every root).
    const int* ds = dirs + root_shift_;
    if (ds[0] > 0 || ds[1] < 0) changed = AdvanceShift(t, x, ds[1] < 0) || changed;
  }
  RestartActuators(t, x);
  return changed;
}

bool DrivelineModel::AdvanceShift(double t, double* x, bool condition) {
  // The powertrain's step (PowertrainModel::OnRootsT), on the driveline's actuators.
  const ShiftCalibration& cal = config_.shift.calibration;
  const bool was_commanded = seq_.commanded();
  seq_.Advance(t);
  for (int i : seq_.skipped())  // zero-length phases (ShiftSequencer::Advance)
    events_.push_back({t, "shift", "phase skipped (duration_s = 0): " + cal.phases[i].name, 0.0});
  bool changed = false;
  if (!was_commanded) {
    // Each actuator with a role starts its shift commands at phase time 0 (the dual wedge:
    // the slope rule of paper §4.1 on its clutch's slip now, a bumpless tracking start).
    for (int a : {on_act_, off_act_}) {
      ActuatorCommandContext<double> c0 = Context<double>(a, t, x);
      c0.tau = 0.0;
      const int k = a == on_act_ ? on_clutch_ : off_clutch_;
      changed = act_[a]->OnShiftCommand(c0, x, Slip(k, x)) || changed;
    }
  }
  const std::string what = seq_.done() ? std::string("shift phases done")
                                       : "phase starts: " + seq_.command_phase().name;
  events_.push_back({t, "shift", what, condition ? 1.0 : 0.0});
  return changed;
}

ShiftTimeline DrivelineModel::timeline() const {
  const DrivelineShift& sh = config_.shift;
  int k = 0;
  while (k < nc_ && config_.clutches[k].name != sh.oncoming) ++k;
  ShiftTimeline tl = DrivelineShiftTimeline(sh, events_, k < nc_ && mode_[k] == kStuck);
  if (sequenced_) {
    for (const ShiftPhase& p : sh.calibration.phases) tl.phase_names.push_back(p.name);
    tl.phase_starts = seq_.phase_starts();
    tl.oncoming_slope = act_[on_act_]->commanded_slope();
  }
  return tl;
}

void DrivelineModel::RestartActuators(double t, const double* x) {
  // Each actuator sees the command about to act, just after t (a dual wedge resting on the
  // neutral takes the slope it drives, WedgeUnit::ResetMode), as the powertrain's OnRestart.
  for (std::size_t a = 0; a < act_.size(); ++a)
    act_[a]->OnRestart(Context<double>(static_cast<int>(a), t + kJustAfter, x), x);
}

void DrivelineModel::OnBreakpoint(double t, const double* x) {
  Resolve(t, x, nullptr, std::vector<bool>(nc_, false), std::vector<bool>(nc_, false));
  RestartActuators(t, x);
}

std::vector<double> DrivelineModel::InitialState() {
  std::vector<double> x(size(), 0.0);
  for (int i = 0; i < n_; ++i) {
    x[kPhi + i] = config_.members[i].phi0;
    x[n_ + i] = config_.members[i].w0;
  }
  for (const auto& a : act_) a->InitialState(x.data());
  // The locked clutches are stuck from the start: Resolve's look-ahead (an actuated clutch's
  // F_n a moment ahead) evaluates the model in these modes, and with a locked clutch free a
  // motion of massless members would have no inertia.
  for (int k = 0; k < nc_; ++k) mode_[k] = locked_[k] ? kStuck : kFree;
  events_.clear();
  lock_loss_ = 0.0;
  seq_.Reset();
  const std::vector<bool> none(nc_, false);
  Resolve(0.0, x.data(), x.data(), none, none);
  // Every actuator starts its clutch's held state with the first command (just after t0).
  for (int k = 0; k < nc_; ++k)
    if (act_of_[k] >= 0)
      act_[act_of_[k]]->OnClutchHeld(mode_[k] == kStuck, x.data(),
                                     Command(act_of_[k], kJustAfter, x.data()));
  RestartActuators(0.0, x.data());
  if (nj_ > 0) {
    // The jerk filter at rest on the initial acceleration (the powertrain's start).
    std::vector<double> xdot(size());
    Eval<double>(0.0, x.data(), xdot.data());
    const VehicleParams& p = config_.vehicles[jerk_vehicle_].data;
    x[jerk_index()] = xdot[n_ + vehicle_member_[jerk_vehicle_]] * p.R_tr / p.i_d;
    x[jerk_index() + 1] = 0.0;
  }
  // The initial modes are the start, not events.
  events_.clear();
  lock_loss_ = 0.0;
  x0_ = x;
  return x;
}

std::vector<double> DrivelineModel::Breakpoints() const {
  std::vector<double> bp;
  for (const DrivelineClutch& c : config_.clutches)
    for (double t : c.fn.Breakpoints()) bp.push_back(t);
  for (const DrivelineTorque& tq : config_.torques)
    for (double t : tq.torque.Breakpoints()) bp.push_back(t);
  for (const DrivelineEngine& e : config_.engines)
    if (e.throttle.time.size() > 1)
      for (double t : e.throttle.breakpoints()) bp.push_back(t);
  for (const auto& a : act_) a->AppendBreakpoints(&bp);
  std::sort(bp.begin(), bp.end());
  bp.erase(std::unique(bp.begin(), bp.end()), bp.end());
  return bp;
}

std::vector<std::string> DrivelineModel::SignalNames() const {
  std::vector<std::string> names{"time_s"};
  for (const DrivelineMember& m : config_.members) names.push_back(m.name + "_w_rad_s");
  for (const DrivelineClutch& c : config_.clutches) {
    names.push_back(c.name + "_mode");
    names.push_back(c.name + "_slip_rad_s");
    names.push_back(c.name + "_torque_Nm");
    names.push_back(c.name + "_fn_N");
  }
  for (const DrivelineEngine& e : config_.engines) names.push_back(e.name + "_torque_Nm");
  for (const DrivelineConverter& c : config_.converters) {
    names.push_back(c.name + "_pump_torque_Nm");
    names.push_back(c.name + "_turbine_torque_Nm");
  }
  for (const DrivelineVehicle& v : config_.vehicles) {
    names.push_back(v.name + "_shaft_torque_Nm");
    names.push_back(v.name + "_road_load_Nm");
    names.push_back(v.name + "_speed_kmh");
    names.push_back(v.name + "_accel_m_s2");
  }
  if (nj_ > 0) {  // the shift vehicle's filtered acceleration and jerk (jerk_filter.h)
    const std::string& v = config_.vehicles[jerk_vehicle_].name;
    names.push_back(v + "_accel_filtered_m_s2");
    names.push_back(v + "_jerk_m_s3");
    names.push_back(v + "_jerk_sq_integral_m2_s5");
  }
  if (sequenced_) names.push_back("shift_phase");  // 0 before the command, then 1, 2, …
  // The actuators' own columns (their names come with the values, SignalRow).
  const std::vector<double> x(x0_.empty() ? std::vector<double>(size(), 0.0) : x0_);
  std::vector<double> values;
  SignalRow<double> row(&values, &names);
  for (int k = 0; k < nc_; ++k)
    if (act_of_[k] >= 0)
      act_[act_of_[k]]->AddSignals(&row, x.data(), {0.0, 0.0, 0.0, 0.0, false,
                                                    friction_work_index(k)});
  return names;
}

std::vector<double> DrivelineModel::Signals(double t, const double* x) const {
  std::vector<double> row{t};
  row.reserve(1 + n_ + 4 * nc_);
  for (int i = 0; i < n_; ++i) row.push_back(x[n_ + i]);
  const std::vector<double> T = ClutchTorques(t, x);
  for (int k = 0; k < nc_; ++k) {
    row.push_back(mode_[k]);
    row.push_back(Slip(k, x));
    row.push_back(T[k]);
    row.push_back(std::max(0.0, Fn(k, t, x)));
  }
  const double* w = x + n_;
  for (int j = 0; j < ne_; ++j) {
    const DrivelineEngine& e = config_.engines[j];
    row.push_back(EngineTorque(e.data, w[engine_member_[j]], e.throttle(t)));
  }
  for (int j = 0; j < ncv_; ++j) {
    const MemberRef r = converter_ref_[j];
    const ConverterTorques<double> tc =
        TorqueConverter(config_.converters[j].data, w[r.a], w[r.b]);
    row.push_back(tc.T_p);
    row.push_back(tc.T_t);
  }
  const std::size_t first_vehicle_shaft = shaft_ref_.size() - nv_;
  // The vehicles' accelerations a_v = ω̇_v R_tr / i_d from the model's own ω̇ (eq A.30 with
  // everything else on the member), not a difference of sampled speeds: the shift metrics'
  // jerk differences it once (driveline_shift.h).
  std::vector<double> xdot;
  if (nv_ > 0) {
    xdot.assign(size(), 0.0);
    Eval(t, x, xdot.data());
  }
  for (int j = 0; j < nv_; ++j) {
    const VehicleParams& p = config_.vehicles[j].data;
    const MemberRef r = shaft_ref_[first_vehicle_shaft + j];
    row.push_back(ShaftTorque(p, x[r.a] - x[r.b], w[r.a] - w[r.b]));  // eq A.31
    row.push_back(RoadLoadTorque(p, w[vehicle_member_[j]]));
    row.push_back(VehicleSpeed_kmh(p, w[vehicle_member_[j]]));
    row.push_back(xdot[n_ + vehicle_member_[j]] * p.R_tr / p.i_d);
  }
  if (nj_ > 0) {
    row.push_back(x[jerk_index()]);
    row.push_back(x[jerk_index() + 1]);
    row.push_back(x[jerk_sq_index()]);
  }
  if (sequenced_) row.push_back(static_cast<double>(seq_.phase() + 1));
  SignalRow<double> act_row(&row);
  for (int k = 0; k < nc_; ++k) {
    const int a = act_of_[k];
    if (a < 0) continue;
    const ActuatorPoint<double> pt{Command(a, t, x), Slip(k, x), Fn(k, t, x), T[k],
                                   mode_[k] == kStuck, friction_work_index(k)};
    act_[a]->AddSignals(&act_row, x, pt);
  }
  return row;
}

double DrivelineModel::KineticEnergy(const double* x) const {
  double e = 0.0;
  for (int i = 0; i < n_; ++i) e += 0.5 * config_.members[i].J * x[n_ + i] * x[n_ + i];
  return e;
}

double DrivelineModel::SpringEnergy(const double* x) const {
  double e = 0.0;
  for (std::size_t j = 0; j < shaft_ref_.size(); ++j) {
    const MemberRef r = shaft_ref_[j];
    const double dphi =
        (r.b >= 0 ? x[r.a] - x[r.b] : x[r.a]) - config_.shafts[j].phi_rel0;
    e += 0.5 * config_.shafts[j].c * dphi * dphi;
  }
  return e;
}

std::vector<Metric> DrivelineModel::FinalMetrics(const double* x) const {
  std::vector<Metric> m;
  double friction = 0.0;
  for (int k = 0; k < nc_; ++k) {
    const std::string& name = config_.clutches[k].name;
    m.push_back({"clutch." + name + ".friction_work_J", x[friction_work_index(k)]});
    friction += x[friction_work_index(k)];
    // A clutch stuck at the end: when it locked for the last time (0 if stuck from the
    // start), the shift time of an on-coming clutch. Absent for one that ends slipping or
    // free, so a study's output on it fails the point instead of reading a made-up time.
    if (mode_[k] == kStuck) {
      double t_lock = 0.0;
      for (const ModelEvent& e : events_)
        if (e.actuator == name && (e.what == "lock" || e.what == "engage stuck"))
          t_lock = e.time_s;
      m.push_back({"clutch." + name + ".lock_time_s", t_lock});
    }
  }
  const double d_ke = KineticEnergy(x) - (x0_.empty() ? 0.0 : KineticEnergy(x0_.data()));
  const double d_pe = SpringEnergy(x) - (x0_.empty() ? 0.0 : SpringEnergy(x0_.data()));
  // The engines and road loads are external work; the converters' losses a dissipation.
  double work = x[external_work_index()], converter_loss = 0.0;
  int q = 0;
  for (int j = 0; j < ne_; ++j, ++q) {
    m.push_back({"engine." + config_.engines[j].name + ".work_J", x[component_index(q)]});
    work += x[component_index(q)];
  }
  for (int j = 0; j < ncv_; ++j, ++q) {
    m.push_back({"converter." + config_.converters[j].name + ".loss_J", x[component_index(q)]});
    converter_loss += x[component_index(q)];
  }
  for (int j = 0; j < nv_; ++j, ++q) {
    m.push_back({"vehicle." + config_.vehicles[j].name + ".road_load_work_J",
                 x[component_index(q)]});
    work += x[component_index(q)];
  }
  const double damp = x[damping_loss_index()];
  m.push_back({"driveline.external_work_J", work});
  m.push_back({"driveline.kinetic_energy_change_J", d_ke});
  m.push_back({"driveline.spring_energy_change_J", d_pe});
  m.push_back({"driveline.friction_work_J", friction});
  m.push_back({"driveline.damping_loss_J", damp});
  m.push_back({"driveline.lock_loss_J", lock_loss_});
  if (ncv_ > 0) m.push_back({"driveline.converter_loss_J", converter_loss});
  m.push_back({"driveline.energy_balance_residual_J",
               work - d_ke - d_pe - friction - damp - lock_loss_ - converter_loss});
  m.push_back({"driveline.events", static_cast<double>(events_.size())});
  // The actuators' metrics, but for those the driveline already wrote (the friction work).
  for (int k = 0; k < nc_; ++k) {
    if (act_of_[k] < 0) continue;
    std::vector<Metric> am;
    act_[act_of_[k]]->AppendFinalMetrics(x, friction_work_index(k), &am);
    for (const Metric& a : am) {
      bool dup = false;
      for (const Metric& e : m) dup = dup || e.key == a.key;
      if (!dup) m.push_back(a);
    }
  }
  return m;
}

void DrivelineModel::CheckRun(double t_end) const {
  const DrivelineShift& sh = config_.shift;
  if (sh.active() && !(sh.command_time < t_end))
    throw InputError("driveline.shift.command_time_s = " + FormatRounded(sh.command_time) +
                     " s is not before t_end_s = " + FormatRounded(t_end) +
                     " s: the shift would not be in the run; lower command_time_s or raise "
                     "t_end_s");
}

MetricWindow DrivelineModel::metric_window() const {
  MetricWindow w;
  const DrivelineShift& sh = config_.shift;
  if (!sh.active()) return w;
  w.active = true;
  w.t_begin = sh.command_time;
  w.t_cap = sh.command_time + sh.time_limit + sh.after_lock;
  w.what = "the shift window (driveline.shift.time_limit_s = " + FormatRounded(sh.time_limit) +
           " s + after_lock_s = " + FormatRounded(sh.after_lock) + " s)";
  w.key_to_lower = "driveline.shift.time_limit_s";
  return w;
}

void DrivelineModel::AppendWindowMetrics(const Trajectory& window, double t_end,
                                         std::vector<Metric>* metrics, std::string* error) const {
  const DrivelineShift& sh = config_.shift;
  if (!sh.active()) return;
  for (Metric& m : DrivelineShiftMetrics(window, sh, timeline(), t_end, error))
    metrics->push_back(m);
}

}  // namespace wedgeshift
