#pragma once
// Torque converter (paper Appendix (2), eqs A.2–A.6; MODEL.md §4):
//   T_p = C(λ) ω_p²,  T_t = t(λ) T_p,  λ = ω_t/ω_p,  ω_p = ω_e,  ω_t = ω_g_in.
// The paper's Fig. A.2 is not printed as numbers; data/converter/converter_k15.yaml is a
// documented, plausible set. The table is the K-factor K = ω_p/√T_p that suppliers print,
// C = 1/K², tabulated for λ < 1; the model closes C with a cubic segment to C(1) = 0 (K → ∞ at the
// synchronous point), so the pump torque passes through zero at λ = 1 without a jump.
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "core/common/field.h"
#include "core/common/interp.h"

namespace wedgeshift {

struct TorqueConverterParams {
  // Turbine + gearbox-input inertia. Not printed in the paper: 0.06 kg·m² (MODEL.md §6).
  double J_t = 0.06;
  std::vector<double> lambda;        // speed ratio ω_t/ω_p, strictly increasing in [0, 1)
  std::vector<double> K_factor;      // (rad/s)/√(N·m), K(λ) > 0 at each lambda
  std::vector<double> torque_ratio;  // t(λ) at each lambda

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Quantity{"J_t_kgm2", &J_t, kUnit, 0.001, 10.0,
                      "turbine + gearbox-input inertia (not printed; 0.06 per MODEL.md §6)"});
    a->Visit(Series{"lambda", &lambda, kUnit, 0.0, 1.0,
                    "speed-ratio axis λ = ω_t/ω_p of the converter tables (eq A.4, Fig. A.2), "
                    "strictly increasing, last point < 1 (C is closed to 0 at λ = 1)",
                    true, 2});
    a->Visit(Series{"K_factor_rad_s_per_sqrtNm", &K_factor, kUnit, 1.0, 1000.0,
                    "K-factor K(λ) = ω_p/√T_p, capacity C = 1/K² of eq A.2 (Fig. A.2)", true,
                    2});
    a->Visit(Series{"torque_ratio", &torque_ratio, kUnit, 0.1, 10.0,
                    "torque ratio t(λ) = T_t/T_p of eq A.3 (Fig. A.2)", true, 2});
  }
  // lambda strictly increasing with ≥ 2 points, all in [0, 1); K_factor and torque_ratio have
  // one value per lambda.
  void Validate(const std::string& where) const;
};

template <typename T>
struct ConverterTorques {
  T T_p;  // N·m, torque the pump absorbs from the engine (load in eq A.1)
  T T_t;  // N·m, torque the turbine delivers to the gearbox input
};

// Capacity factor C(λ) in N·m·s²/rad² for 0 ≤ λ ≤ 1: 1/K(λ)² with K a monotone cubic
// (Pchip1D) through the table, then a cubic Hermite segment in C from the last table point to
// C(1) = 0 that starts with the table's slope C'(λ_last) = −2K'/K³ and ends with the secant
// slope −C(λ_last)/(1 − λ_last): C is C¹ on [0, 1] (the linear K and the linear closing had
// slope jumps at every table point and at λ_last, where the integrator cut its steps), and
// C(1) = 0, C'(1) as before, so T_p stays C¹ through λ = 1 (see TorqueConverter). Clamped
// below the first point.
namespace converter_internal {
// The closing segment of C on [λ_last, 1] from the table's last K and its pchip slope there;
// P = double, or SensAD when a K knot is a seeded parameter.
template <typename T, typename P>
T CapacityTail(const TorqueConverterParams& p, const T& lambda, const P& K_last, const P& dK) {
  const double lam_last = p.lambda.back();
  const P C_last = 1.0 / (K_last * K_last);
  const double h = 1.0 - lam_last;
  const P d0 = -2.0 * dK / (K_last * K_last * K_last);  // C'(λ_last) of the table side
  const P d1 = -C_last / h;                               // C'(1): the secant, as before
  const T s = (lambda - lam_last) / h;
  const T s2 = s * s, s3 = s2 * s;
  // Hermite basis on [λ_last, 1]: value C_last at s = 0, 0 at s = 1.
  const T C = (2.0 * s3 - 3.0 * s2 + 1.0) * C_last + (s3 - 2.0 * s2 + s) * (h * d0) +
              (s3 - s2) * (h * d1);
  return C;
}
}  // namespace converter_internal

// The pchip knot slopes of the converter's two tables (PchipKnotSlopes), computed once per
// run instead of at every evaluation (issue 24); the functions below take them or null.
struct ConverterSlopes {
  std::vector<double> K_factor, torque_ratio;
};
inline ConverterSlopes ConverterTableSlopes(const TorqueConverterParams& p) {
  return {PchipKnotSlopes(p.lambda, p.K_factor), PchipKnotSlopes(p.lambda, p.torque_ratio)};
}

