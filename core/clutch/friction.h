#pragma once
// Wet-clutch friction law of the paper, eq 21 as corrected in MODEL.md §3, and the two torques
// built on it: the clutch torque on the driveline over all N interfaces (eq 20) and the torque
// of the ONE interface the first friction plate shares with the wedge block (MODEL.md §2).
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
  }
  // mu_s >= mu_k > 0 (the Stribeck term of eq 21 must not be negative).
  void Validate(const std::string& where) const;
};

// μ(ω) = μ_k [1 + (μ_s/μ_k − 1) e^(−ς|ω|)] tanh(ξ ω R_cp)   (eq 21, MODEL.md §3), ω in rad/s.
// Odd in ω, μ(0) = 0. The exact |ω| is kept (no smoothing): it only enters multiplied by
// tanh(ξ ω R_cp), which vanishes at ω = 0, so μ is C¹ (dμ/dω continuous, = μ_s ξ R_cp at 0);
// only d²μ/dω² jumps there. The AD derivative is exact on both sides (Eigen's abs takes
// sign +1 at 0, multiplied by tanh(0) = 0).
// Note: the tanh zone (1/(ξ R_cp) ≈ 0.1 rad/s) overlaps the decay (1/ς ≈ 0.17 rad/s), so with
// Table 1 the peak of μ is ≈ 0.123 at |ω| ≈ 0.3 rad/s, not μ_s = 0.14; μ_s is the limit of the
// envelope μ/tanh as ω → 0.
template <typename T>
T FrictionCoefficient(const ClutchParams& p, const T& omega) {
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

// Clutch torque on the driveline, T_c = μ(ω_c) N R_cp F_n (eq 20), with the sign of the slip
// ω_c (rad/s); F_n in N (≥ 0 from the actuator).
template <typename T>
T ClutchTorque(const ClutchParams& p, const T& omega_slip, const T& F_n) {
  const T mu = FrictionCoefficient(p, omega_slip);
  const T torque = (static_cast<double>(p.N) * Par<T>(p.R_cp)) * mu * F_n;
  return torque;
}

// Torque of the single interface between the first friction plate and the wedge block,
// T_fw = μ(ω_w) R_cp F_n with ω_w = ω_plate − θ̇_wb (eq 23, MODEL.md §2). N must NOT enter
// here: with N the Table 1 wedge would be self-locking (MODEL.md §2).
template <typename T>
T WedgeInterfaceTorque(const ClutchParams& p, const T& omega_w, const T& F_n) {
  const T mu = FrictionCoefficient(p, omega_w);
  const T torque = Par<T>(p.R_cp) * mu * F_n;
  return torque;
}

}  // namespace wedgeshift
