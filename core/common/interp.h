#pragma once
// Table interpolation, clamped at the table ends: piecewise linear (1-D, bilinear 2-D) for
// profiles, whose corners are the user's ramps, and monotone piecewise cubic (pchip, 1-D and
// 2-D) for the engine map and the converter curves, whose corners are only sampling: a
// linear table's slope jumps at every knot and CVODE cuts its step at each one it crosses.
// Templated on the query scalar so the model's AutoDiff Jacobian sees the slopes; the table
// itself is double. Axes must be strictly increasing (checked by Validate*()).
//
// Why our own pchip: Boost.Math's pchip (boost/math/interpolators/pchip.hpp) evaluates on
// double only (it stores Real data and returns Real), and the model's Jacobian evaluates the
// right-hand side on AutoDiff (core/common/autodiff.h); core may also depend on nothing but
// Eigen and SUNDIALS. The pchip is twenty lines: Fritsch & Carlson, "Monotone piecewise cubic
// interpolation", SIAM J. Numer. Anal. 17 (1980), with the knot slopes of Fritsch & Butland
// (1984) as MATLAB's pchip and SciPy's PchipInterpolator use them.
#include <cmath>
#include <algorithm>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include "core/common/error.h"
#include "core/common/parameter_seed.h"

namespace wedgeshift {

// Throws InputError naming `what` unless x is strictly increasing with at least 2 points and
// y has the same length.
void ValidateTable1D(const std::vector<double>& x, const std::vector<double>& y,
                     const std::string& what);
// Throws unless x (columns) and y (rows) are strictly increasing and z is y.size() rows of
// x.size() values.
void ValidateTable2D(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<std::vector<double>>& z, const std::string& what);

// Index i of the interval [x[i], x[i+1]] holding v (clamped to the first/last interval).
inline std::size_t FindInterval(const std::vector<double>& x, double v) {
  std::size_t lo = 0, hi = x.size() - 1;
  if (v <= x[0]) return 0;
  if (v >= x[hi]) return hi - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (x[mid] <= v) lo = mid; else hi = mid;
  }
  return lo;
}

// Value of the value part of a scalar (double, or an AutoDiff/Jet type with .value()).
inline double ValueOf(double v) { return v; }
template <typename T>
double ValueOf(const T& v) { return ValueOf(v.value()); }

// y(v) by linear interpolation; constant beyond the ends (clamped).
template <typename T>
T Interp1D(const std::vector<double>& x, const std::vector<double>& y, const T& v) {
  const double vv = ValueOf(v);
  const std::size_t n = x.size() - 1;
  if (vv <= x[0]) return T(y[0]) + 0.0 * v;
  if (vv >= x[n]) return T(y[n]) + 0.0 * v;
  const std::size_t i = FindInterval(x, vv);
  const double s = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  return T(y[i]) + s * (v - x[i]);
}

// z(u, v), z[j][i] at (x[i], y[j]); each query clamped to its axis range.
template <typename T>
T Interp2D(const std::vector<double>& x, const std::vector<double>& y,
           const std::vector<std::vector<double>>& z, const T& u, const T& v) {
  const double uu = ValueOf(u), vv = ValueOf(v);
  const std::size_t i = FindInterval(x, uu), j = FindInterval(y, vv);
  // Clamp: outside the axis the fractional coordinate is frozen (zero slope).
  T a = (u - x[i]) / (x[i + 1] - x[i]);
  T b = (v - y[j]) / (y[j + 1] - y[j]);
  if (uu <= x.front()) a = 0.0 * u; else if (uu >= x.back()) a = 0.0 * u + 1.0;
  if (vv <= y.front()) b = 0.0 * v; else if (vv >= y.back()) b = 0.0 * v + 1.0;
  const double z00 = z[j][i], z01 = z[j][i + 1], z10 = z[j + 1][i], z11 = z[j + 1][i + 1];
  return (1.0 - b) * ((1.0 - a) * z00 + a * z01) + b * ((1.0 - a) * z10 + a * z11);
}

