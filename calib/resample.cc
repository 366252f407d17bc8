#include "calib/resample.h"
#include "core/common/eigen.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace wedgeshift {

std::vector<double> ResampleLinear(const std::vector<double>& t, const std::vector<double>& v,
                                   const std::vector<double>& tq) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> out(tq.size(), nan);
  if (t.empty()) return out;
  std::size_t j = 0;  // tq is usually increasing: walk forward, fall back to a search
  for (std::size_t q = 0; q < tq.size(); ++q) {
    const double x = tq[q];
    if (x < t.front() || x > t.back()) continue;
    if (j >= t.size() || t[j] > x) j = 0;
    if (t[j] + 0.0 < x) {
      const auto it = std::upper_bound(t.begin() + j, t.end(), x);
      j = std::size_t(it - t.begin()) - 1;  // t[j] <= x < t[j+1]
    }
    if (t[j] == x) {
      out[q] = v[j];
      continue;
    }
    if (j + 1 >= t.size()) continue;
    const double a = v[j], b = v[j + 1];
    if (std::isnan(a) || std::isnan(b)) continue;
    const double s = (x - t[j]) / (t[j + 1] - t[j]);
    out[q] = a + s * (b - a);
  }
  return out;
}

std::vector<double> MedianFilter(const std::vector<double>& v, int window) {
  if (window <= 1) return v;
  const int h = window / 2;
  const int n = int(v.size());
  std::vector<double> out(v.size()), buf;
  for (int i = 0; i < n; ++i) {
    buf.clear();
    for (int k = std::max(0, i - h); k <= std::min(n - 1, i + h); ++k)
      if (!std::isnan(v[k])) buf.push_back(v[k]);
    if (buf.empty()) {
      out[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    std::nth_element(buf.begin(), buf.begin() + buf.size() / 2, buf.end());
    out[i] = buf[buf.size() / 2];
  }
  return out;
}

std::vector<std::size_t> SimplifyPolyline(const std::vector<double>& t,
                                          const std::vector<double>& v, double tolerance) {
  std::vector<std::size_t> valid;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isnan(v[i])) valid.push_back(i);
  if (valid.size() <= 2) return valid;
  std::vector<char> keep(valid.size(), 0);
  keep.front() = keep.back() = 1;
  // Iterative (an explicit stack): a 10^5-sample log must not recurse that deep.
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, valid.size() - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    const double ta = t[valid[a]], va = v[valid[a]], tb = t[valid[b]], vb = v[valid[b]];
    double worst = -1.0;
    std::size_t at = a;
    for (std::size_t k = a + 1; k < b; ++k) {
      const double tk = t[valid[k]];
      const double line = va + (vb - va) * (tk - ta) / (tb - ta);
      const double d = std::abs(v[valid[k]] - line);
      if (d > worst) {
        worst = d;
        at = k;
      }
    }
    if (worst > tolerance) {
      keep[at] = 1;
      stack.push_back({a, at});
      stack.push_back({at, b});
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < valid.size(); ++k)
    if (keep[k]) out.push_back(valid[k]);
  return out;
}

double NoiseScatter(const std::vector<double>& v) {
  std::vector<double> d2;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    const double d = v[i + 1] - 2.0 * v[i] + v[i - 1];
    if (std::isfinite(d)) d2.push_back(std::abs(d));
  }
  if (d2.empty()) return 0.0;
  std::nth_element(d2.begin(), d2.begin() + d2.size() / 2, d2.end());
  return 1.4826 * d2[d2.size() / 2] / std::sqrt(6.0);
}

std::vector<std::size_t> DriveKnots(const std::vector<double>& t, const std::vector<double>& v,
                                    double tolerance, int max_knots, double* used) {
  double tol = tolerance;
  if (tol < 0.0) {
    tol = 5.0 * NoiseScatter(v);
    if (!(tol > 0.0)) {  // noise-free: its resolution (smallest nonzero step)
      double step = 0.0;
      for (std::size_t i = 1; i < v.size(); ++i) {
        const double d = std::abs(v[i] - v[i - 1]);
        if (std::isfinite(d) && d > 0.0 && (step == 0.0 || d < step)) step = d;
      }
      tol = 0.6 * step;
    }
  }
  std::vector<std::size_t> keep = SimplifyPolyline(t, v, tol);
  while (max_knots > 0 && int(keep.size()) > max_knots) {
    double range = 0.0;
    for (double x : v)
      if (std::isfinite(x)) range = std::max(range, std::abs(x));
    tol = tol > 0.0 ? 1.5 * tol : 1e-6 * std::max(range, 1e-300);
    keep = SimplifyPolyline(t, v, tol);
  }
  if (used) *used = tol;
  return keep;
}

