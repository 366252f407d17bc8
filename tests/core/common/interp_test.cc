// The monotone cubic (pchip) interpolants of core/common/interp.h, used for the engine map and
// the converter curves: through every table point, C¹ at the knots (finite differences of
// the slope from both sides agree, where the linear interpolant's jump), monotone where the
// data are, the AutoDiff slope equal to central differences, and a value worked by hand.
#include "core/common/interp.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/autodiff.h"

namespace wedgeshift {
namespace {

// Uneven spacing, a maximum (at x = 3), a flat stretch (5–6) and a steep rise: every branch
// of the slope formula.
const std::vector<double> kX = {0.0, 0.5, 1.5, 3.0, 4.0, 5.0, 6.0, 6.5, 9.0};
const std::vector<double> kY = {1.0, 1.2, 2.0, 2.5, 1.0, 0.5, 0.5, 4.0, 4.2};

double Slope1D(const std::vector<double>& x, const std::vector<double>& y, double v) {
  return Pchip1D(x, y, AD(v, 1, 0)).derivatives()(0);
}

// Central difference of the function, for a slope read without AD.
template <typename F>
double Fd(const F& f, double v, double h) { return (f(v + h) - f(v - h)) / (2 * h); }

TEST(Pchip1D, WorkedExample) {
  // x = 0, 1, 2; y = 0, 1, 3. Secants 1, 2. Knot slopes: 0.5 (end: (3·1 − 2)/2), 4/3 (harmonic
  // mean), 2.5 (end: (3·2 − 1)/2). At 0.5: 0/2 + 1/2 + (0.5 − 4/3)/8 = 19/48 (MATLAB's pchip).
  const std::vector<double> x = {0, 1, 2}, y = {0, 1, 3};
  EXPECT_NEAR(Pchip1D(x, y, 0.5), 19.0 / 48.0, 1e-15);
  EXPECT_NEAR(Pchip1DKnotSlope(x, y, 0), 0.5, 1e-15);
  EXPECT_NEAR(Pchip1DKnotSlope(x, y, 1), 4.0 / 3.0, 1e-15);
  EXPECT_NEAR(Pchip1DKnotSlope(x, y, 2), 2.5, 1e-15);
  EXPECT_NEAR(Slope1D(x, y, 1e-12), 0.5, 1e-9);
}

TEST(Pchip1D, ReproducesTheKnotsAndLinearData) {
  for (std::size_t k = 0; k < kX.size(); ++k) {
    EXPECT_DOUBLE_EQ(Pchip1D(kX, kY, kX[k]), kY[k]) << k;
    EXPECT_DOUBLE_EQ(Pchip1D(kX, kY, AD(kX[k], 1, 0)).value(), kY[k]) << k;
  }
  // Data on a line: every knot slope is the line's, so the cubic is the line.
  std::vector<double> y;
  for (double x : kX) y.push_back(3.0 - 0.7 * x);
  for (double v = 0.0; v <= 9.0; v += 0.173) EXPECT_NEAR(Pchip1D(kX, y, v), 3.0 - 0.7 * v, 1e-12) << v;
}

TEST(Pchip1D, ContinuousSlopeAtEveryInteriorKnot) {
  const double e = 1e-6, h = 1e-7;
  for (std::size_t k = 1; k + 1 < kX.size(); ++k) {
    auto f = [&](double v) { return Pchip1D(kX, kY, v); };
    const double left = Fd(f, kX[k] - e, h), right = Fd(f, kX[k] + e, h);
    EXPECT_NEAR(left, right, 1e-4) << "knot " << kX[k];
    EXPECT_NEAR(left, Pchip1DKnotSlope(kX, kY, k), 1e-4) << "knot " << kX[k];
    // The linear interpolant, for contrast: its slope jumps there (the test can fail).
    auto g = [&](double v) { return Interp1D(kX, kY, v); };
    EXPECT_GT(std::abs(Fd(g, kX[k] - e, h) - Fd(g, kX[k] + e, h)), 0.1) << "knot " << kX[k];
  }
}

TEST(Pchip1D, MonotoneDataStayMonotoneAndInRange) {
  // Increasing data with a near-step (0.1 → 10 over one short interval): a plain cubic spline
  // overshoots and dips here; the pchip stays between neighbouring values, never decreasing.
  const std::vector<double> x = {0, 1, 2, 2.2, 3, 5, 8}, y = {0, 0.05, 0.1, 10, 10.2, 10.2, 11};
  double prev = Pchip1D(x, y, 0.0);
  for (int k = 1; k <= 8000; ++k) {
    const double v = k * 1e-3, f = Pchip1D(x, y, v);
    EXPECT_GE(f, prev - 1e-13) << v;  // rounding of the Hermite sum on the flat stretch
    prev = f;
    const std::size_t i = FindInterval(x, v);
    EXPECT_GE(f, y[i] - 1e-12) << v;
    EXPECT_LE(f, y[i + 1] + 1e-12) << v;
  }
  // A flat stretch stays flat; the maximum of kY stays at its knot (no overshoot above 2.5).
  EXPECT_DOUBLE_EQ(Pchip1D(kX, kY, 5.5), 0.5);
  for (double v = 1.5; v <= 4.0; v += 0.01) EXPECT_LE(Pchip1D(kX, kY, v), 2.5 + 1e-12) << v;
}

TEST(Pchip1D, AutoDiffSlopeEqualsCentralDifferences) {
  for (double v = 0.03; v < 9.0; v += 0.137) {
    auto f = [&](double q) { return Pchip1D(kX, kY, q); };
    EXPECT_NEAR(Slope1D(kX, kY, v), Fd(f, v, 1e-6), 1e-6) << v;
  }
  // Clamped beyond the ends: the end value, zero slope.
  EXPECT_DOUBLE_EQ(Pchip1D(kX, kY, -1.0), 1.0);
  EXPECT_DOUBLE_EQ(Pchip1D(kX, kY, 12.0), 4.2);
  EXPECT_EQ(Slope1D(kX, kY, 12.0), 0.0);
}

// A 4 × 5 grid, z[j][i] at (x[i], y[j]).
const std::vector<double> kU = {0.0, 1.0, 2.5, 4.0};
const std::vector<double> kV = {0.0, 0.2, 0.5, 0.7, 1.0};
const std::vector<std::vector<double>> kZ = {{-10, -12, -15, -20},
                                             {5, 8, 7, 2},
                                             {30, 40, 45, 41},
                                             {40, 52, 60, 58},
                                             {50, 60, 75, 80}};

struct Grad {
  double f, du, dv;
};
Grad Eval2D(double u, double v) {
  const AD r = Pchip2D(kU, kV, kZ, AD(u, 2, 0), AD(v, 2, 1));
  return {r.value(), r.derivatives()(0), r.derivatives()(1)};
}

TEST(Pchip2D, ReproducesTheGridAndEachRow) {
  for (std::size_t j = 0; j < kV.size(); ++j)
    for (std::size_t i = 0; i < kU.size(); ++i) {
      EXPECT_DOUBLE_EQ(Pchip2D(kU, kV, kZ, kU[i], kV[j]), kZ[j][i]) << i << " " << j;
      EXPECT_DOUBLE_EQ(Eval2D(kU[i], kV[j]).f, kZ[j][i]) << i << " " << j;
    }
  // Along a grid row it is that row's 1-D pchip.
  for (double u = 0.0; u <= 4.0; u += 0.31)
    EXPECT_NEAR(Pchip2D(kU, kV, kZ, u, 0.5), Pchip1D(kU, kZ[2], u), 1e-12) << u;
}

TEST(Pchip2D, AutoDiffGradientEqualsCentralDifferences) {
  const double h = 1e-6;
  for (double u = 0.05; u < 4.0; u += 0.37)
    for (double v = 0.03; v < 1.0; v += 0.09) {  // off the knots (FD across one: O(h f''))
      const Grad g = Eval2D(u, v);
      const double fu = (Pchip2D(kU, kV, kZ, u + h, v) - Pchip2D(kU, kV, kZ, u - h, v)) / (2 * h);
      const double fv = (Pchip2D(kU, kV, kZ, u, v + h) - Pchip2D(kU, kV, kZ, u, v - h)) / (2 * h);
      EXPECT_NEAR(g.f, Pchip2D(kU, kV, kZ, u, v), 1e-12);
      EXPECT_NEAR(g.du, fu, 1e-5) << u << " " << v;
      EXPECT_NEAR(g.dv, fv, 1e-5) << u << " " << v;
    }
}

TEST(Pchip2D, ContinuousGradientAcrossGridLines) {
  const double e = 1e-8;
  for (std::size_t j = 1; j + 1 < kV.size(); ++j)  // across a row line, in v
    for (double u : {0.3, 1.7, 3.1}) {
      const Grad a = Eval2D(u, kV[j] - e), b = Eval2D(u, kV[j] + e);
      EXPECT_NEAR(a.dv, b.dv, 1e-5) << u << " " << kV[j];
      EXPECT_NEAR(a.du, b.du, 1e-5) << u << " " << kV[j];
    }
  for (std::size_t i = 1; i + 1 < kU.size(); ++i)  // across a column line, in u
    for (double v : {0.1, 0.35, 0.85}) {
      const Grad a = Eval2D(kU[i] - e, v), b = Eval2D(kU[i] + e, v);
      EXPECT_NEAR(a.du, b.du, 1e-5) << kU[i] << " " << v;
      EXPECT_NEAR(a.dv, b.dv, 1e-5) << kU[i] << " " << v;
    }
}

TEST(Pchip2D, ClampedBeyondTheGrid) {
  EXPECT_DOUBLE_EQ(Pchip2D(kU, kV, kZ, 9.0, 2.0), 80.0);
  EXPECT_DOUBLE_EQ(Pchip2D(kU, kV, kZ, -1.0, -1.0), -10.0);
  const Grad g = Eval2D(9.0, 0.6);
  EXPECT_EQ(g.du, 0.0);
  EXPECT_NEAR(g.f, Pchip1D(kV, std::vector<double>{-20, 2, 41, 58, 80}, 0.6), 1e-12);
}

// Issue 24: the knot slopes computed once per table (PchipKnotSlopes, the engine map's rows
// and the converter's tables in PowertrainModel) give the value of the per-call evaluation
// bit for bit, with its AutoDiff derivatives, inside, at the knots and beyond both ends.
TEST(Pchip1D, PrecomputedKnotSlopesGiveTheSameValueBitForBit) {
  const std::vector<double> d = PchipKnotSlopes(kX, kY);
  ASSERT_EQ(d.size(), kX.size());
  for (double v = -0.7; v <= 9.8; v += 0.0137) {
    EXPECT_EQ(Pchip1D(kX, kY, v, &d), Pchip1D(kX, kY, v)) << v;
    const AD a = Pchip1D(kX, kY, AD(v, 1, 0), &d), b = Pchip1D(kX, kY, AD(v, 1, 0));
    EXPECT_EQ(a.value(), b.value()) << v;
    EXPECT_EQ(a.derivatives()(0), b.derivatives()(0)) << v;
  }
  for (double v : kX) EXPECT_EQ(Pchip1D(kX, kY, v, &d), Pchip1D(kX, kY, v)) << v;
}

TEST(Pchip2D, PrecomputedRowSlopesGiveTheSameValueBitForBit) {
  std::vector<std::vector<double>> rows;
  for (const auto& r : kZ) rows.push_back(PchipKnotSlopes(kU, r));
  for (double u = -0.3; u <= 4.4; u += 0.071)
    for (double v = -0.1; v <= 1.1; v += 0.043) {
      EXPECT_EQ(Pchip2D(kU, kV, kZ, u, v, &rows), Pchip2D(kU, kV, kZ, u, v)) << u << " " << v;
      const AD a = Pchip2D(kU, kV, kZ, AD(u, 2, 0), AD(v, 2, 1), &rows);
      const AD b = Pchip2D(kU, kV, kZ, AD(u, 2, 0), AD(v, 2, 1));
      EXPECT_EQ(a.derivatives()(0), b.derivatives()(0)) << u << " " << v;
      EXPECT_EQ(a.derivatives()(1), b.derivatives()(1)) << u << " " << v;
    }
}

}  // namespace
}  // namespace wedgeshift
