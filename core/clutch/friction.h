#pragma once
// Wet-clutch friction laws (eq 21 as corrected in MODEL.md §3) and the two torques built on
// them: the clutch torque on the driveline over all N interfaces (eq 20) and the torque of the
// ONE interface the first friction plate shares with the wedge block (MODEL.md §2).
//
// Two laws, chosen per clutch by `friction_law`:
//   stick_slip (default): the model has stick states (a stuck clutch carries its constraint
//     reaction up to μ_s N R_cp F_n, core/sim/powertrain_model.h). While slipping,
//       μ = d μ_k [1 + (μ_s/μ_k − 1) e^(−ς d ω)],   d = ±1 the slip direction of the phase,
//     so μ(0±) = ±μ_s equals the static capacity: break-away and lock are torque-continuous
//     (MODEL.md §3 revised; Modelica's Rotational.Clutch does the same). Without the tanh,
//     eq 21's μ(0) = 0 would open a torque hole at every break-away (issue 20 §2).
//   smooth: the paper's eq 21 with tanh(ξ ω R_cp) and no stick states: a clutch at zero slip
//     is a very stiff damper, it never sticks. For reproducing the paper's curves (its
//     end-phase force rise comes from this law's interface slip, MODEL.md §3) and for
//     comparing against it; not for optimising (the stiff damper and the break-away torque
//     hole make sampled metrics depend on the output rate).
#include <cmath>
#include <string>

#include "core/common/field.h"
#include "core/common/parameter_seed.h"

namespace wedgeshift {

struct ClutchParams {
  double mu_s = 0.14;      // static (peak) coefficient, Table 1
  double mu_k = 0.12;      // kinetic coefficient, Table 1
  double varsigma = 6.0;   // s/rad, decay of the Stribeck term, Table 1 (ς)
  double xi = 100.0;       // s/m, steepness of the tanh through zero slip, Table 1 (ξ)
  double R_cp = 0.105;     // m, equivalent friction radius, Table 1
  // Number of friction interfaces. Not printed in the paper: 8 (four two-sided friction
  // plates). With μ_k = 0.12 and F_n = 3300 N (the 1→2 end-phase force, §7) the kinetic
  // capacity is 0.12·8·0.105·3300 = 333 N·m; CB26's reaction in 2nd is 0.551 T_t (6T40 K of
  // MODEL.md §5), 165 N·m at T_t = 300 N·m (2× margin) and 331 N·m at 300 N·m × converter
  // ratio 2 — see data/clutch/README.md.
  int N = 8;
  // "stick_slip" or "smooth" (header comment).
  std::string friction_law = "stick_slip";
  bool smooth() const { return friction_law == "smooth"; }

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Quantity{"mu_s", &mu_s, kUnit, 0.01, 1.0,
                      "static (peak) friction coefficient μ_s (Table 1; eq 21 as corrected in "
                      "MODEL.md §3)"});
    a->Visit(Quantity{"mu_k", &mu_k, kUnit, 0.01, 1.0,
                      "kinetic friction coefficient μ_k (Table 1; MODEL.md §3)"});
    a->Visit(Quantity{"varsigma_s_per_rad", &varsigma, kUnit, 0.0, 1000.0,
                      "Stribeck decay ς of eq 21 (Table 1: 6)"});
    a->Visit(Quantity{"xi_s_per_m", &xi, kUnit, 1.0, 1.0e5,
                      "tanh steepness ξ of eq 21, applied to the sliding speed ω R_cp "
                      "(Table 1: 100)"});
    a->Visit(Quantity{"R_cp_m", &R_cp, kUnit, 0.01, 1.0,
                      "equivalent friction radius R_cp (Table 1: 0.105 m; eqs 20, 21, 23)"});
    a->Visit(Count{"N_interfaces", &N, 1, 40,
                   "number of friction interfaces N of eq 20 (not printed; chosen 8)"});
    a->Visit(Choice{"friction_law", &friction_law, {"stick_slip", "smooth"},
                    "stick_slip: stick states, slip law without tanh, mu(0+-) = +-mu_s "
                    "(default); smooth: the paper's eq 21 with tanh, never sticks (MODEL.md §3)",
                    false});
  }
  // mu_s >= mu_k > 0 (the Stribeck term of eq 21 must not be negative).
  void Validate(const std::string& where) const;
};

