#include "core/clutch/creep.h"

#include <algorithm>
#include <cmath>

namespace wedgeshift {
namespace {

// Root of μ(ω) = m on [0, hi], μ rising strictly there and μ(hi) ≥ m ≥ 0. Newton from the
// tangent at 0, falling back to bisection whenever a step leaves the bracket.
double SolveRising(const ClutchParams& p, double m, double hi) {
  if (m <= 0.0) return 0.0;
  double lo = 0.0;
  double w = std::min(hi, m / (p.mu_s * p.xi * p.R_cp));  // μ'(0) = μ_s ξ R_cp
  for (int it = 0; it < 100; ++it) {
    const double f = FrictionCoefficient(p, w) - m;
    if (f == 0.0) return w;
    if (f < 0.0) lo = w;
    else hi = w;
    const double d = FrictionSlope(p, w);
    double next = d > 0.0 ? w - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - w) <= 1e-15 * std::max(w, 1e-300) || hi - lo <= 1e-16 * hi) return next;
    w = next;
  }
  return w;
}

}  // namespace

double FrictionSlope(const ClutchParams& p, double omega) {
  // μ = μ_k (1 + a e^(−ς|ω|)) tanh(b ω), a = μ_s/μ_k − 1, b = ξ R_cp (eq 21).
  const double a = p.mu_s / p.mu_k - 1.0, b = p.xi * p.R_cp;
  const double w = std::abs(omega);
  const double e = std::exp(-p.varsigma * w);
  const double th = std::tanh(b * w);
  return p.mu_k * (-a * p.varsigma * e * th + (1.0 + a * e) * b * (1.0 - th * th));
}

CreepLimit CreepLimitOf(const ClutchParams& p) {
  // First maximum of μ on ω > 0: march a geometric grid from far inside the tanh zone until μ
  // stops rising (a fall, or a plateau where tanh has saturated and the decay is over), then
  // golden-section search the last two intervals.
  const double b = p.xi * p.R_cp;
  const double ratio = 1.05;
  double w0 = 1e-3 / b, w1 = w0 * ratio, w2 = w1 * ratio;
  double m1 = FrictionCoefficient(p, w1), m2 = FrictionCoefficient(p, w2);
  while (m2 > m1 && w2 < 1e4 / b) {
    w0 = w1;
    w1 = w2;
    m1 = m2;
    w2 *= ratio;
    m2 = FrictionCoefficient(p, w2);
  }
  double lo = w0, hi = w2;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = FrictionCoefficient(p, x1), f2 = FrictionCoefficient(p, x2);
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    if (f1 < f2) {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = FrictionCoefficient(p, x2);
    } else {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = FrictionCoefficient(p, x1);
    }
  }
  CreepLimit c;
  c.omega_peak = 0.5 * (lo + hi);
  c.mu_peak = FrictionCoefficient(p, c.omega_peak);
  c.m_knee = kCreepKnee * c.mu_peak;
  c.m_cap = kCreepCap * c.mu_peak;
  c.omega_cap = SolveRising(p, c.m_cap, c.omega_peak);
  return c;
}

double CreepSlipOf(const ClutchParams& p, const CreepLimit& c, double m) {
  return SolveRising(p, std::min(m, c.m_cap), c.omega_cap);
}

}  // namespace wedgeshift