std::vector<double> FitPolylineValues(const std::vector<double>& t, const std::vector<double>& v,
                                      const std::vector<double>& knot_t) {
  const std::size_t K = knot_t.size();
  if (K == 1) {
    double sum = 0;
    std::size_t n = 0;
    for (double x : v)
      if (!std::isnan(x)) sum += x, ++n;
    return {n ? sum / double(n) : 0.0};
  }
  // Normal equations of the hat-function basis: tridiagonal (a below, b diagonal, c above).
  std::vector<double> a(K, 0.0), b(K, 0.0), c(K, 0.0), r(K, 0.0);
  std::size_t j = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (std::isnan(v[i])) continue;
    const double x = std::min(std::max(t[i], knot_t.front()), knot_t.back());
    while (j + 2 < K && x > knot_t[j + 1]) ++j;
    const double s = (x - knot_t[j]) / (knot_t[j + 1] - knot_t[j]);
    const double w0 = 1.0 - s, w1 = s;
    b[j] += w0 * w0;
    b[j + 1] += w1 * w1;
    c[j] += w0 * w1;
    a[j + 1] += w0 * w1;
    r[j] += w0 * v[i];
    r[j + 1] += w1 * v[i];
  }
  for (std::size_t k = 0; k < K; ++k)
    if (b[k] <= 0) b[k] = 1e-300;  // a knot no sample touches keeps 0 (cannot happen for DP knots)
  // Thomas algorithm.
  for (std::size_t k = 1; k < K; ++k) {
    const double m = a[k] / b[k - 1];
    b[k] -= m * c[k - 1];
    r[k] -= m * r[k - 1];
  }
  std::vector<double> out(K);
  out[K - 1] = r[K - 1] / b[K - 1];
  for (std::size_t k = K - 1; k-- > 0;) out[k] = (r[k] - c[k] * out[k + 1]) / b[k];
  return out;
}

std::vector<double> PolylineValueCovariance(const std::vector<double>& t,
                                            const std::vector<double>& v,
                                            const std::vector<double>& knot_t,
                                            const std::vector<double>& knot_v) {
  const std::size_t K = knot_t.size();
  Eigen::MatrixXd AtA = Eigen::MatrixXd::Zero(int(K), int(K));
  std::vector<double> e;
  std::size_t j = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (std::isnan(v[i])) continue;
    if (K == 1) {
      AtA(0, 0) += 1.0;
      e.push_back(std::abs(v[i] - knot_v[0]));
      continue;
    }
    const double x = std::min(std::max(t[i], knot_t.front()), knot_t.back());
    while (j + 2 < K && x > knot_t[j + 1]) ++j;
    const double s = (x - knot_t[j]) / (knot_t[j + 1] - knot_t[j]);
    AtA(int(j), int(j)) += (1 - s) * (1 - s);
    AtA(int(j + 1), int(j + 1)) += s * s;
    AtA(int(j), int(j + 1)) += (1 - s) * s;
    AtA(int(j + 1), int(j)) += (1 - s) * s;
    e.push_back(std::abs(v[i] - ((1 - s) * knot_v[j] + s * knot_v[j + 1])));
  }
  std::vector<double> out(K * K, 0.0);
  if (e.size() <= K) return out;  // no scatter to judge by
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  const double sd = 1.4826 * e[e.size() / 2] * std::sqrt(double(e.size()) / double(e.size() - K));
  // Pseudo-inverse: a knot no sample touches has no information (and no variance here).
  const Eigen::MatrixXd inv = AtA.completeOrthogonalDecomposition().pseudoInverse();
  for (std::size_t a = 0; a < K; ++a)
    for (std::size_t b = 0; b < K; ++b) out[a * K + b] = sd * sd * inv(int(a), int(b));
  return out;
}

}  // namespace wedgeshift
