#pragma once
// One dual-wedge actuator inside a model: where its states sit in the model's state vector,
// its discrete mode, and the bookkeeping both the bench and the powertrain need (energy
// integrands, events, impact losses). The physics is core/actuator/dual_wedge.h.
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "core/actuator/dual_wedge.h"
#include "core/common/profile.h"
#include "core/sim/model_event.h"

namespace wedgeshift {

// Energy integrals carried as states (exact to the integrator's tolerance, no post-hoc
// quadrature of samples).
enum WedgeEnergy {
  kEnergyElectrical = 0,   // ∫ P_elec dt
  kEnergyMotor,            // ∫ n K_t I θ̇_wb dt
  kEnergyBlockFriction,    // ∫ T_fw θ̇_wb dt (work of the plate's friction on the block)
  kEnergyDamping,          // ∫ c_wp Ṡ_cp² dt
  kEnergyWormLoss,         // ∫ P_worm_loss dt
  kWedgeEnergyCount
};

// Mechanical energy the actuator holds in `mode`: kinetic, plus the spring pack's while the
// plate is pushed (in the released branch the spring's energy leaves with the plate).
inline double StoredEnergy(const DualWedgeParams& p, const DualWedgeMode& mode, double theta_wb,
                           double theta_wb_dot) {
  const double spring = (mode.contact && mode.pushing) ? SpringEnergy(p, theta_wb) : 0.0;
  return KineticEnergy(p, mode, theta_wb_dot) + spring;
}

struct WedgeUnit {
  std::string name;                  // clutch name (or "bench")
  const DualWedgeParams* p = nullptr;
  const Profile* current = nullptr;
  int orientation = 1;
  int state = 0;                     // index of θ_wb; θ̇_wb at state + 1
  int energy = 0;                    // index of the first WedgeEnergy state
  DualWedgeMode mode;
  double switch_loss = 0.0;          // J, stored energy lost at mode switches (impacts, release)

  // I_cmd: the commanded current (from the profile, a shift calibration or a controller).
  // held: the clutch is stuck; its plate is at rest and the block's interface with it
  // follows mode.block_stuck / block_dir (MODEL.md §3, core/actuator/dual_wedge.h).
  template <typename T>
  DualWedgeSignals<T> Eval(const T* x, const T& I_cmd, const T& omega_plate, T* xdot,
                           bool held = false) const {
    DualWedgeSignals<T> s = DualWedgeDynamics(*p, mode, x[state], x[state + 1], I_cmd,
                                              omega_plate, held);
    xdot[state] = x[state + 1];
    xdot[state + 1] = s.theta_wb_ddot;
    xdot[energy + kEnergyElectrical] = s.P_elec;
    xdot[energy + kEnergyMotor] = s.P_motor_mech;
    xdot[energy + kEnergyBlockFriction] = s.P_friction_on_block;
    xdot[energy + kEnergyDamping] = s.P_spring_damping;
    xdot[energy + kEnergyWormLoss] = s.P_worm_loss;
    return s;
  }

