#pragma once
// One dual-wedge actuator inside a model: where its states sit in the model's state vector,
// its discrete mode, and the bookkeeping both the bench and the powertrain need (energy
// integrands, events, impact losses). The physics is core/actuator/dual_wedge.h.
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
  CreepLimit creep;                  // of p->clutch, for the held interface (core/clutch/creep.h)
  DualWedgeMode mode;
  double switch_loss = 0.0;          // J, stored energy lost at mode switches (impacts, release)

  // I_cmd: the commanded current (from the profile, a shift calibration or a controller).
  // share_held: while the clutch is stuck, its reaction per interface in the actuator's frame,
  // orientation · λ / N (the wedge interface then follows the creep form, MODEL.md §3).
  template <typename T>
  DualWedgeSignals<T> Eval(const T* x, const T& I_cmd, const T& omega_plate_actuator, T* xdot,
                           const T* share_held = nullptr) const {
    HeldInterface<T> held{share_held ? *share_held : T(0.0), &creep};
    DualWedgeSignals<T> s = DualWedgeDynamics(*p, mode, x[state], x[state + 1], I_cmd,
                                              omega_plate_actuator, share_held ? &held : nullptr);
    xdot[state] = x[state + 1];
    xdot[state + 1] = s.theta_wb_ddot;
    xdot[energy + kEnergyElectrical] = s.P_elec;
    xdot[energy + kEnergyMotor] = s.P_motor_mech;
    xdot[energy + kEnergyBlockFriction] = s.P_friction_on_block;
    xdot[energy + kEnergyDamping] = s.P_spring_damping;
    xdot[energy + kEnergyWormLoss] = s.P_worm_loss;
    return s;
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