namespace interp_internal {

// Slope of the pchip at knot k of the table (x[i], y(i)), i < n = x.size(); y(i) may be double
// or T. Interior: 0 where the secant slopes δ change sign or one is 0 (a local extremum stays
// at the knot), else their weighted harmonic mean (w1 = 2h1 + h0, w2 = h1 + 2h0), which keeps
// each interval's cubic monotone (Fritsch–Carlson: d/δ ≤ 3). Ends: the three-point
// one-sided formula, set to 0 against the sign of δ, limited to 3δ at a turn.
template <typename V, typename Y>
V PchipKnotSlope(const std::vector<double>& x, const Y& y, std::size_t k) {
  using std::abs;
  const std::size_t n = x.size();
  auto delta = [&](std::size_t i) -> V { return (y(i + 1) - y(i)) / (x[i + 1] - x[i]); };
  if (n == 2) return delta(0);
  if (k == 0 || k == n - 1) {
    const std::size_t a = k == 0 ? 0 : n - 2;  // the end interval
    const std::size_t b = k == 0 ? 1 : n - 3;  // its neighbour
    const double h0 = x[a + 1] - x[a], h1 = x[b + 1] - x[b];
    const V d0 = delta(a), d1 = delta(b);
    const V d = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    const double dv = ValueOf(d), d0v = ValueOf(d0), d1v = ValueOf(d1);
    if (dv * d0v <= 0.0) return 0.0 * d;
    if (d0v * d1v < 0.0 && abs(dv) > 3.0 * abs(d0v)) return 3.0 * d0;
    return d;
  }
  const double h0 = x[k] - x[k - 1], h1 = x[k + 1] - x[k];
  const V d0 = delta(k - 1), d1 = delta(k);
  if (ValueOf(d0) * ValueOf(d1) <= 0.0) return 0.0 * d0;
  const double w1 = 2.0 * h1 + h0, w2 = h1 + 2.0 * h0;
  return (w1 + w2) / (w1 / d0 + w2 / d1);
}

// The cubic Hermite segment on [x[i], x[i+1]] through the values y(i), y(i+1) with the
// slopes d0, d1 there, at v inside the segment.
template <typename T, typename Y, typename V>
T HermiteOnInterval(const std::vector<double>& x, const Y& y, std::size_t i, const T& v,
                    const V& d0, const V& d1) {
  const double h = x[i + 1] - x[i];
  const T t = (v - x[i]) / h;
  const T t2 = t * t, t3 = t2 * t;
  const T h00 = 2.0 * t3 - 3.0 * t2 + 1.0, h10 = t3 - 2.0 * t2 + t, h01 = 3.0 * t2 - 2.0 * t3,
          h11 = t3 - t2;
  return h00 * y(i) + h10 * (h * d0) + h01 * y(i + 1) + h11 * (h * d1);
}

// The pchip segment: HermiteOnInterval with the pchip slopes at x[i] and x[i+1].
template <typename T, typename Y>
T PchipOnInterval(const std::vector<double>& x, const Y& y, std::size_t i, const T& v) {
  using V = decltype(y(i));
  const V d0 = PchipKnotSlope<V>(x, y, i), d1 = PchipKnotSlope<V>(x, y, i + 1);
  return HermiteOnInterval(x, y, i, v, d0, d1);
}

}  // namespace interp_internal

// The pchip knot slopes of a table, every knot: what Pchip1D computes at each call, once per
// table (issue 24: the engine and converter maps' slopes were 6 % of a shift's instructions).
inline std::vector<double> PchipKnotSlopes(const std::vector<double>& x,
                                           const std::vector<double>& y) {
  std::vector<double> d(x.size());
  for (std::size_t k = 0; k < x.size(); ++k)
    d[k] = interp_internal::PchipKnotSlope<double>(x, [&](std::size_t i) { return y[i]; }, k);
  return d;
}

