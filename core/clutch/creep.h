#pragma once
// The wedge interface of a stuck clutch (MODEL.md §3, paragraph "The wedge interface of a stuck
// clutch still slides whenever the block moves").
//
// A stuck clutch carries its reaction λ at zero driveline slip, but the interface between the
// wedge block and the first plate still slides at ω_w = ω_plate − θ̇_wb whenever the block
// moves (ω_plate = 0 while stuck). The consistent form keeps the smooth law's creep limit: the
// creep slip ω_cr is where the law of eq 21 carries the reaction on the N interfaces,
//     N μ(ω_cr) R_cp F_n = λ,   i.e.   μ(ω_cr) = m,   m = λ / (N R_cp F_n),
// and the block meets T_fw = μ(ω_cr + ω_w) R_cp F_n. At rest this is λ/N (equal share per
// interface); a moving block is damped by ≈ μ'(ω_cr) R_cp F_n θ̇_wb. Without that damping the
// held block's ~10 Hz spring-pack mode rings for seconds (issue 11, §1).
//
// The boundary. μ(ω) rises from 0 to its first maximum μ_peak at ω_peak and falls towards μ_k
// beyond; μ_peak is below μ_s when the Stribeck decay overlaps the tanh (Table 1: μ_peak =
// 0.1232 at 0.25 rad/s, μ_s = 0.14). The stick condition |λ| ≤ μ_s N R_cp F_n therefore admits
// shares μ_peak < |m| ≤ μ_s that no creep slip carries, and near μ_peak the creep slip's
// derivative dω_cr/dm = 1/μ'(ω_cr) blows up. So the share that the creep law carries is
// softened (C¹, monotone): m_eff = m up to m_knee = 0.95 μ_peak, then an exponential knee
// towards m_cap = 0.99 μ_peak, where μ' > 0 still. What the creep law does not carry, the
// interface carries as static friction:
//     T_fw = μ(ω_cr(m_eff) + ω_w) R_cp F_n + (λ/N − m_eff R_cp F_n).
// Below the knee (every held state of the shipped scenarios after the launch) the second term
// is exactly 0 and this is MODEL.md's form; above it the share at rest is still exactly λ/N
// and the damping fades to μ'(ω_cap) R_cp F_n. Everything here is smooth (C¹) in the state:
// ω_cr is found by a safeguarded Newton in double and carries its derivative by the implicit
// function theorem (dω_cr = dm_eff / μ'(ω_cr)), so the AutoDiff Jacobian stays exact.
#include <cmath>
#include <type_traits>

#include "core/clutch/friction.h"
#include "core/common/interp.h"

namespace wedgeshift {

// m_knee and m_cap as fractions of μ_peak (see the header comment).
inline constexpr double kCreepKnee = 0.95;
inline constexpr double kCreepCap = 0.99;

// Where the creep law of one ClutchParams ends. Depends on the parameters only: compute once
// per model (CreepLimitOf), not per RHS call.
struct CreepLimit {
  double omega_peak = 0.0;  // rad/s, first maximum of μ(ω) for ω > 0 (or where μ levels off)
  double mu_peak = 0.0;     // μ(omega_peak)
  double m_knee = 0.0;      // kCreepKnee · μ_peak: the exact creep form holds below
  double m_cap = 0.0;       // kCreepCap · μ_peak: the softened share approaches it
  double omega_cap = 0.0;   // rad/s, μ(omega_cap) = m_cap, on the rising branch
};

CreepLimit CreepLimitOf(const ClutchParams& p);

// dμ/dω of eq 21 (analytic, for ω ≥ 0 and by symmetry below: μ is odd, μ' even).
double FrictionSlope(const ClutchParams& p, double omega);

// The creep slip of a share 0 ≤ m ≤ m_cap: the root of μ(ω) = m on [0, omega_cap] (μ rises
// strictly there). Safeguarded Newton; exact to round-off.
double CreepSlipOf(const ClutchParams& p, const CreepLimit& c, double m);

// The share the creep law carries, m_eff(m): m for |m| ≤ m_knee, then
// ±(m_cap − (m_cap − m_knee) e^(−(|m| − m_knee)/(m_cap − m_knee))); odd, monotone, C¹.
// With T = SensAD the knee and the cap carry their parameter derivatives: both are fixed
// fractions of μ_peak = μ(ω_peak), and at the maximum dμ_peak/dp = ∂μ/∂p(ω_peak) (the envelope
// theorem), so μ evaluated on T at the fixed ω_peak gives them exactly.
template <typename T>
T CreepShare(const CreepLimit& c, const T& m, const ClutchParams* p = nullptr) {
  using std::exp;
  const double mv = ValueOf(m);
  const double av = mv >= 0.0 ? mv : -mv;
  if (av <= c.m_knee) return m;
  const T a = mv >= 0.0 ? T(m) : T(-m);
  if constexpr (std::is_same_v<T, SensAD>) {
    if (p) {
      const T mu_peak = FrictionCoefficient(*p, T(0.0 * m + c.omega_peak));
      const T knee = kCreepKnee * mu_peak, cap = kCreepCap * mu_peak;
      const T span = cap - knee;
      const T soft = cap - span * exp(-((a - knee) / span));
      return mv >= 0.0 ? soft : T(-soft);
    }
  }
  const double span = c.m_cap - c.m_knee;
  const T over = (a - c.m_knee) / span;
  const T soft = c.m_cap - span * exp(-over);
  return mv >= 0.0 ? soft : T(-soft);
}

// ω_cr(m_eff) with |m_eff| < m_cap, odd. The value comes from CreepSlipOf; the derivative by
// the implicit function theorem, carried by one Newton step from the converged root (its
// correction to the value is round-off).
template <typename T>
T CreepSlip(const ClutchParams& p, const CreepLimit& c, const T& m_eff) {
  const double mv = ValueOf(m_eff);
  const double w = mv >= 0.0 ? CreepSlipOf(p, c, mv) : -CreepSlipOf(p, c, -mv);
  const double slope = FrictionSlope(p, w);
  // μ at the root on T: its parameter derivatives (Par<T>, issue 7) give the implicit
  // function theorem's −(∂μ/∂p)/μ' term; the value is the same double.
  const T mu = FrictionCoefficient(p, T(0.0 * m_eff + w));
  const T omega = w + (m_eff - mu) / slope;
  return omega;
}

// T_fw of the wedge interface while the clutch is stuck (header comment). share = the
// reaction per interface in the actuator's frame, orientation · λ / N (N·m); omega_w =
// ω_plate − θ̇_wb in the actuator's frame (rad/s); F_n > 0 the normal force (N). At F_n ≤ 0
// no creep law exists (the breakaway root ends the stuck state there): the share is static.
template <typename T>
T HeldInterfaceTorque(const ClutchParams& p, const CreepLimit& c, const T& share,
                      const T& omega_w, const T& F_n) {
  if (!(ValueOf(F_n) > 0.0)) return share;
  const T capacity = Par<T>(p.R_cp) * F_n;  // N·m per unit μ, one interface
  const T m = share / capacity;
  const T m_eff = CreepShare(c, m, &p);
  const T omega_cr = CreepSlip(p, c, m_eff);
  const T slide = omega_cr + omega_w;
  const T mu = FrictionCoefficient(p, slide);
  const T creep = mu * capacity;
  const double mv = ValueOf(m);
  if ((mv >= 0.0 ? mv : -mv) <= c.m_knee) return creep;  // MODEL.md §3 as written
  const T excess = share - m_eff * capacity;             // static beyond the creep law
  const T torque = creep + excess;
  return torque;
}

}  // namespace wedgeshift
