#pragma once
// One hydraulic clutch piston inside a model (the paper's baseline): where its states sit,
// its fill mode and the event bookkeeping. The physics is core/actuator/hydraulic.h.
#include <string>
#include <type_traits>
#include <vector>

#include "core/actuator/hydraulic.h"
#include "core/common/profile.h"
#include "core/sim/model_event.h"

namespace wedgeshift {

struct HydraulicUnit {
  std::string name;
  const HydraulicParams* p = nullptr;
  const Profile* pressure = nullptr;  // p_cmd(t), Pa
  int state = 0;                      // index of p; stroke s at state + 1
  HydraulicMode mode;

  // Writes ṗ, ṡ and returns F_n for the commanded pressure p_cmd (Pa).
  template <typename T>
  T Eval(const T* x, const T& p_cmd, T* xdot) const {
    const HydraulicSignals<T> s = HydraulicDynamics(*p, mode, x[state], x[state + 1], p_cmd);
    xdot[state] = s.p_dot;
    xdot[state + 1] = s.s_dot;
    return s.F_n;
  }

  void Roots(const double* x, double* g) const { HydraulicRoots(*p, mode, x[state], x[state + 1], g); }
  // The same root functions on any scalar (T = SensAD: their gradients for dτ/dp, issue 7).
  template <typename T>
  void RootsT(const T* x, T* g) const {
    const T& pressure = x[state];
    const T& stroke = x[state + 1];
    const T one = 0.0 * pressure + 1.0;
    g[kHydraulicRootFillEnd] = one;
    g[kHydraulicRootNetForce] = one;
    g[kHydraulicRootStop] = one;
    const auto A_p = Par<T>(p->A_p), F_return = Par<T>(p->F_return), s_fill = Par<T>(p->s_fill);
    switch (mode.phase) {
      case HydraulicPhase::kFilling:
        g[kHydraulicRootFillEnd] = stroke - s_fill;
        g[kHydraulicRootStop] = stroke;
        break;
      case HydraulicPhase::kFilled:
        g[kHydraulicRootFillEnd] = stroke - s_fill;
        break;
      case HydraulicPhase::kAtStop:
        g[kHydraulicRootNetForce] = A_p * pressure - F_return;
        break;
    }
  }

  bool OnRoots(double t, double* x, const int* dirs, std::vector<ModelEvent>* log) {
    return OnRootsT<double>(t, x, dirs, log);
  }
  // The reset map on any scalar: the stroke snaps onto the stop at 0 when it reaches it (a
  // constant, so its sensitivity is zero there: R_x = 0 for the stroke); the contact at
  // s_fill changes the mode only (F_n = 0 on both sides).
  template <typename T>
  bool OnRootsT(double t, T* x, const int* dirs, std::vector<ModelEvent>* log) {
    bool changed = false;
    for (int i = 0; i < kHydraulicRoots; ++i) {
      if (dirs[i] == 0) continue;
      const HydraulicPhase before = mode.phase;
      double s = ValueOf(x[state + 1]);
      mode = NextHydraulicMode(*p, mode, i, dirs[i], ValueOf(x[state]), &s);
      if (s != ValueOf(x[state + 1])) {
        if constexpr (std::is_same_v<T, double>) {
          x[state + 1] = s;
        } else {  // snapped onto the stop at 0
          x[state + 1] = 0.0 * x[state] + KnownGradient<T>(s, {});
        }
        changed = true;
      }
      if (log && mode.phase != before) {
        const char* what = mode.phase == HydraulicPhase::kFilled    ? "filled"
                           : mode.phase == HydraulicPhase::kFilling ? "filling"
                                                                    : "at stop";
        log->push_back({t, name, what, ValueOf(x[state + 1])});
      }
    }
    return changed;
  }

  void ResetMode(const double* x) { mode = InitialHydraulicMode(*p, x[state], x[state + 1]); }
};

}  // namespace wedgeshift
