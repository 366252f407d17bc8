#pragma once
// Conventional hydraulic clutch piston (MODEL.md §6): the baseline of Figs 11–13 (3.a–3.d) and
// the off-going actuator of the dyno test (§6.2). Not modelled in the paper beyond "F_n is
// proportional to the piston pressure once the plates touch" (§4); this is the smallest model
// with the two effects a shift calibration must respect: pressure lag and clearance fill.
//
// State (p, s): piston pressure and stroke.
//     ṗ = (clamp(p_cmd, 0, p_max) − p) / τ_p                       first-order lag
//     F_spring(s) = F_return + k_return s                           return spring
//     F_net = A_p p − F_spring(s)                                   piston's net force
//   filling  (0 < s < s_fill): ṡ = F_net / c_fill, F_n = 0
//            (flow-limited fill: the orifice acts as a viscous damper on the piston)
//   pressing (s ≥ s_fill):      F_n = k_pack (s − s_fill),  ṡ = (F_net − F_n) / c_fill
//   at stop  (s = 0):           ṡ = 0, F_n = 0 while F_net < 0
// Contact (issue 20 §3). The piston lands on a compliant plate pack: F_n is proportional to
// the penetration δ = s − s_fill, so it starts from 0 and is continuous in time (no step at
// the end of the fill; the earlier rigid stop jumped 0 → c_fill ṡ ≈ 358 N). The contact's
// damping is the fill orifice itself (c_fill acts on ṡ in both modes), so no separate
// Hunt–Crossley term is needed: F_n rises to F_net with the time constant c_fill / k_pack
// (31 ms with the defaults) and settles at F_n = F_net exactly, the steady force of the
// rigid model. k_pack defaults to the spring pack the dual wedge presses (Table 1's k_wp,
// wave plate + return spring), so the two actuators see the same clutch.
// Inside each mode the equations are smooth. Switches (roots, kHydraulicRoots):
//   0 contact    s − s_fill            (filling: rising → pressing; pressing: falling →
//                                       filling, F_n has come back to 0 continuously)
//   1 net force  A_p p − F_spring(0)   (at stop: rising → filling, the piston starts)
//   2 stop       s                     (filling; falling → at stop)
// A root that cannot switch in the current mode is held at 1 (never crosses); the caller
// re-initialises its sign tracking after each mode change.
#include <string>

#include "core/clutch/friction.h"
#include "core/common/error.h"
#include "core/common/field.h"
#include "core/common/parameter_seed.h"
#include "core/common/interp.h"

namespace wedgeshift {

struct HydraulicParams {
  // Defaults: data/actuators/hydraulic_6t40.yaml (chosen, 6T40-like; see its README).
  double A_p = 5.5e-3;      // m², piston area
  double F_return = 500.0;  // N, return-spring preload
  double k_return = 0.0;    // N/m, return-spring rate (optional; 0 = constant preload)
  double tau_p = 0.03;      // s, pressure lag
  double s_fill = 1.5e-3;   // m, piston stroke that closes the clearance
  double c_fill = 4.0e4;    // N·s/m, flow damping while filling
  double k_pack = 1.3e6;    // N/m, plate-pack stiffness beyond s_fill (header comment)
  double p_max = 16.0e5;    // Pa, highest pressure the valve delivers
  ClutchParams clutch;      // the clutch it presses (μ law, R_cp, N)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Quantity{"A_p_m2", &A_p, kUnit, 1e-5, 0.1,
                      "piston area A_p, F_n = A_p p - F_return when filled (MODEL.md §6)"});
    a->Visit(Quantity{"F_return_N", &F_return, kUnit, 0.0, 1e5,
                      "return-spring preload F_return (MODEL.md §6)"});
    a->Visit(Quantity{"k_return_N_per_m", &k_return, kUnit, 0.0, 1e8,
                      "return-spring rate, F_spring = F_return + k_return s (optional, 0)", false});
    a->Visit(Quantity{"tau_p_s", &tau_p, kUnit, 1e-4, 10.0,
                      "first-order lag of the pressure to its command (MODEL.md §6)"});
    a->Visit(Quantity{"s_fill_m", &s_fill, kUnit, 1e-6, 0.05,
                      "piston stroke that fills the clearance (MODEL.md §6)"});
    a->Visit(Quantity{"c_fill_Ns_per_m", &c_fill, kUnit, 1.0, 1e9,
                      "flow damping while filling: ds/dt = (A_p p - F_return)/c_fill"});
    a->Visit(Quantity{"k_pack_N_per_m", &k_pack, kUnit, 1e3, 1e10,
                      "plate-pack stiffness once the piston touches: F_n = k_pack (s - s_fill), "
                      "continuous contact (default 1.3e6 = Table 1 k_wp)", false});
    a->Visit(Quantity{"p_max_bar", &p_max, kBar, 0.1, 200.0,
                      "highest deliverable pressure; the command is clamped to [0, p_max]"});
    a->Visit(Nested<ClutchParams>{"clutch", &clutch,
                                  "clutch pressed by the piston (eqs 20-21, MODEL.md §3)"});
  }

  // Cross-field checks; throws InputError naming `where` and the keys.
  void Validate(const std::string& where) const;
};