// The smooth law, μ(ω) = μ_k [1 + (μ_s/μ_k − 1) e^(−ς|ω|)] tanh(ξ ω R_cp) (eq 21, MODEL.md §3),
// ω in rad/s.
// Odd in ω, μ(0) = 0. The exact |ω| is kept (no smoothing): it only enters multiplied by
// tanh(ξ ω R_cp), which vanishes at ω = 0, so μ is C¹ (dμ/dω continuous, = μ_s ξ R_cp at 0);
// only d²μ/dω² jumps there. The AD derivative is exact on both sides (Eigen's abs takes
// sign +1 at 0, multiplied by tanh(0) = 0).
// Note: the tanh zone (1/(ξ R_cp) ≈ 0.1 rad/s) overlaps the decay (1/ς ≈ 0.17 rad/s), so with
// Table 1 the peak of μ is ≈ 0.123 at |ω| ≈ 0.3 rad/s, not μ_s = 0.14; μ_s is the limit of the
// envelope μ/tanh as ω → 0.
template <typename T>
T SmoothFrictionCoefficient(const ClutchParams& p, const T& omega) {
  using std::abs;
  using std::exp;
  using std::tanh;
  // Parameters through Par<T> (core/common/parameter_seed.h): with T = double the fields.
  const ParScalar<T> mu_k = Par<T>(p.mu_k);
  const T abs_omega = abs(omega);
  const T decay = exp(-Par<T>(p.varsigma) * abs_omega);
  const T stribeck = 1.0 + (Par<T>(p.mu_s) / mu_k - 1.0) * decay;
  const T sliding = Par<T>(p.xi) * Par<T>(p.R_cp) * omega;
  const T tanh_term = tanh(sliding);
  const T mu = mu_k * stribeck * tanh_term;
  return mu;
}

// The slip law with stick states (header comment): μ = d μ_k [1 + (μ_s/μ_k − 1) e^(−ς d ω)]
// for a contact slipping in direction d = ±1 (d ω ≥ 0 in its slip phase; the event d ω = 0
// ends the phase; past it, μ = d μ_s). Written with d ω rather than |ω| so it is analytic inside the phase, also
// a hair past the zero crossing where the integrator locates the event.
template <typename T>
T SlipFrictionCoefficient(const ClutchParams& p, const T& omega, int d) {
  using std::exp;
  const ParScalar<T> mu_k = Par<T>(p.mu_k);
  const double dd = d >= 0 ? 1.0 : -1.0;
  // Beyond the phase's end (d ω < 0, where the integrator has not yet located the event) μ
  // stays at ±μ_s: continuous, and no overflow of the exponential for a wrong-sided ω.
  const T forward = ValueOf(omega) * dd >= 0.0 ? T(dd * omega) : T(0.0 * omega);
  const T decay = exp(-Par<T>(p.varsigma) * forward);
  const T stribeck = 1.0 + (Par<T>(p.mu_s) / mu_k - 1.0) * decay;
  const T mu = (dd * mu_k) * stribeck;
  return mu;
}

// μ of a slipping clutch by its law: the smooth law ignores d.
template <typename T>
T FrictionCoefficient(const ClutchParams& p, const T& omega, int d) {
  return p.smooth() ? SmoothFrictionCoefficient(p, omega) : SlipFrictionCoefficient(p, omega, d);
}

// Clutch torque on the driveline, T_c = μ(ω_c) N R_cp F_n (eq 20), with the sign of the slip
// ω_c (rad/s) — d, the slip phase's direction, for the stick_slip law; F_n in N (≥ 0).
template <typename T>
T ClutchTorque(const ClutchParams& p, const T& omega_slip, const T& F_n, int d) {
  const T mu = FrictionCoefficient(p, omega_slip, d);
  const T torque = (static_cast<double>(p.N) * Par<T>(p.R_cp)) * mu * F_n;
  return torque;
}

// Torque of the single interface between the first friction plate and the wedge block while
// the clutch slips, T_fw = μ(ω_w) R_cp F_n with ω_w = ω_plate − θ̇_wb (eq 23, MODEL.md §2).
// N must NOT enter here: with N the Table 1 wedge would be self-locking (MODEL.md §2).
// This interface has no stick state of its own while the pack slips (ω_w passes zero only
// for an instant at the pack's lock or break-away), so it keeps eq 21's tanh under either
// law: smooth through ω_w = 0 and passive, T_fw ω_w ≥ 0 (μ is odd). While the clutch is
// stuck the interface is the hybrid of core/actuator/held_interface.h.
template <typename T>
T WedgeInterfaceTorque(const ClutchParams& p, const T& omega_w, const T& F_n) {
  const T mu = SmoothFrictionCoefficient(p, omega_w);
  const T torque = Par<T>(p.R_cp) * mu * F_n;
  return torque;
}

}  // namespace wedgeshift
