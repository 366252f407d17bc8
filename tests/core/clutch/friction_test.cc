#include "core/clutch/friction.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/autodiff.h"
#include "core/common/error.h"

namespace wedgeshift {
namespace {

// Records the keys a Serialize() visits and checks each default lies in its declared range.
struct KeyCollector {
  std::vector<std::string> keys;
  void Visit(const Quantity& q) {
    keys.push_back(q.key);
    const double v = *q.value / q.to_si;
    EXPECT_GE(v, q.min) << q.key;
    EXPECT_LE(v, q.max) << q.key;
  }
  void Visit(const Choice& c) {
    keys.push_back(c.key);
    EXPECT_NE(std::find(c.allowed.begin(), c.allowed.end(), *c.value), c.allowed.end()) << c.key;
  }
  void Visit(const Count& c) {
    keys.push_back(c.key);
    EXPECT_GE(*c.value, c.min) << c.key;
    EXPECT_LE(*c.value, c.max) << c.key;
  }
};

std::string ErrorOf(const ClutchParams& p) {
  try {
    p.Validate("clutch.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ClutchFriction, SerializeListsEveryKeyWithDefaultsInRange) {
  ClutchParams p;
  KeyCollector c;
  p.Serialize(&c);
  const std::vector<std::string> expected = {"mu_s",   "mu_k",         "varsigma_s_per_rad",
                                             "xi_s_per_m", "R_cp_m", "N_interfaces",
                                             "friction_law"};
  EXPECT_EQ(c.keys, expected);
  EXPECT_EQ(p.N, 8);
  EXPECT_EQ(p.friction_law, "stick_slip");
  EXPECT_FALSE(p.smooth());
}

TEST(ClutchFriction, ZeroAtZeroSlipAndKineticAtLargeSlip) {
  const ClutchParams p;
  EXPECT_EQ(SmoothFrictionCoefficient(p, 0.0), 0.0);
  // e^(−6·20) and 1 − tanh(210) are far below 1e-15.
  EXPECT_NEAR(SmoothFrictionCoefficient(p, 20.0), p.mu_k, 1e-15);
  EXPECT_NEAR(SmoothFrictionCoefficient(p, -20.0), -p.mu_k, 1e-15);
}

TEST(ClutchFriction, EnvelopeTendsToStaticCoefficient) {
  // μ/tanh(ξ ω R_cp) = μ_k[1 + (μ_s/μ_k − 1) e^(−ς|ω|)] → μ_s as ω → 0⁺ (eq 21 corrected).
  const ClutchParams p;
  const double w = 1e-7;
  // First-order deviation: (μ_s − μ_k) ς ω = 1.2e-8.
  EXPECT_NEAR(SmoothFrictionCoefficient(p, w) / std::tanh(p.xi * p.R_cp * w), p.mu_s, 2e-8);
  // Initial slope dμ/dω(0) = μ_s ξ R_cp.
  const AD x(0.0, 1, 0);
  EXPECT_NEAR(SmoothFrictionCoefficient(p, x).derivatives()(0), p.mu_s * p.xi * p.R_cp, 1e-12);
}

TEST(ClutchFriction, AnalyticValue) {
  // ω = 0.3: 0.12 (1 + (0.14/0.12 − 1) e^(−1.8)) tanh(100·0.3·0.105).
  const ClutchParams p;
  const double expected = 0.12 * (1.0 + (1.0 / 6.0) * std::exp(-1.8)) * std::tanh(3.15);
  EXPECT_NEAR(SmoothFrictionCoefficient(p, 0.3), expected, 1e-15);
  EXPECT_NEAR(expected, 0.122854, 1e-6);
}

TEST(ClutchFriction, PeakLiesBetweenKineticAndStatic) {
  // With Table 1 the tanh zone and the decay overlap: the peak is ≈ 0.123 near 0.3 rad/s.
  const ClutchParams p;
  double peak = 0.0, at = 0.0;
  for (int i = 1; i <= 20000; ++i) {
    const double w = 1e-4 * i;
    const double mu = SmoothFrictionCoefficient(p, w);
    if (mu > peak) { peak = mu; at = w; }
  }
  EXPECT_GT(peak, p.mu_k);
  EXPECT_LT(peak, p.mu_s);
  EXPECT_NEAR(peak, 0.1230, 5e-4);
  EXPECT_NEAR(at, 0.3, 0.05);
  // A Stribeck term that dominates the tanh zone brings the peak close to μ_s.
  ClutchParams sharp = p;
  sharp.xi = 1e4;
  double sharp_peak = 0.0;
  for (int i = 1; i <= 20000; ++i)
    sharp_peak = std::max(sharp_peak, SmoothFrictionCoefficient(sharp, 1e-5 * i));
  EXPECT_GT(sharp_peak, 0.138);
  EXPECT_LE(sharp_peak, p.mu_s);
}

TEST(ClutchFriction, OddInSlip) {
  const ClutchParams p;
  for (double w : {1e-6, 0.01, 0.1, 0.3, 1.0, 5.0, 100.0})
    EXPECT_DOUBLE_EQ(SmoothFrictionCoefficient(p, -w), -SmoothFrictionCoefficient(p, w)) << w;
}

TEST(ClutchFriction, AutoDiffMatchesCentralDifferences) {
  const ClutchParams p;
  const double h = 1e-6;
  for (double w : {-3.0, -0.4, -0.05, -1e-3, 1e-3, 0.02, 0.1, 0.3, 0.7, 2.0}) {
    const AD x(w, 1, 0);
    const double ad = SmoothFrictionCoefficient(p, x).derivatives()(0);
    const double fd = (SmoothFrictionCoefficient(p, w + h) - SmoothFrictionCoefficient(p, w - h)) / (2 * h);
    EXPECT_NEAR(ad, fd, 1e-6 * (1.0 + std::abs(fd))) << w;
  }
}

TEST(ClutchFriction, DerivativeContinuousThroughZero) {
  // Exact |ω| kept: μ is C¹ at 0, the AD slope on either side tends to μ_s ξ R_cp.
  const ClutchParams p;
  const AD left(-1e-9, 1, 0), right(1e-9, 1, 0);
  const double slope0 = p.mu_s * p.xi * p.R_cp;
  EXPECT_NEAR(SmoothFrictionCoefficient(p, left).derivatives()(0), slope0, 1e-7);
  EXPECT_NEAR(SmoothFrictionCoefficient(p, right).derivatives()(0), slope0, 1e-7);
}

ClutchParams SmoothLaw() {
  ClutchParams p;
  p.friction_law = "smooth";
  return p;
}
int Dir(double w) { return w >= 0.0 ? 1 : -1; }

TEST(ClutchFriction, ClutchTorqueUsesAllInterfaces) {
  // eq 20 at large slip: μ_k N R_cp F_n = 0.12·8·0.105·3300 = 332.64 N·m, either law.
  for (const ClutchParams& p : {ClutchParams{}, SmoothLaw()}) {
    EXPECT_NEAR(ClutchTorque(p, 20.0, 3300.0, 1), 332.64, 1e-9);
    EXPECT_NEAR(ClutchTorque(p, -20.0, 3300.0, -1), -332.64, 1e-9);
    EXPECT_EQ(ClutchTorque(p, 5.0, 0.0, 1), 0.0);
  }
  const ClutchParams p = SmoothLaw();
  EXPECT_EQ(ClutchTorque(p, 0.0, 3300.0, 1), 0.0);  // the smooth law's hole at zero slip
  for (double w : {-1.0, 0.05, 0.3}) {
    const double mu = SmoothFrictionCoefficient(p, w);
    EXPECT_NEAR(ClutchTorque(p, w, 1500.0, Dir(w)), mu * 8 * 0.105 * 1500.0, 1e-12) << w;
  }
}

TEST(ClutchFriction, SlipLawStartsAtTheStaticCoefficient) {
  // stick_slip law (MODEL.md §3 revised): μ(0±) = ±μ_s, so the torque at break-away equals the
  // static capacity μ_s N R_cp F_n; analytic value and the fall to μ_k.
  const ClutchParams p;
  EXPECT_DOUBLE_EQ(SlipFrictionCoefficient(p, 0.0, +1), p.mu_s);
  EXPECT_DOUBLE_EQ(SlipFrictionCoefficient(p, 0.0, -1), -p.mu_s);
  EXPECT_DOUBLE_EQ(ClutchTorque(p, 0.0, 3300.0, -1), -p.mu_s * 8 * 0.105 * 3300.0);
  const double expected = 0.12 * (1.0 + (1.0 / 6.0) * std::exp(-1.8));
  EXPECT_NEAR(SlipFrictionCoefficient(p, 0.3, 1), expected, 1e-15);
  EXPECT_NEAR(SlipFrictionCoefficient(p, -0.3, -1), -expected, 1e-15);
  EXPECT_NEAR(SlipFrictionCoefficient(p, 20.0, 1), p.mu_k, 1e-15);
  // Monotone from μ_s down to μ_k: no value above the static one (no second step).
  double prev = p.mu_s;
  for (int i = 1; i <= 1000; ++i) {
    const double mu = SlipFrictionCoefficient(p, 0.01 * i, 1);
    EXPECT_LE(mu, prev);
    EXPECT_GE(mu, p.mu_k);
    prev = mu;
  }
  // Its AD slope against central differences (inside a slip phase, and at its start).
  for (double w : {1e-3, 0.2, 2.0}) {
    const AD x(w, 1, 0);
    const double h = 1e-6;
    const double fd = (SlipFrictionCoefficient(p, w + h, 1) - SlipFrictionCoefficient(p, w - h, 1)) / (2 * h);
    EXPECT_NEAR(SlipFrictionCoefficient(p, x, 1).derivatives()(0), fd, 1e-8) << w;
  }
  // At the phase's start the derivative is the forward one, −ς (μ_s − μ_k); behind it (d ω < 0,
  // an event not yet located) μ stays at μ_s.
  const double h = 1e-7;
  const double fwd = (SlipFrictionCoefficient(p, h, 1) - SlipFrictionCoefficient(p, 0.0, 1)) / h;
  EXPECT_NEAR(SlipFrictionCoefficient(p, AD(0.0, 1, 0), 1).derivatives()(0), fwd, 1e-6);
  EXPECT_DOUBLE_EQ(SlipFrictionCoefficient(p, -0.5, 1), p.mu_s);
}

TEST(ClutchFriction, WedgeInterfaceIsOneInterface) {
  const ClutchParams p = SmoothLaw();
  for (double w : {-2.0, -0.1, 0.2, 10.0}) {
    EXPECT_NEAR(WedgeInterfaceTorque(p, w, 2000.0), ClutchTorque(p, w, 2000.0, Dir(w)) / p.N, 1e-12);
    EXPECT_NEAR(WedgeInterfaceTorque(p, w, 2000.0),
                SmoothFrictionCoefficient(p, w) * 0.105 * 2000.0, 1e-12);
  }
}

TEST(ClutchFriction, TorqueGradientBySlipAndForce) {
  const ClutchParams p = SmoothLaw();
  const double w = 0.25, F = 2500.0, h = 1e-6, hF = 1e-3;
  const AD x(w, 2, 0), f(F, 2, 1);
  const AD T = ClutchTorque(p, x, f, 1);
  const double d_w = (ClutchTorque(p, w + h, F, 1) - ClutchTorque(p, w - h, F, 1)) / (2 * h);
  const double d_F = (ClutchTorque(p, w, F + hF, 1) - ClutchTorque(p, w, F - hF, 1)) / (2 * hF);
  EXPECT_NEAR(T.value(), ClutchTorque(p, w, F, 1), 1e-12);
  EXPECT_NEAR(T.derivatives()(0), d_w, 1e-5 * std::abs(d_w));
  EXPECT_NEAR(T.derivatives()(1), d_F, 1e-8);
  const AD Tw = WedgeInterfaceTorque(p, x, f);
  EXPECT_NEAR(Tw.derivatives()(0), d_w / p.N, 1e-5 * std::abs(d_w));
}

TEST(ClutchFriction, ValidateAcceptsTable1) {
  EXPECT_EQ(ErrorOf(ClutchParams{}), "");
  ClutchParams equal;
  equal.mu_s = equal.mu_k;  // no Stribeck peak: allowed
  EXPECT_EQ(ErrorOf(equal), "");
}

TEST(ClutchFriction, ValidateRejectsStaticBelowKinetic) {
  ClutchParams p;
  p.mu_s = 0.10;
  const std::string e = ErrorOf(p);
  EXPECT_NE(e.find("clutch.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("mu_s"), std::string::npos) << e;
  EXPECT_NE(e.find("must be >= mu_k"), std::string::npos) << e;
}

TEST(ClutchFriction, ValidateRejectsNonPositiveKinetic) {
  ClutchParams p;
  p.mu_k = 0.0;
  const std::string e = ErrorOf(p);
  EXPECT_NE(e.find("clutch.yaml: mu_k: must be > 0, got 0"), std::string::npos) << e;
}

}  // namespace
}  // namespace wedgeshift