  // --- The block on the plate of a held clutch (MODEL.md §3): one root, its events --------
  // Root: stuck, (μ_s R_cp F_n)² − T_fw² (falls when the balance reaches the capacity);
  // sliding, b θ̇_wb (falls when the block comes to rest). 1 (never crosses) when the clutch
  // slips or the block does not press the plate.
  template <typename T>
  T HeldBlockRoot(const T* x, const T& I_cmd, bool held) const {
    const T one = 0.0 * x[state] + 1.0;
    if (!held || !(mode.contact && mode.pushing)) return one;
    if (!mode.block_stuck) return double(mode.block_dir) * x[state + 1];
    const DualWedgeSignals<T> s = DualWedgeDynamics(*p, mode, x[state], x[state + 1], I_cmd,
                                                    T(0.0 * x[state]), true);
    return s.T_fw_capacity * s.T_fw_capacity - s.T_fw * s.T_fw;
  }
  // T_fw the block's balance needs at rest (θ̇_wb = 0) and the capacity μ_s R_cp F_n there.
  void RestBalance(const double* x, double I_cmd, double* T_fw, double* capacity) const {
    DualWedgeMode m = mode;
    m.block_stuck = true;
    const DualWedgeSignals<double> s =
        DualWedgeDynamics(*p, m, x[state], 0.0, I_cmd, 0.0, true);
    *T_fw = s.T_fw;
    *capacity = s.T_fw_capacity;
  }
  // The block's mode when its clutch becomes held (at the start or at a lock): stuck if at
  // rest within the capacity, else sliding the way it moves (or, at rest, the way the
  // unbalanced torque −T_fw drives it).
  void OnClutchHeld(const double* x, double I_cmd) {
    double T_fw = 0.0, cap = 0.0;
    RestBalance(x, I_cmd, &T_fw, &cap);
    const double rate = x[state + 1];
    if (rate == 0.0 && std::abs(T_fw) <= cap) {
      mode.block_stuck = true;
    } else {
      mode.block_stuck = false;
      mode.block_dir = rate != 0.0 ? (rate > 0.0 ? +1 : -1) : (T_fw > 0.0 ? -1 : +1);
    }
  }
  // A restart (a step of the command: a phase change, a breakpoint) on a held clutch. The
  // root is a crossing and cannot see a jump: a stuck block whose balance the new command puts
  // beyond μ_s R_cp F_n would stay stuck beyond its capacity (seen: an off-going CB26 held at
  // 739 N by 3.85 A whose tracker stepped to −4 A at the torque→inertia change, T_fw 29.3 N·m
  // against 10.9 N·m, stayed stuck and its gear never released). It breaks away at once, the
  // way −T_fw drives it, as at a lock (OnClutchHeld). True if the mode changed.
  bool OnRestartHeld(const double* x, double I_cmd) {
    if (!mode.block_stuck || !(mode.contact && mode.pushing)) return false;
    double T_fw = 0.0, cap = 0.0;
    RestBalance(x, I_cmd, &T_fw, &cap);
    if (std::abs(T_fw) <= cap) return false;
    mode.block_stuck = false;
    mode.block_dir = T_fw > 0.0 ? -1 : +1;
    return true;
  }
  // The held-block root crossed (falling). Stuck → it breaks away in the direction −T_fw
  // drives it, with |T_fw| = μ_s R_cp F_n on both sides (μ(0±) = ±μ_s). Sliding → it has come
  // to rest: it sticks (θ̇_wb⁺ = 0, its sensitivity 0: the constraint holds for every p) if
  // the balance is within the capacity, else it slides back. True if x changed.
  template <typename T>
  bool OnHeldBlockRoot(double t, T* x, double I_cmd, std::vector<ModelEvent>* log) {
    std::vector<double> xv(static_cast<std::size_t>(state) + 2);
    xv[state] = ValueOf(x[state]);
    xv[state + 1] = ValueOf(x[state + 1]);
    double T_fw = 0.0, cap = 0.0;
    RestBalance(xv.data(), I_cmd, &T_fw, &cap);
    const double S = WedgeLever(*p) * mode.W * xv[state];
    if (mode.block_stuck) {
      mode.block_stuck = false;
      mode.block_dir = T_fw > 0.0 ? -1 : +1;
      if (log) log->push_back({t, name, "block slides on the held plate", S});
      return false;
    }
    if (std::abs(T_fw) <= cap) {
      mode.block_stuck = true;
      x[state + 1] = 0.0 * x[state + 1];
      if (log) log->push_back({t, name, "block sticks to the held plate", S});
      return true;
    }
    mode.block_dir = -mode.block_dir;
    if (log) log->push_back({t, name, "block reverses on the held plate", S});
    return false;
  }

  void Roots(const double* x, double* g) const {
    DualWedgeRoots(*p, mode, x[state], x[state + 1], g);
  }
  // The same root functions on any scalar (T = AD: their gradients for dτ/dp).
  template <typename T>
  void RootsT(const T* x, T* g) const {
    DualWedgeRootsT<T>(*p, mode, x[state], x[state + 1], g);
  }

  // Applies the crossings of this unit's roots (dirs has kDualWedgeRoots entries).
  bool OnRoots(double t, double* x, const int* dirs, std::vector<ModelEvent>* log) {
    return OnRootsT<double>(t, x, dirs, log);
  }
  // The reset map on any scalar: with T = AD the new rate carries R_x, R_p (issue 7). The
  // mode and the bookkeeping (events, switch loss) follow the values only.
  template <typename T>
  bool OnRootsT(double t, T* x, const int* dirs, std::vector<ModelEvent>* log) {
    bool changed = false;
    for (int i = 0; i < kDualWedgeRoots; ++i) {
      if (dirs[i] == 0) continue;
      const DualWedgeMode before = mode;
      const double theta = ValueOf(x[state]);
      T rate = x[state + 1];
      const double e_before = StoredEnergy(*p, mode, theta, ValueOf(rate));
      mode = NextDualWedgeModeT<T>(*p, mode, i, dirs[i], theta, &rate);
      // Energy lost in the switch: the plastic impact when the plate joins the block, the
      // plate's kinetic energy when it lands on its stop (the block keeps its rate), and the
      // spring pack's energy when the plate is released.
      switch_loss += e_before - StoredEnergy(*p, mode, theta, ValueOf(rate));
      if (ValueOf(rate) != ValueOf(x[state + 1])) {
        x[state + 1] = rate;
        changed = true;
      } else if constexpr (!std::is_same_v<T, double>) {
        x[state + 1] = rate;  // same value, the derivatives may still be scaled (R_x)
      }
      if (log) {
        const char* what = i == kDualWedgeRootSlope     ? (mode.W > 0 ? "slope A" : "slope B")
                           : i == kDualWedgeRootContact ? (mode.contact ? "contact" : "open")
                                                        : (mode.pushing ? "force>0" : "force<0");
        if (before.W != mode.W || before.contact != mode.contact || before.pushing != mode.pushing)
          log->push_back({t, name, what, WedgeLever(*p) * mode.W * theta});
      }
    }
    return changed;
  }

  // Mode at a (re)start. At rest exactly on the neutral θ_wb = 0 the slope root is zero and
  // CVODE would not report leaving it, so the slope is the one the motor is about to drive:
  // the sign of the commanded current just after the restart, I_next.
  void ResetMode(const double* x, double I_next) {
    mode = InitialDualWedgeMode(*p, x[state], x[state + 1]);
    if (x[state] == 0.0 && x[state + 1] == 0.0 && I_next != 0.0) mode.W = I_next > 0 ? +1 : -1;
  }
};

}  // namespace wedgeshift
