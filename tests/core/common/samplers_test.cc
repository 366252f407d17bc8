// Samplers: Sobol' points against the published (Joe–Kuo) values and the net property, LHS
// stratification, Morris trajectory structure, Saltelli blocks, normal quantiles.
#include "core/common/samplers.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>


namespace wedgeshift {
namespace {

// scipy.stats.qmc.Sobol(d=2, scramble=False).random_base2(3) (Joe–Kuo directions): the
// documented example output.
TEST(Sobol, FirstPointsMatchPublishedValues) {
  const double expected[8][2] = {{0, 0},       {0.5, 0.5},     {0.75, 0.25},  {0.25, 0.75},
                                 {0.375, 0.375}, {0.875, 0.875}, {0.625, 0.125}, {0.125, 0.625}};
  const UnitPoints p = SobolPoints(2, 8, false, 0);
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 2; ++k) EXPECT_EQ(p[i][k], expected[i][k]) << "point " << i << " dim " << k;
}

// Dims 3-5 from Joe & Kuo's table (s, a, m = 2, 1, {1,3}; 3, 1, {1,3,1}; 3, 2, {1,1,1}),
// points 1-7 worked by hand (x_i = XOR of V_k over the bits of gray(i), V_k = m_k / 2^k, and for
// dim 3 V_3 = V_1 ^ V_1/4 ^ V_2 = 0.375 by the Bratley-Fox recurrence).
TEST(Sobol, HigherDimensionsMatchTheJoeKuoTableByHand) {
  const double expected[7][5] = {
      {0.5, 0.5, 0.5, 0.5, 0.5},         {0.75, 0.25, 0.25, 0.25, 0.75},
      {0.25, 0.75, 0.75, 0.75, 0.25},    {0.375, 0.375, 0.625, 0.875, 0.375},
      {0.875, 0.875, 0.125, 0.375, 0.875}, {0.625, 0.125, 0.875, 0.625, 0.625},
      {0.125, 0.625, 0.375, 0.125, 0.125}};
  const UnitPoints p = SobolPoints(5, 8, false, 0);
  for (int i = 1; i < 8; ++i)
    for (int k = 0; k < 5; ++k) EXPECT_EQ(p[i][k], expected[i - 1][k]) << "point " << i << " dim " << k;
}

// Every dimension: the first 2^m points put exactly one point in each interval [j/2^m,
// (j+1)/2^m) (a (0, m, 1)-net); dims 1-2 together are a (0, m, 2)-net (one point per
// elementary box of area 2^-m). Scrambling keeps both.
void CheckNets(bool scramble) {
  const int m = 8, n = 1 << m;
  const UnitPoints p = SobolPoints(kSobolMaxDims, n, scramble, 42);
  for (int k = 0; k < kSobolMaxDims; ++k) {
    std::set<long> cells;
    for (const auto& x : p) cells.insert(static_cast<long>(std::floor(x[k] * n)));
    EXPECT_EQ(cells.size(), static_cast<std::size_t>(n)) << "dim " << k;
  }
  for (int a = 0; a <= m; ++a) {
    std::set<std::pair<long, long>> boxes;
    for (const auto& x : p)
      boxes.insert({static_cast<long>(std::floor(x[0] * (1 << a))), static_cast<long>(std::floor(x[1] * (1 << (m - a))))});
    EXPECT_EQ(boxes.size(), static_cast<std::size_t>(n)) << "boxes 2^-" << a << " x 2^-" << m - a;
  }
}

TEST(Sobol, NetPropertyUnscrambled) { CheckNets(false); }
TEST(Sobol, NetPropertyScrambled) { CheckNets(true); }

TEST(Sobol, ScrambleIsSeededAndChangesThePoints) {
  const UnitPoints a = SobolPoints(3, 16, true, 1), b = SobolPoints(3, 16, true, 1),
                   c = SobolPoints(3, 16, true, 2), plain = SobolPoints(3, 16, false, 1);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, plain);
  EXPECT_NE(a[0][0], 0.0);  // the origin is scrambled away
}

TEST(LatinHypercube, EachStratumHoldsOnePointPerDimension) {
  for (int candidates : {1, 10}) {
    const long n = 37;
    const UnitPoints p = LatinHypercube(4, n, 5, candidates);
    ASSERT_EQ(p.size(), static_cast<std::size_t>(n));
    for (int k = 0; k < 4; ++k) {
      std::set<long> strata;
      for (const auto& x : p) {
        EXPECT_GE(x[k], 0.0);
        EXPECT_LT(x[k], 1.0);
        strata.insert(static_cast<long>(std::floor(x[k] * n)));
      }
      EXPECT_EQ(strata.size(), static_cast<std::size_t>(n)) << "dim " << k << ", candidates " << candidates;
    }
  }
}

