// The creep form of a stuck clutch's wedge interface (MODEL.md §3, core/clutch/creep.h):
// where eq 21 peaks, the creep slip that carries a share, the exact implicit derivative, the
// softened share near the peak, and T_fw itself (λ/N at rest, damped when the block moves).
#include "core/clutch/creep.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/autodiff.h"
#include "core/common/parameter_seed.h"

namespace wedgeshift {
namespace {

// Root of μ(ω) = m by plain bisection on [0, hi] (independent of the Newton in creep.cc).
double Bisect(const ClutchParams& p, double m, double hi) {
  double lo = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (FrictionCoefficient(p, mid) < m ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ClutchParams Monotone() {  // no Stribeck decay: μ = μ_s tanh(ξ R_cp ω) rises to μ_s
  ClutchParams p;
  p.varsigma = 0.0;
  return p;
}

ClutchParams Sharp() {  // steep tanh: the peak comes close to μ_s
  ClutchParams p;
  p.xi = 5000.0;
  return p;
}

TEST(Creep, PeakOfTable1LawIsBelowMuS) {
  const ClutchParams p;
  const CreepLimit c = CreepLimitOf(p);
  // A brute-force scan of eq 21 (MODEL.md §3 note: the peak ≈ 0.123 near 0.25–0.3 rad/s).
  double best = 0.0, at = 0.0;
  for (int i = 1; i < 200000; ++i) {
    const double w = i * 1e-5;
    if (FrictionCoefficient(p, w) > best) best = FrictionCoefficient(p, w), at = w;
  }
  EXPECT_NEAR(c.mu_peak, best, 1e-12);
  EXPECT_NEAR(c.omega_peak, at, 2e-5);
  EXPECT_NEAR(c.mu_peak, 0.1232, 1e-4);
  EXPECT_LT(c.mu_peak, p.mu_s);
  EXPECT_NEAR(FrictionSlope(p, c.omega_peak), 0.0, 1e-6);
  EXPECT_NEAR(c.m_knee, kCreepKnee * c.mu_peak, 1e-15);
  EXPECT_NEAR(c.m_cap, kCreepCap * c.mu_peak, 1e-15);
  EXPECT_NEAR(FrictionCoefficient(p, c.omega_cap), c.m_cap, 1e-15);
  EXPECT_LT(c.omega_cap, c.omega_peak);
  EXPECT_GT(FrictionSlope(p, c.omega_cap), 0.0);
}

TEST(Creep, PeakOfOtherLaws) {
  // Monotone law: sup μ = μ_s, approached as tanh saturates.
  const CreepLimit m = CreepLimitOf(Monotone());
  EXPECT_NEAR(m.mu_peak, 0.14, 1e-12);
  EXPECT_NEAR(m.omega_cap, std::atanh(kCreepCap) / (100.0 * 0.105), 1e-9);
  // Steep tanh: the peak is near μ_s and at a small slip.
  const ClutchParams s = Sharp();
  const CreepLimit c = CreepLimitOf(s);
  EXPECT_GT(c.mu_peak, 0.135);
  EXPECT_LT(c.mu_peak, 0.14);
  EXPECT_NEAR(FrictionSlope(s, c.omega_peak), 0.0, 1e-6 * s.mu_s * s.xi * s.R_cp);
}

TEST(Creep, FrictionSlopeIsTheDerivativeOfEq21) {
  for (const ClutchParams& p : {ClutchParams(), Monotone(), Sharp()})
    for (double w : {0.0, 1e-3, 0.05, 0.2, 0.25, 0.7, 3.0, -0.1}) {
      const double h = 1e-7;
      const double fd = (FrictionCoefficient(p, w + h) - FrictionCoefficient(p, w - h)) / (2 * h);
      EXPECT_NEAR(FrictionSlope(p, w), fd, 1e-6 * std::max(1.0, std::abs(fd))) << w;
    }
}

TEST(Creep, CreepSlipCarriesTheShare) {
  for (const ClutchParams& p : {ClutchParams(), Monotone(), Sharp()}) {
    const CreepLimit c = CreepLimitOf(p);
    EXPECT_EQ(CreepSlipOf(p, c, 0.0), 0.0);
    for (double f : {1e-6, 0.01, 0.2, 0.5, 0.8, 0.95, 0.98, 0.99}) {
      const double m = f * c.mu_peak;
      const double w = CreepSlipOf(p, c, m);
      EXPECT_NEAR(FrictionCoefficient(p, w), m, 2e-16) << f;
      EXPECT_NEAR(w, Bisect(p, m, c.omega_peak), 1e-12 * std::max(1.0, w)) << f;
      EXPECT_LE(w, c.omega_cap);
    }
    // "|ω_cr| tiny" (MODEL.md §3): far inside the tanh zone for a small share.
    EXPECT_LT(CreepSlipOf(p, c, 0.01), 0.01 / (0.9 * p.mu_s * p.xi * p.R_cp));
  }
}

TEST(Creep, ImplicitDerivativeOfTheCreepSlip) {
  const ClutchParams p;
  const CreepLimit c = CreepLimitOf(p);
  for (double m : {0.001, 0.04, 0.1, 0.115, -0.06}) {
    const AD ma(m, 1, 0);
    const AD w = CreepSlip(p, c, ma);
    const double h = 1e-7;
    const double fd = (CreepSlip(p, c, m + h) - CreepSlip(p, c, m - h)) / (2 * h);
    EXPECT_NEAR(w.value(), CreepSlip(p, c, m), 1e-16);
    EXPECT_NEAR(w.derivatives()(0), fd, 1e-6 * std::abs(fd)) << m;
    EXPECT_NEAR(w.derivatives()(0), 1.0 / FrictionSlope(p, w.value()), 1e-12 * std::abs(fd)) << m;
  }
}

TEST(Creep, SoftenedShareIsExactBelowTheKneeMonotoneAndBounded) {
  const ClutchParams p;
  const CreepLimit c = CreepLimitOf(p);
  EXPECT_EQ(CreepShare(c, 0.5 * c.m_knee), 0.5 * c.m_knee);
  EXPECT_EQ(CreepShare(c, -c.m_knee), -c.m_knee);
  double prev = 0.0;
  for (double m = 0.0; m < 0.3; m += 1e-4) {
    const double e = CreepShare(c, m);
    EXPECT_GE(e, prev);
    EXPECT_LE(e, c.m_cap);
    EXPECT_EQ(CreepShare(c, -m), -e);  // odd
    prev = e;
  }
  // C¹ at the knee: the slopes on either side agree.
  const AD below = CreepShare(c, AD(c.m_knee * (1 - 1e-12), 1, 0));
  const AD above = CreepShare(c, AD(c.m_knee * (1 + 1e-12), 1, 0));
  EXPECT_NEAR(below.derivatives()(0), 1.0, 1e-15);
  EXPECT_NEAR(above.derivatives()(0), 1.0, 1e-9);
  // At the stick limit μ_s the share is still carried (the breakaway root ends it there).
  EXPECT_GT(CreepShare(c, p.mu_s), c.m_knee);
}

// The held interface at rest carries exactly the share λ/N, whatever the share (below or
// above the knee, both signs); a moving block meets μ(ω_cr − θ̇_wb) R_cp F_n (MODEL.md §3).
TEST(Creep, HeldInterfaceAtRestIsTheShareAndMovingIsDamped) {
  const ClutchParams p;
  const CreepLimit c = CreepLimitOf(p);
  const double F_n = 1650.0, cap = p.R_cp * F_n;
  for (double f : {0.0, 0.3, 0.87, 0.96, 1.05, 1.13}) {
    for (double sign : {+1.0, -1.0}) {
      const double share = sign * f * c.mu_peak * cap;
      EXPECT_NEAR(HeldInterfaceTorque(p, c, share, 0.0, F_n), share, 1e-12 * cap) << f;
      for (double rate : {0.01, -0.01, 0.2, -0.2}) {
        const double T = HeldInterfaceTorque(p, c, share, -rate, F_n);
        // Work of the interface on the block beyond the static share: taken out (for a large
        // rate near the peak the slide reaches the falling, Stribeck side of eq 21).
        if (std::abs(rate) < 0.1 || f < kCreepKnee)
          EXPECT_LT((T - share) * rate, 0.0) << "f " << f << " rate " << rate;
        if (f < kCreepKnee) {
          const double w_cr = sign * Bisect(p, f * c.mu_peak, c.omega_peak);
          EXPECT_NEAR(T, FrictionCoefficient(p, w_cr - rate) * cap, 1e-10 * cap) << f;
        }
      }
    }
  }
  // The damping slope at rest: ∂T_fw/∂θ̇_wb = −μ'(ω_cr) R_cp F_n (≈ 65 N·m·s/rad in (a)).
  const double share = 0.107 * cap;
  const AD w(0.0, 1, 0);
  const AD T = HeldInterfaceTorque(p, c, AD(share), w, AD(F_n));
  const double w_cr = Bisect(p, 0.107, c.omega_peak);
  EXPECT_NEAR(T.derivatives()(0), FrictionSlope(p, w_cr) * cap, 1e-9 * cap);
  EXPECT_GT(T.derivatives()(0), 50.0);
}

// d T_fw / d(share, ω_w, F_n) by AutoDiff (with the implicit derivative of ω_cr) against
// central differences, below, across and above the knee.
TEST(Creep, HeldInterfaceAutoDiffMatchesCentralDifferences) {
  const ClutchParams p;
  const CreepLimit c = CreepLimitOf(p);
  const double F_n = 1400.0, cap = p.R_cp * F_n;
  for (double f : {0.1, 0.6, 0.9, 0.97, 1.02, 1.1}) {
    for (double omega_w : {0.0, 0.03, -0.15}) {
      const std::vector<double> x = {f * c.mu_peak * cap, omega_w, F_n};
      std::vector<AD> xa;
      for (int i = 0; i < 3; ++i) xa.push_back(AD(x[i], 3, i));
      const AD T = HeldInterfaceTorque(p, c, xa[0], xa[1], xa[2]);
      EXPECT_EQ(T.value(), HeldInterfaceTorque(p, c, x[0], x[1], x[2]));
      for (int i = 0; i < 3; ++i) {
        const double h = 1e-6 * std::max(1e-2, std::abs(x[i]));
        std::vector<double> xp = x, xm = x;
        xp[i] += h;
        xm[i] -= h;
        const double fd = (HeldInterfaceTorque(p, c, xp[0], xp[1], xp[2]) -
                           HeldInterfaceTorque(p, c, xm[0], xm[1], xm[2])) / (2 * h);
        EXPECT_NEAR(T.derivatives()(i), fd, 1e-6 * std::max(1.0, std::abs(fd)))
            << "f " << f << " omega_w " << omega_w << " input " << i;
      }
    }
  }
}

// Parametric derivatives (issue 7): with SensAD and the parameters seeded (Par<SensAD>), the
// creep slip carries −(∂μ/∂p)/μ' (implicit function theorem) and the softened share's knee and
// cap carry dμ_peak/dp = ∂μ/∂p(ω_peak) (envelope theorem). Checked against central differences
// of the double functions with the creep limit recomputed from the perturbed parameters, for
// the five parameters of eq 21 and the state inputs together.
constexpr int kParams = 5;  // μ_s, μ_k, ς, ξ, R_cp: derivative directions 0..4
constexpr int kInputs = 3;  // the state inputs: directions 5..7
constexpr int kDirs = kParams + kInputs;

std::vector<const double*> ParameterAddresses(const ClutchParams& p) {
  return {&p.mu_s, &p.mu_k, &p.varsigma, &p.xi, &p.R_cp};
}

double& ParameterOf(ClutchParams& p, int k) {
  double* f[kParams] = {&p.mu_s, &p.mu_k, &p.varsigma, &p.xi, &p.R_cp};
  return *f[k];
}

SensAD Input(double v, int i) { return SensAD(v, kDirs, kParams + i); }

// Central difference of f(p, x) in parameter k (relative step) or input i (x[i]).
template <class F>
double CentralInParameter(const ClutchParams& p, const std::vector<double>& x, int k, F f) {
  ClutchParams up = p, down = p;
  const double h = 1e-6 * std::abs(ParameterOf(up, k));
  ParameterOf(up, k) += h;
  ParameterOf(down, k) -= h;
  return (f(up, x) - f(down, x)) / (2 * h);
}
template <class F>
double CentralInInput(const ClutchParams& p, const std::vector<double>& x, int i, F f) {
  const double h = 1e-6 * std::max(1e-2, std::abs(x[i]));
  std::vector<double> up = x, down = x;
  up[i] += h;
  down[i] -= h;
  return (f(p, up) - f(p, down)) / (2 * h);
}

// Every derivative direction of `ad` against the central differences of f (double), within
// 1e-6 of the largest |p_k ∂/∂p_k| or |∂/∂x_i| (scaled so the directions compare).
template <class F>
void ExpectDerivativesMatch(const ClutchParams& p, const std::vector<double>& x, const SensAD& ad,
                            F f, const std::string& what) {
  ASSERT_EQ(ad.derivatives().size(), kDirs) << what;
  ClutchParams q = p;
  std::vector<double> fd(kDirs, 0.0), ex(kDirs, 0.0);
  double norm = 0.0;
  for (int k = 0; k < kParams; ++k) {
    const double pk = ParameterOf(q, k);
    fd[k] = CentralInParameter(p, x, k, f) * pk;  // per relative change of p_k
    ex[k] = ad.derivatives()(k) * pk;
  }
  for (int i = 0; i < static_cast<int>(x.size()); ++i) {
    fd[kParams + i] = CentralInInput(p, x, i, f);
    ex[kParams + i] = ad.derivatives()(kParams + i);
  }
  for (double v : fd) norm = std::max(norm, std::abs(v));
  ASSERT_GT(norm, 0.0) << what;
  for (int d = 0; d < kParams + static_cast<int>(x.size()); ++d)
    EXPECT_NEAR(ex[d], fd[d], 1e-6 * norm) << what << ", direction " << d;
}

TEST(CreepParameters, CreepSlipCarriesTheImplicitParameterDerivative) {
  const ClutchParams p;
  const std::vector<const double*> addresses = ParameterAddresses(p);  // the scope keeps a pointer
  const ParameterSeedScope seeds(addresses, 0, kDirs);
  const CreepLimit c = CreepLimitOf(p);
  const auto f = [](const ClutchParams& q, const std::vector<double>& x) {
    return CreepSlip(q, CreepLimitOf(q), x[0]);
  };
  for (double m : {0.002, 0.04, 0.1, 0.12, -0.07}) {
    const SensAD w = CreepSlip(p, c, Input(m, 0));
    EXPECT_EQ(w.value(), CreepSlip(p, c, m));
    ExpectDerivativesMatch(p, {m}, w, f, "m_eff " + std::to_string(m));
    // μ_s acts at every share (μ'(0) = μ_s ξ R_cp): a zero here is a lost derivative.
    EXPECT_NE(w.derivatives()(0), 0.0);
  }
}

TEST(CreepParameters, KneeAndCapCarryThePeakDerivative) {
  const ClutchParams p;
  const std::vector<const double*> addresses = ParameterAddresses(p);  // the scope keeps a pointer
  const ParameterSeedScope seeds(addresses, 0, kDirs);
  const CreepLimit c = CreepLimitOf(p);
  // The knee and the cap themselves: fixed fractions of μ_peak, whose derivative is ∂μ/∂p at
  // the fixed ω_peak (the envelope theorem) — what CreepShare evaluates on SensAD.
  const SensAD mu_peak = FrictionCoefficient(p, SensAD(c.omega_peak, SensDerivVector::Zero(kDirs)));
  ExpectDerivativesMatch(p, {}, SensAD(kCreepKnee * mu_peak),
                         [](const ClutchParams& q, const std::vector<double>&) {
                           return CreepLimitOf(q).m_knee;
                         },
                         "m_knee");
  ExpectDerivativesMatch(p, {}, SensAD(kCreepCap * mu_peak),
                         [](const ClutchParams& q, const std::vector<double>&) {
                           return CreepLimitOf(q).m_cap;
                         },
                         "m_cap");
  // The softened share above the knee (and its sign mirror); below it m_eff = m exactly, so
  // the parameters drop out.
  const auto f = [](const ClutchParams& q, const std::vector<double>& x) {
    return CreepShare(CreepLimitOf(q), x[0]);
  };
  for (double r : {0.96, 0.98, 1.0, 1.1, -0.97, -1.05}) {
    const double m = r * c.mu_peak;
    const SensAD e = CreepShare(c, Input(m, 0), &p);
    EXPECT_EQ(e.value(), CreepShare(c, m));
    ExpectDerivativesMatch(p, {m}, e, f, "m/mu_peak " + std::to_string(r));
    EXPECT_NE(e.derivatives()(0), 0.0) << r;  // μ_s moves the peak
  }
  const SensAD below = CreepShare(c, Input(0.5 * c.m_knee, 0), &p);
  for (int k = 0; k < kParams; ++k) EXPECT_EQ(below.derivatives()(k), 0.0);
  EXPECT_EQ(below.derivatives()(kParams), 1.0);
}

TEST(CreepParameters, HeldInterfaceTorqueParameterAndStateDerivatives) {
  const ClutchParams p;
  const std::vector<const double*> addresses = ParameterAddresses(p);  // the scope keeps a pointer
  const ParameterSeedScope seeds(addresses, 0, kDirs);
  const CreepLimit c = CreepLimitOf(p);
  const auto f = [](const ClutchParams& q, const std::vector<double>& x) {
    return HeldInterfaceTorque(q, CreepLimitOf(q), x[0], x[1], x[2]);
  };
  const double F_n = 1400.0, cap = p.R_cp * F_n;
  for (double r : {0.3, 0.9, 0.97, 1.05, -0.6, -1.02})
    for (double omega_w : {0.0, 0.03, -0.15}) {
      const std::vector<double> x = {r * c.mu_peak * cap, omega_w, F_n};
      const SensAD T = HeldInterfaceTorque(p, c, Input(x[0], 0), Input(x[1], 1), Input(x[2], 2));
      EXPECT_EQ(T.value(), HeldInterfaceTorque(p, c, x[0], x[1], x[2]));
      ExpectDerivativesMatch(p, x, T, f,
                             "share/peak " + std::to_string(r) + " omega_w " +
                                 std::to_string(omega_w));
    }
}

}  // namespace
}  // namespace wedgeshift