// y(v) by monotone piecewise cubic (pchip) interpolation: through every table point, C¹
// inside the table, monotone on each interval where the data are, no overshoot of the
// data's range; constant beyond the ends (clamped: the slope jumps to 0 there).
// With T = SensAD and one of the table's values y seeded (core/common/parameter_seed.h), the
// values are read through Par: the result carries ∂y/∂y_k (issue 7: converter and engine
// tables as parameters); otherwise the double arithmetic.
// slopes: PchipKnotSlopes(x, y), or null (computed here); the same value bit for bit.
template <typename T>
T Pchip1D(const std::vector<double>& x, const std::vector<double>& y, const T& v,
          const std::vector<double>* slopes = nullptr) {
  const double vv = ValueOf(v);
  const std::size_t n = x.size() - 1;
  if constexpr (std::is_same_v<T, SensAD>) {
    if (AnySeeded(y)) {
      const auto yp = [&](std::size_t i) -> SensAD { return Par<SensAD>(y[i]); };
      if (vv <= x[0]) return yp(0) + 0.0 * v;
      if (vv >= x[n]) return yp(n) + 0.0 * v;
      return interp_internal::PchipOnInterval(x, yp, FindInterval(x, vv), v);
    }
  }
  if (vv <= x[0]) return T(y[0]) + 0.0 * v;
  if (vv >= x[n]) return T(y[n]) + 0.0 * v;
  const auto yv = [&](std::size_t i) { return y[i]; };
  const std::size_t i = FindInterval(x, vv);
  if (slopes) return interp_internal::HermiteOnInterval(x, yv, i, v, (*slopes)[i], (*slopes)[i + 1]);
  return interp_internal::PchipOnInterval(x, yv, i, v);
}

// Slope dy/dv of Pchip1D at a table point k (the cubic's end slope there).
inline double Pchip1DKnotSlope(const std::vector<double>& x, const std::vector<double>& y,
                               std::size_t k) {
  return interp_internal::PchipKnotSlope<double>(x, [&](std::size_t i) { return y[i]; }, k);
}

// z(u, v), z[j][i] at (x[i], y[j]), by tensor-product pchip: a pchip in u along each of the
// (at most 4) rows the v-interval's slopes need, then a pchip in v through those values.
// Through every grid point and C¹ inside the grid (in v the knot slopes follow the row values
// continuously; they are only C⁰ in u where a column's secant slopes change sign, where the
// pchip puts a flat knot). Each query clamped to its axis range.
// row_slopes: PchipKnotSlopes(x, z[r]) of every row, or null; the same value bit for bit.
template <typename T>
T Pchip2D(const std::vector<double>& x, const std::vector<double>& y,
          const std::vector<std::vector<double>>& z, const T& u, const T& v,
          const std::vector<std::vector<double>>* row_slopes = nullptr) {
  const double vv = ValueOf(v);
  const std::size_t m = y.size() - 1;
  const auto slopes = [&](std::size_t r) { return row_slopes ? &(*row_slopes)[r] : nullptr; };
  if (vv <= y[0]) return Pchip1D(x, z[0], u, slopes(0)) + 0.0 * v;
  if (vv >= y[m]) return Pchip1D(x, z[m], u, slopes(m)) + 0.0 * v;
  const std::size_t j = FindInterval(y, vv);
  const std::size_t r0 = j > 0 ? j - 1 : 0, r1 = std::min(m, j + 2);
  T row[4];
  for (std::size_t r = r0; r <= r1; ++r) row[r - r0] = Pchip1D(x, z[r], u, slopes(r));
  // Rows outside r0..r1 are never asked for: PchipKnotSlope at knots j, j+1 reads j−1..j+2.
  return interp_internal::PchipOnInterval(y, [&](std::size_t r) -> T { return row[r - r0]; },
                                          j, v);
}

}  // namespace wedgeshift