template <typename T>
T CapacityFactor(const TorqueConverterParams& p, const T& lambda,
                 const ConverterSlopes* slopes = nullptr) {
  const double lam_last = p.lambda.back();
  if (ValueOf(lambda) <= lam_last) {
    const T K = Pchip1D(p.lambda, p.K_factor, lambda, slopes ? &slopes->K_factor : nullptr);
    const T C = 1.0 / (K * K);
    return C;
  }
  const std::size_t last = p.lambda.size() - 1;
  if constexpr (std::is_same_v<T, SensAD>) {
    if (AnySeeded(p.K_factor)) {  // the K knots as parameters (issue 7)
      const auto Kp = [&](std::size_t i) -> SensAD { return Par<SensAD>(p.K_factor[i]); };
      const SensAD K_last = Kp(last);
      const SensAD dK = interp_internal::PchipKnotSlope<SensAD>(p.lambda, Kp, last);
      return converter_internal::CapacityTail(p, lambda, K_last, dK);
    }
  }
  const double K_last = p.K_factor.back();
  const double dK = slopes ? slopes->K_factor[last] : Pchip1DKnotSlope(p.lambda, p.K_factor, last);
  return converter_internal::CapacityTail(p, lambda, K_last, dK);
}

// Torque ratio t(λ), a monotone cubic (Pchip1D) through the table, clamped at both ends
// (t = t(λ_last) up to λ = 1; C¹ there when the table ends flat, as converter_k15 does).
template <typename T>
T TorqueRatio(const TorqueConverterParams& p, const T& lambda,
              const ConverterSlopes* slopes = nullptr) {
  const T t = Pchip1D(p.lambda, p.torque_ratio, lambda, slopes ? &slopes->torque_ratio : nullptr);
  return t;
}

// Speeds below this (both |ω_p| and |ω_t|, rad/s) give zero torque and zero derivatives: the
// true torque there is < C(0)·1e-12 ≈ 5e-15 N·m and its slope < 1e-8 N·m·s/rad; it avoids
// 0/0 in λ and in its AD derivative.
inline constexpr double kConverterStillSpeed = 1e-6;

// Pump and turbine torques for pump speed ω_p and turbine speed ω_t (rad/s), on all four
// quadrants, continuous everywhere, no division by a speed smaller than the other:
//  - 0 ≤ ω_t ≤ ω_p (driving, 0 ≤ λ ≤ 1):  T_p = C(λ) ω_p², T_t = t(λ) T_p      (A.2–A.4)
//  - ω_t > ω_p ≥ 0 (coasting, λ > 1, incl. ω_p = 0): reverse flow with the turbine as pump,
//    μ = ω_p/ω_t = 1/λ < 1:  T_p = −C(μ) ω_t², T_t = T_p                        (MODEL.md §4)
//    Continuous at λ = 1 in value (C(1) = 0) and in slope (∂T_p/∂ω_t = C'(1) ω_p on both
//    sides).
//  - ω_t < 0 ≤ ω_p (turbine turning backwards, λ < 0): not covered by Fig. A.2. Both
//    elements churn the oil against each other: T_p = C(0)(ω_p² + ω_t²),
//    T_t = C(0)(t(0) ω_p² + ω_t²) — equal to the stall values at ω_t = 0 and to the
//    reverse-flow values (with the sign of the odd extension) at ω_p = 0; both torques
//    brake their element.
//  - ω_p < 0: the odd extension T(−ω_p, −ω_t) = −T(ω_p, ω_t) (only reached if the engine is
//    driven backwards).
template <typename T>
ConverterTorques<T> TorqueConverter(const TorqueConverterParams& p, const T& omega_p,
                                    const T& omega_t, const ConverterSlopes* slopes = nullptr) {
  using std::abs;
  const double wp = ValueOf(omega_p), wt = ValueOf(omega_t);
  if (abs(wp) < kConverterStillSpeed && abs(wt) < kConverterStillSpeed) {
    const T zero = 0.0 * omega_p + 0.0 * omega_t;
    return ConverterTorques<T>{zero, zero};
  }
  if (wp < 0.0) {
    const T neg_p = -omega_p;
    const T neg_t = -omega_t;
    const ConverterTorques<T> r = TorqueConverter(p, neg_p, neg_t, slopes);
    const T T_p = -r.T_p;
    const T T_t = -r.T_t;
    return ConverterTorques<T>{T_p, T_t};
  }
  if (wt < 0.0) {
    const auto K0 = Par<T>(p.K_factor.front());
    const ParScalar<T> C0 = 1.0 / (K0 * K0);
    const ParScalar<T> t0 = Par<T>(p.torque_ratio.front());
    const T wp2 = omega_p * omega_p;
    const T wt2 = omega_t * omega_t;
    const T T_p = C0 * (wp2 + wt2);
    const T T_t = C0 * (t0 * wp2 + wt2);
    return ConverterTorques<T>{T_p, T_t};
  }
  if (wt <= wp) {
    const T lambda = omega_t / omega_p;
    const T C = CapacityFactor(p, lambda, slopes);
    const T t = TorqueRatio(p, lambda, slopes);
    const T T_p = C * omega_p * omega_p;
    const T T_t = t * T_p;
    return ConverterTorques<T>{T_p, T_t};
  }
  const T inv_lambda = omega_p / omega_t;
  const T C = CapacityFactor(p, inv_lambda, slopes);
  const T T_p = -(C * omega_t * omega_t);
  return ConverterTorques<T>{T_p, T_p};
}

}  // namespace wedgeshift