// Return-spring force at stroke s, N.
inline double ReturnSpringForce(const HydraulicParams& p, double s) {
  return p.F_return + p.k_return * s;
}

enum class HydraulicPhase { kAtStop, kFilling, kFilled };  // kFilled: pressing the pack

struct HydraulicMode {
  HydraulicPhase phase = HydraulicPhase::kAtStop;
};

// Mode of a state, for the start of a run: pressing (kFilled) at s > s_fill, or at s = s_fill
// while F_net > 0; at stop at s <= 0 while A_p p <= F_spring(0); otherwise filling.
HydraulicMode InitialHydraulicMode(const HydraulicParams& p, double pressure, double stroke);

inline constexpr int kHydraulicRoots = 3;
inline constexpr int kHydraulicRootFillEnd = 0;
inline constexpr int kHydraulicRootNetForce = 1;
inline constexpr int kHydraulicRootStop = 2;
void HydraulicRoots(const HydraulicParams& p, const HydraulicMode& mode, double pressure,
                    double stroke, double* g);

// Next mode after root `index` crossed in `direction` (+1 rising, −1 falling). Snaps *stroke
// onto the stop at 0 when it reaches it; the contact at s_fill needs no snap (F_n = 0 there).
HydraulicMode NextHydraulicMode(const HydraulicParams& p, const HydraulicMode& mode, int index,
                                int direction, double pressure, double* stroke);

template <typename T>
struct HydraulicSignals {
  T F_n;      // N, normal force on the clutch
  T p_dot;    // Pa/s
  T s_dot;    // m/s
  T p_cmd;    // Pa, command after the [0, p_max] clamp
  T F_net;    // N, A_p p − F_spring(s): the piston's net force (sign tells fill / retract)
};

template <typename T>
HydraulicSignals<T> HydraulicDynamics(const HydraulicParams& p, const HydraulicMode& mode,
                                      const T& pressure, const T& stroke, const T& p_cmd) {
  HydraulicSignals<T> s;
  // Valve limits. The corners are at times fixed by the command, not by the state.
  const double pc = ValueOf(p_cmd);
  if (pc < 0.0) {
    s.p_cmd = 0.0 * p_cmd;
  } else if (pc > p.p_max) {
    s.p_cmd = 0.0 * p_cmd + p.p_max;
  } else {
    s.p_cmd = p_cmd;
  }
  // Parameters through Par<T> (issue 7): plain doubles except in a sensitivity evaluation.
  const auto A_p = Par<T>(p.A_p), F_return = Par<T>(p.F_return), k_return = Par<T>(p.k_return);
  s.p_dot = (s.p_cmd - pressure) / Par<T>(p.tau_p);
  const T piston = A_p * pressure;
  switch (mode.phase) {
    case HydraulicPhase::kFilling: {
      const T spring = F_return + k_return * stroke;
      s.F_net = piston - spring;
      s.s_dot = s.F_net / Par<T>(p.c_fill);
      s.F_n = 0.0 * pressure;
      break;
    }
    case HydraulicPhase::kFilled: {
      s.F_net = piston - (F_return + k_return * stroke);
      s.F_n = Par<T>(p.k_pack) * (stroke - Par<T>(p.s_fill));  // ≥ 0: the contact root ends it
      s.s_dot = (s.F_net - s.F_n) / Par<T>(p.c_fill);
      break;
    }
    case HydraulicPhase::kAtStop:
    default: {
      const T spring = F_return + k_return * stroke;
      s.F_net = piston - spring;
      s.s_dot = 0.0 * stroke;
      s.F_n = 0.0 * pressure;
      break;
    }
  }
  return s;
}

}  // namespace wedgeshift
