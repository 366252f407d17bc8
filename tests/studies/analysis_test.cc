// Analysis on functions with known answers: Sobol' indices of the Ishigami function within
// their bootstrap intervals of the analytic values, Morris on linear and interacting
// functions, the Pareto filter on sets with a known front, main effects, correlations.
#include "studies/analysis.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/common/samplers.h"

namespace wedgeshift {
namespace {

double Ishigami(double x1, double x2, double x3) {
  const double a = 7, b = 0.1;
  return std::sin(x1) + a * std::sin(x2) * std::sin(x2) + b * std::pow(x3, 4) * std::sin(x1);
}

// Analytic (Ishigami & Homma 1990; a = 7, b = 0.1, x_i ~ U(-π, π)):
// V = a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2, V1 = (1 + bπ⁴/5)²/2, V2 = a²/8, V13 = b²π⁸(1/18 − 1/50).
TEST(Sobol, IshigamiIndicesWithinTheirBootstrapIntervals) {
  const double pi = M_PI, a = 7, b = 0.1;
  const double V1 = 0.5 * std::pow(1 + b * std::pow(pi, 4) / 5, 2), V2 = a * a / 8;
  const double V13 = b * b * std::pow(pi, 8) * (1.0 / 18 - 1.0 / 50);
  const double V = V1 + V2 + V13;
  const double S[3] = {V1 / V, V2 / V, 0.0}, ST[3] = {(V1 + V13) / V, V2 / V, V13 / V};
  EXPECT_NEAR(S[0], 0.3139, 1e-4);
  EXPECT_NEAR(ST[2], 0.2437, 1e-4);

  const int d = 3;
  const long N = 4096;
  const UnitPoints u = SaltelliDesign(d, N, true, 11);
  std::vector<double> y;
  for (const auto& p : u) y.push_back(Ishigami(-pi + 2 * pi * p[0], -pi + 2 * pi * p[1], -pi + 2 * pi * p[2]));
  const SobolIndices s = ComputeSobol(y, d, 500, 3);
  EXPECT_EQ(s.blocks, N);
  for (int k = 0; k < d; ++k) {
    EXPECT_LE(s.S1_lo[k], S[k]) << "S1 x" << k + 1 << " = " << s.S1[k];
    EXPECT_GE(s.S1_hi[k], S[k]) << "S1 x" << k + 1 << " = " << s.S1[k];
    EXPECT_LE(s.ST_lo[k], ST[k]) << "ST x" << k + 1 << " = " << s.ST[k];
    EXPECT_GE(s.ST_hi[k], ST[k]) << "ST x" << k + 1 << " = " << s.ST[k];
    EXPECT_LT(s.S1_hi[k] - s.S1_lo[k], 0.15);  // the intervals say something
    EXPECT_LT(s.ST_hi[k] - s.ST_lo[k], 0.15);
  }
}

TEST(Sobol, NaNBlocksAreDropped) {
  const int d = 2;
  const UnitPoints u = SaltelliDesign(d, 64, true, 1);
  std::vector<double> y;
  for (const auto& p : u) y.push_back(p[0] + 2 * p[1]);
  y[5] = std::nan("");  // block 1
  const SobolIndices s = ComputeSobol(y, d, 50, 1);
  EXPECT_EQ(s.blocks, 63);
  // Additive: S1 = ST; x2 carries 4/5 of the variance.
  EXPECT_NEAR(s.S1[1], 0.8, 0.1);
  EXPECT_NEAR(s.ST[1], 0.8, 0.1);
}

TEST(Morris, LinearFunctionHasExactEffectsAndZeroSpread) {
  const int d = 3;
  std::vector<int> changed;
  const UnitPoints u = MorrisTrajectories(d, 10, 4, 2, &changed);
  std::vector<double> y;
  for (const auto& p : u) y.push_back(3 * p[0] - 2 * p[1] + 0 * p[2]);
  const MorrisIndices m = ComputeMorris(u, changed, y, d);
  EXPECT_NEAR(m.mu_star[0], 3, 1e-12);
  EXPECT_NEAR(m.mu[1], -2, 1e-12);
  EXPECT_NEAR(m.mu_star[1], 2, 1e-12);
  EXPECT_NEAR(m.mu_star[2], 0, 1e-12);
  for (int k = 0; k < d; ++k) EXPECT_NEAR(m.sigma[k], 0, 1e-12);
  EXPECT_EQ(m.effects[0], 10);
}

TEST(Morris, InteractionShowsAsSpread) {
  const int d = 2;
  std::vector<int> changed;
  const UnitPoints u = MorrisTrajectories(d, 20, 4, 5, &changed);
  std::vector<double> y;
  for (const auto& p : u) y.push_back(p[0] * p[1]);
  const MorrisIndices m = ComputeMorris(u, changed, y, d);
  EXPECT_GT(m.sigma[0], 0.1);
  EXPECT_GT(m.sigma[1], 0.1);
}

TEST(Pareto, QuarterCircleFrontWithDominatedInterior) {
  std::vector<std::vector<double>> pts;
  std::vector<std::size_t> expected;
  for (int i = 0; i <= 10; ++i) {
    const double t = M_PI / 2 * i / 10;
    expected.push_back(pts.size());
    pts.push_back({std::cos(t), std::sin(t)});
    pts.push_back({1.1 * std::cos(t) + 0.01, 1.1 * std::sin(t) + 0.01});  // dominated
  }
  pts.push_back({std::nan(""), 0.0});  // skipped
  EXPECT_EQ(ParetoFront(pts, {true, true}), expected);
}

TEST(Pareto, MaximiseAndThreeObjectivesAndTies) {
  // Maximise both: the outer points win.
  const std::vector<std::vector<double>> two = {{1, 1}, {2, 0.5}, {0.5, 2}, {0.4, 0.4}, {2, 0.5}};
  EXPECT_EQ(ParetoFront(two, {false, false}), (std::vector<std::size_t>{0, 1, 2, 4}));
  // Three objectives, minimise: (1,1,1) dominates (2,2,2); the others trade off.
  const std::vector<std::vector<double>> three = {{1, 1, 1}, {2, 2, 2}, {0, 3, 3}, {3, 0, 3}, {3, 3, 0}, {1, 1, 2}};
  EXPECT_EQ(ParetoFront(three, {true, true, true}), (std::vector<std::size_t>{0, 2, 3, 4}));
  // Mixed senses: minimise time, maximise margin.
  const std::vector<std::vector<double>> mixed = {{0.3, 0.1}, {0.4, 0.3}, {0.5, 0.2}};
  EXPECT_EQ(ParetoFront(mixed, {true, false}), (std::vector<std::size_t>{0, 1}));
}

TEST(MainEffect, LevelsOfAnAdditiveGrid) {
  const UnitPoints g = FullFactorial({3, 4}, {true, true});
  std::vector<double> x1, y;
  for (const auto& p : g) {
    x1.push_back(p[0]);
    y.push_back(2 * p[0] + p[1]);
  }
  const MainEffect me = ComputeMainEffect(x1, y);
  ASSERT_EQ(me.x.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(me.x[i], 0.5 * i);
    EXPECT_NEAR(me.mean[i], 2 * 0.5 * i + 0.5, 1e-12);  // mean of x2 over its 4 levels is 0.5
    EXPECT_EQ(me.count[i], 4);
  }
}

TEST(MainEffect, QuantileBinsForContinuousInputs) {
  const UnitPoints p = LatinHypercube(1, 100, 1, 1);
  std::vector<double> x, y;
  for (const auto& q : p) x.push_back(q[0]), y.push_back(q[0]);
  const MainEffect me = ComputeMainEffect(x, y, 5);
  ASSERT_EQ(me.x.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(me.count[i], 20);
    EXPECT_NEAR(me.mean[i], 0.1 + 0.2 * i, 0.01);
  }
}

TEST(Correlation, PearsonAndSpearman) {
  std::vector<double> x, y;
  for (int i = 0; i < 20; ++i) x.push_back(i), y.push_back(std::exp(0.3 * i));
  EXPECT_NEAR(SpearmanCorrelation(x, y), 1.0, 1e-12);
  EXPECT_LT(PearsonCorrelation(x, y), 0.95);
  std::vector<double> z;
  for (double v : x) z.push_back(-2 * v + 1);
  EXPECT_NEAR(PearsonCorrelation(x, z), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(PearsonCorrelation({1, 2}, {1, 2})));
}

}  // namespace
}  // namespace wedgeshift