TEST(LatinHypercube, MaximinKeepsTheBestOfItsCandidates) {
  const UnitPoints first = LatinHypercube(3, 20, 9, 1);
  const UnitPoints best = LatinHypercube(3, 20, 9, 30);
  // The first candidate of the maximin run is the plain design of the same seed.
  EXPECT_GE(MinPairDistance(best), MinPairDistance(first));
  EXPECT_EQ(LatinHypercube(3, 20, 9, 30), best);
}

TEST(LatinHypercube, ScaledToABoxKeepsOnePointPerStratumAndIsSeeded) {
  // The optimiser's multi-start points: the unit design mapped onto [0, 1] x [-1, 1].
  const auto a = ScaleToBox(LatinHypercube(2, 10, 7, 1), {0.0, -1.0}, {1.0, 1.0});
  EXPECT_EQ(a, ScaleToBox(LatinHypercube(2, 10, 7, 1), {0.0, -1.0}, {1.0, 1.0}));
  for (std::size_t i = 0; i < 2; ++i) {
    std::vector<int> hits(10, 0);
    for (const auto& p : a) {
      const double u = i == 0 ? p[0] : (p[1] + 1.0) / 2.0;
      ASSERT_GE(u, 0.0);
      ASSERT_LT(u, 1.0);
      ++hits[static_cast<int>(u * 10)];
    }
    for (int h : hits) EXPECT_EQ(h, 1);
  }
  EXPECT_NE(LatinHypercube(1, 10, 8, 1), LatinHypercube(1, 10, 7, 1));
}

TEST(Halton, FirstPointsAreTheRadicalInverses) {
  // Bases 2 and 3: 1 -> (1/2, 1/3), 2 -> (1/4, 2/3), 3 -> (3/4, 1/9).
  const std::vector<double> a = HaltonPoint(0, 2), b = HaltonPoint(1, 2), c = HaltonPoint(2, 2);
  EXPECT_DOUBLE_EQ(a[0], 0.5);
  EXPECT_DOUBLE_EQ(a[1], 1.0 / 3);
  EXPECT_DOUBLE_EQ(b[0], 0.25);
  EXPECT_DOUBLE_EQ(b[1], 2.0 / 3);
  EXPECT_DOUBLE_EQ(c[0], 0.75);
  EXPECT_DOUBLE_EQ(c[1], 1.0 / 9);
  EXPECT_THROW(HaltonPoint(0, 33), std::invalid_argument);
}

TEST(Morris, TrajectoryStructure) {
  const int d = 5, p = 4;
  const long r = 12;
  std::vector<int> changed;
  const UnitPoints u = MorrisTrajectories(d, r, p, 3, &changed);
  ASSERT_EQ(u.size(), static_cast<std::size_t>(r * (d + 1)));
  ASSERT_EQ(changed.size(), static_cast<std::size_t>(r * d));
  const double delta = p / (2.0 * (p - 1));
  for (long t = 0; t < r; ++t) {
    std::set<int> seen;
    for (int s = 0; s < d; ++s) {
      const auto& a = u[t * (d + 1) + s];
      const auto& b = u[t * (d + 1) + s + 1];
      int diffs = 0;
      for (int k = 0; k < d; ++k) {
        const double lv = a[k] * (p - 1);
        EXPECT_NEAR(lv, std::round(lv), 1e-12) << "off the grid";
        if (a[k] != b[k]) {
          ++diffs;
          EXPECT_EQ(k, changed[t * d + s]);
          EXPECT_NEAR(std::abs(b[k] - a[k]), delta, 1e-12);
        }
      }
      EXPECT_EQ(diffs, 1);
      seen.insert(changed[t * d + s]);
    }
    EXPECT_EQ(seen.size(), static_cast<std::size_t>(d)) << "each coordinate moves once";
  }
}

TEST(Saltelli, BlocksAreABThenABk) {
  const int d = 3;
  const UnitPoints u = SaltelliDesign(d, 8, true, 4);
  ASSERT_EQ(u.size(), 8u * (d + 2));
  for (int i = 0; i < 8; ++i) {
    const auto& A = u[i * (d + 2)];
    const auto& B = u[i * (d + 2) + 1];
    for (int k = 0; k < d; ++k) {
      const auto& AB = u[i * (d + 2) + 2 + k];
      for (int j = 0; j < d; ++j) EXPECT_EQ(AB[j], j == k ? B[j] : A[j]);
    }
  }
}

TEST(FullFactorial, GridOrderAndEndpoints) {
  const UnitPoints g = FullFactorial({3, 2}, {true, false});
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(g[0], (std::vector<double>{0.0, 0.25}));
  EXPECT_EQ(g[1], (std::vector<double>{0.0, 0.75}));
  EXPECT_EQ(g[2], (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(g[5], (std::vector<double>{1.0, 0.75}));
}

TEST(NormalQuantile, KnownValues) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-13);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(NormalQuantile(0.001), -3.090232306167814, 1e-12);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.361340902404056, 1e-10);
}

}  // namespace
}  // namespace wedgeshift
