#include "core/powertrain/torque_converter.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/autodiff.h"
#include "core/common/error.h"

namespace wedgeshift {
namespace {

struct KeyCollector {
  std::vector<std::string> keys;
  void Visit(const Quantity& q) { keys.push_back(q.key); }
  void Visit(const Series& s) { keys.push_back(s.key); }
};

// The numbers of data/converter/converter_k15.yaml.
TorqueConverterParams K15() {
  TorqueConverterParams p;
  p.lambda = {0.00, 0.10, 0.20, 0.30, 0.40, 0.50, 0.60, 0.70, 0.80, 0.85, 0.87, 0.90, 0.95};
  p.K_factor = {15.0, 15.0, 15.1, 15.2, 15.4, 15.7, 16.2, 17.2, 19.5, 21.5, 22.5, 25.5, 35.0};
  p.torque_ratio = {2.00, 1.90, 1.80, 1.69, 1.58, 1.46, 1.34, 1.22, 1.10, 1.03, 1.00, 1.00, 1.00};
  return p;
}

ConverterTorques<double> Eval(const TorqueConverterParams& p, double wp, double wt) {
  return TorqueConverter(p, wp, wt);
}

// AD of both torques w.r.t. (ω_p, ω_t).
struct Jac {
  double Tp, Tt, dTp_dwp, dTp_dwt, dTt_dwp, dTt_dwt;
};
Jac EvalAD(const TorqueConverterParams& p, double wp, double wt) {
  const AD x(wp, 2, 0), y(wt, 2, 1);
  const ConverterTorques<AD> r = TorqueConverter(p, x, y);
  auto d = [](const AD& v, int i) { return v.derivatives().size() > i ? v.derivatives()(i) : 0.0; };
  return {r.T_p.value(), r.T_t.value(), d(r.T_p, 0), d(r.T_p, 1), d(r.T_t, 0), d(r.T_t, 1)};
}

std::string ErrorOf(const TorqueConverterParams& p) {
  try {
    p.Validate("tc.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TorqueConverter, SerializeKeys) {
  TorqueConverterParams p;
  KeyCollector c;
  p.Serialize(&c);
  const std::vector<std::string> expected = {"J_t_kgm2", "lambda", "K_factor_rad_s_per_sqrtNm",
                                             "torque_ratio"};
  EXPECT_EQ(c.keys, expected);
  EXPECT_DOUBLE_EQ(p.J_t, 0.06);
}

TEST(TorqueConverter, StallTorqueAndRatio) {
  const TorqueConverterParams p = K15();
  const ConverterTorques<double> r = Eval(p, 200.0, 0.0);
  EXPECT_NEAR(r.T_p, 200.0 * 200.0 / (15.0 * 15.0), 1e-12);  // T_p = (ω_p/K)²
  EXPECT_NEAR(r.T_t / r.T_p, 2.0, 1e-12);
}

TEST(TorqueConverter, ForwardBranchAnalytic) {
  const TorqueConverterParams p = K15();
  // λ = 0.5: K = 15.7, t = 1.46.
  ConverterTorques<double> r = Eval(p, 300.0, 150.0);
  EXPECT_NEAR(r.T_p, std::pow(300.0 / 15.7, 2), 1e-10);
  EXPECT_NEAR(r.T_t, 1.46 * r.T_p, 1e-10);
  // λ = 0.75, between the table points 0.7 and 0.8: K and t are the pchip cubics (Fritsch–
  // Carlson), worked by hand. Knot slopes: harmonic means of the neighbouring secants,
  // weighted w1 = 2h1 + h0, w2 = h1 + 2h0. K: secants 10 (0.6–0.7), 23 (0.7–0.8), 40
  // (0.8–0.85); t: −1.2, −1.2, −1.4. At the midpoint the Hermite cubic is the mean of the two
  // values plus h/8 (d(0.7) − d(0.8)).
  const double dK07 = 2.0 / (1.0 / 10.0 + 1.0 / 23.0);
  const double dK08 = 0.45 / (0.2 / 23.0 + 0.25 / 40.0);
  const double K075 = 0.5 * (17.2 + 19.5) + 0.1 / 8 * (dK07 - dK08);  // 18.148 (linear: 18.35)
  const double dt08 = 0.45 / (0.2 / -1.2 + 0.25 / -1.4);
  const double t075 = 1.16 + 0.1 / 8 * (-1.2 - dt08);
  r = Eval(p, 400.0, 300.0);
  EXPECT_NEAR(r.T_p, std::pow(400.0 / K075, 2), 1e-10);
  EXPECT_NEAR(r.T_t, t075 * r.T_p, 1e-10);
  // Above the coupling point t = 1.
  for (double lam : {0.87, 0.9, 0.93, 0.97, 0.999}) {
    r = Eval(p, 400.0, 400.0 * lam);
    EXPECT_NEAR(r.T_t, r.T_p, 1e-12) << lam;
    EXPECT_GT(r.T_p, 0.0) << lam;
  }
  // Closing segment: the cubic Hermite from C(0.95) = 1/35² with the table's slope −2K'/K³
  // (K' = the pchip end slope at 0.95: ((2·0.05 + 0.03)·190 − 0.05·100)/0.08 = 246.25) to
  // C(1) = 0 with the secant slope; at its midpoint C = C(0.95)/2 + h/8 (C'(0.95) − C'(1)).
  const double C95 = 1.0 / (35.0 * 35.0);
  const double dC95 = -2.0 * 246.25 / (35.0 * 35.0 * 35.0), dC1 = -C95 / 0.05;
  EXPECT_NEAR(CapacityFactor(p, 0.975), 0.5 * C95 + 0.05 / 8 * (dC95 - dC1), 1e-15);
}

// C(λ) is C¹ on [0, 1]: at every table point and at the start of the closing segment the
// slope from the left equals the slope from the right (AD), and it decreases throughout
// (K increases), so T_p never rises with the turbine speed.
TEST(TorqueConverter, CapacityFactorIsCOneAndMonotone) {
  const TorqueConverterParams p = K15();
  auto slope = [&](double lam) { return CapacityFactor(p, AD(lam, 1, 0)).derivatives()(0); };
  for (double lam : p.lambda) {
    if (lam == 0.0) continue;
    const double l = slope(lam - 1e-9), r = slope(lam + 1e-9);
    EXPECT_NEAR(l, r, 1e-6 * std::abs(l) + 1e-9) << lam;  // |C'| is 1e-4 … 2e-2
  }
  double prev = CapacityFactor(p, 0.0);
  for (int k = 1; k <= 2000; ++k) {
    const double c = CapacityFactor(p, k / 2000.0);
    EXPECT_LE(c, prev + 1e-17) << k / 2000.0;  // rounding on the flat start (K = 15, 15)
    prev = c;
  }
}

TEST(TorqueConverter, CapacityVanishesAtSynchronousSpeed) {
  const TorqueConverterParams p = K15();
  EXPECT_EQ(CapacityFactor(p, 1.0), 0.0);
  const ConverterTorques<double> r = Eval(p, 300.0, 300.0);
  EXPECT_EQ(r.T_p, 0.0);
  EXPECT_EQ(r.T_t, 0.0);
}

TEST(TorqueConverter, ContinuousInValueAndSlopeThroughLambdaOne) {
  const TorqueConverterParams p = K15();
  const double wp = 300.0, eps = 1e-7;
  const Jac below = EvalAD(p, wp, wp * (1.0 - eps));  // forward branch
  const Jac above = EvalAD(p, wp, wp * (1.0 + eps));  // reverse-flow branch
  EXPECT_GT(below.Tp, 0.0);
  EXPECT_LT(above.Tp, 0.0);
  // |T_p| ≈ |C'(1)| ω_p · ω_p ε = 1.5e-4 N·m on both sides: no jump.
  EXPECT_NEAR(below.Tp, 0.0, 2e-4);
  EXPECT_NEAR(above.Tp, 0.0, 2e-4);
  EXPECT_NEAR(below.Tp, -above.Tp, 1e-9);
  EXPECT_NEAR(below.Tt, above.Tt, 4e-4);
  // C'(1) = −C(0.95)/0.05; ∂T_p/∂ω_t = C'(1) ω_p, ∂T_p/∂ω_p = −C'(1) ω_t on both sides.
  const double dC1 = -(1.0 / (35.0 * 35.0)) / 0.05;
  EXPECT_NEAR(below.dTp_dwt, dC1 * wp, 1e-5);
  EXPECT_NEAR(above.dTp_dwt, dC1 * wp, 1e-5);
  EXPECT_NEAR(below.dTp_dwp, -dC1 * wp, 1e-5);
  EXPECT_NEAR(above.dTp_dwp, -dC1 * wp, 1e-5);
  // t = 1 there, so T_t has the same slopes.
  EXPECT_NEAR(below.dTt_dwt, above.dTt_dwt, 1e-5);
  EXPECT_NEAR(below.dTt_dwp, above.dTt_dwp, 1e-5);
}

TEST(TorqueConverter, ReverseFlowWhenCoasting) {
  const TorqueConverterParams p = K15();
  // λ = 2: T_p = T_t = −C(0.5) ω_t².
  const ConverterTorques<double> r = Eval(p, 150.0, 300.0);
  EXPECT_NEAR(r.T_p, -std::pow(300.0 / 15.7, 2), 1e-10);
  EXPECT_DOUBLE_EQ(r.T_t, r.T_p);
}

TEST(TorqueConverter, SignsPumpAbsorbsWhenDriving) {
  const TorqueConverterParams p = K15();
  for (double lam : {0.0, 0.3, 0.8, 0.95}) {
    const ConverterTorques<double> r = Eval(p, 250.0, 250.0 * lam);
    EXPECT_GT(r.T_p, 0.0) << lam;  // load on the engine (eq A.1)
    EXPECT_GT(r.T_t, 0.0) << lam;  // drives the gearbox
    EXPECT_GE(r.T_t, r.T_p) << lam;
  }
  const ConverterTorques<double> coast = Eval(p, 100.0, 250.0);
  EXPECT_LT(coast.T_p, 0.0);  // the turbine drives the engine (engine braking)
  EXPECT_LT(coast.T_t, 0.0);  // and brakes the gearbox
}

TEST(TorqueConverter, FiniteAtStandstillOfEitherElement) {
  const TorqueConverterParams p = K15();
  const std::vector<std::pair<double, double>> cases = {
      {0.0, 0.0},   {0.0, 1e-9},  {1e-9, 0.0}, {0.0, 1e-5},  {1e-5, 0.0}, {0.0, 100.0},
      {0.0, -100.0}, {100.0, 0.0}, {-100.0, 0.0}, {1e-300, 1e-300}, {-0.0, -0.0}};
  for (const auto& c : cases) {
    const Jac j = EvalAD(p, c.first, c.second);
    for (double v : {j.Tp, j.Tt, j.dTp_dwp, j.dTp_dwt, j.dTt_dwp, j.dTt_dwt})
      EXPECT_TRUE(std::isfinite(v)) << c.first << " " << c.second;
  }
  // Pump at rest, turbine turning: reverse flow with C(0).
  const ConverterTorques<double> r = Eval(p, 0.0, 100.0);
  EXPECT_NEAR(r.T_p, -1e4 / 225.0, 1e-10);
  EXPECT_DOUBLE_EQ(r.T_t, r.T_p);
  // Both at rest: no torque, no slope.
  const Jac z = EvalAD(p, 0.0, 0.0);
  EXPECT_EQ(z.Tp, 0.0);
  EXPECT_EQ(z.dTp_dwp, 0.0);
  EXPECT_EQ(z.dTp_dwt, 0.0);
}

TEST(TorqueConverter, ContinuousAcrossQuadrantBoundaries) {
  const TorqueConverterParams p = K15();
  const double e = 1e-8;
  // ω_t = 0 with ω_p > 0 (λ → 0 from both sides).
  ConverterTorques<double> a = Eval(p, 200.0, e), b = Eval(p, 200.0, -e);
  EXPECT_NEAR(a.T_p, b.T_p, 1e-6);
  EXPECT_NEAR(a.T_t, b.T_t, 1e-6);
  // ω_p = 0 with ω_t > 0 and with ω_t < 0.
  for (double wt : {150.0, -150.0}) {
    a = Eval(p, e, wt);
    b = Eval(p, -e, wt);
    EXPECT_NEAR(a.T_p, b.T_p, 1e-6) << wt;
    EXPECT_NEAR(a.T_t, b.T_t, 1e-6) << wt;
  }
  // ω_t = 0 with ω_p < 0.
  a = Eval(p, -200.0, e);
  b = Eval(p, -200.0, -e);
  EXPECT_NEAR(a.T_p, b.T_p, 1e-6);
  EXPECT_NEAR(a.T_t, b.T_t, 1e-6);
}

TEST(TorqueConverter, TurbineBackwardsBrakesBoth) {
  const TorqueConverterParams p = K15();
  const ConverterTorques<double> r = Eval(p, 200.0, -50.0);
  const double C0 = 1.0 / 225.0;
  EXPECT_NEAR(r.T_p, C0 * (200.0 * 200.0 + 50.0 * 50.0), 1e-10);
  EXPECT_NEAR(r.T_t, C0 * (2.0 * 200.0 * 200.0 + 50.0 * 50.0), 1e-10);
  EXPECT_GT(r.T_p, 0.0);  // opposes ω_p > 0
  EXPECT_GT(r.T_t, 0.0);  // opposes ω_t < 0
}

TEST(TorqueConverter, OddExtension) {
  const TorqueConverterParams p = K15();
  for (const auto& c : std::vector<std::pair<double, double>>{
           {200.0, 50.0}, {200.0, 250.0}, {0.0, 80.0}, {200.0, -30.0}}) {
    const ConverterTorques<double> a = Eval(p, c.first, c.second);
    const ConverterTorques<double> b = Eval(p, -c.first, -c.second);
    EXPECT_DOUBLE_EQ(b.T_p, -a.T_p);
    EXPECT_DOUBLE_EQ(b.T_t, -a.T_t);
  }
}

TEST(TorqueConverter, AutoDiffMatchesCentralDifferences) {
  const TorqueConverterParams p = K15();
  // Points inside table intervals (no knot within ±h), on every branch.
  const std::vector<std::pair<double, double>> pts = {
      {200.0, 10.0},  {250.0, 113.0}, {300.0, 247.0}, {300.0, 268.0}, {300.0, 291.0},
      {120.0, 310.0}, {40.0, 310.0},  {200.0, -37.0}, {-180.0, 90.0}, {-150.0, -65.0},
      {1e-3, 2.0}};
  for (const auto& c : pts) {
    const double wp = c.first, wt = c.second;
    const double h = 1e-6 * (1.0 + std::abs(wp) + std::abs(wt));
    const Jac j = EvalAD(p, wp, wt);
    const ConverterTorques<double> pp = Eval(p, wp + h, wt), pm = Eval(p, wp - h, wt);
    const ConverterTorques<double> tp = Eval(p, wp, wt + h), tm = Eval(p, wp, wt - h);
    const double scale = 1e-6 * (1.0 + std::abs(wp) + std::abs(wt));
    EXPECT_NEAR(j.dTp_dwp, (pp.T_p - pm.T_p) / (2 * h), scale) << wp << " " << wt;
    EXPECT_NEAR(j.dTp_dwt, (tp.T_p - tm.T_p) / (2 * h), scale) << wp << " " << wt;
    EXPECT_NEAR(j.dTt_dwp, (pp.T_t - pm.T_t) / (2 * h), scale) << wp << " " << wt;
    EXPECT_NEAR(j.dTt_dwt, (tp.T_t - tm.T_t) / (2 * h), scale) << wp << " " << wt;
  }
}

TEST(TorqueConverter, ValidateAcceptsK15) { EXPECT_EQ(ErrorOf(K15()), ""); }

TEST(TorqueConverter, ValidateRejectsNonIncreasingLambda) {
  TorqueConverterParams p = K15();
  p.lambda[3] = p.lambda[2];
  EXPECT_EQ(ErrorOf(p), "tc.yaml: K_factor_rad_s_per_sqrtNm over lambda: axis must be strictly "
                        "increasing (entry 3)");
}

TEST(TorqueConverter, ValidateRejectsKFactorLength) {
  TorqueConverterParams p = K15();
  p.K_factor.pop_back();
  EXPECT_EQ(ErrorOf(p),
            "tc.yaml: K_factor_rad_s_per_sqrtNm over lambda: has 12 values for 13 axis points");
}

TEST(TorqueConverter, ValidateRejectsTorqueRatioLength) {
  TorqueConverterParams p = K15();
  p.torque_ratio.push_back(1.0);
  EXPECT_EQ(ErrorOf(p), "tc.yaml: torque_ratio over lambda: has 14 values for 13 axis points");
}

TEST(TorqueConverter, ValidateRejectsNegativeLambda) {
  TorqueConverterParams p = K15();
  p.lambda[0] = -0.1;
  EXPECT_NE(ErrorOf(p).find("tc.yaml: lambda[0]: must be >= 0, got -0.1"), std::string::npos);
}

TEST(TorqueConverter, ValidateRejectsLambdaReachingOne) {
  TorqueConverterParams p = K15();
  p.lambda.back() = 1.0;
  EXPECT_NE(ErrorOf(p).find("tc.yaml: lambda[12]: the last lambda must be below 1"), std::string::npos);
}

TEST(TorqueConverter, ValidateRejectsNonPositiveK) {
  TorqueConverterParams p = K15();
  p.K_factor[4] = 0.0;
  EXPECT_NE(ErrorOf(p).find("tc.yaml: K_factor_rad_s_per_sqrtNm[4]: must be > 0"),
            std::string::npos);
}

TEST(TorqueConverter, ValidateRejectsNonPositiveTorqueRatio) {
  TorqueConverterParams p = K15();
  p.torque_ratio[2] = -1.0;
  EXPECT_NE(ErrorOf(p).find("tc.yaml: torque_ratio[2]: must be > 0"), std::string::npos);
}

}  // namespace
}  // namespace wedgeshift
