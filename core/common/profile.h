#pragma once
// A piecewise-linear time series (SI values), held constant before the first and after the
// last point. Its breakpoints are where the integrator must stop and re-initialise (the input
// has a kink there), so they are exposed.
#include <cstddef>
#include <type_traits>
#include <vector>

#include "core/common/interp.h"
#include "core/common/parameter_seed.h"

namespace wedgeshift {

// Profile times (s) lie in [−kProfileTimeMax, kProfileTimeMax]: finite (an infinite or 1e308
// time makes the interpolation weights NaN) and within the longest run (t_end_s ≤ 1e4 s).
inline constexpr double kProfileTimeMax = 1e4;

struct Profile {
  std::vector<double> time;   // s, strictly increasing (or one point: a constant)
  std::vector<double> value;  // SI

  static Profile Constant(double v) { return Profile{{0.0}, {v}}; }

  double operator()(double t) const {
    if (time.size() == 1) return value[0];
    return Interp1D(time, value, t);
  }
  // Interior kinks only: all points but the value is flat outside [front, back].
  const std::vector<double>& breakpoints() const { return time; }
};

// The profile's value at t: with T = SensAD the knot values and knot times read through
// Par<T> carry the derivatives with respect to the seeded knots (issue 7); for any other
// scalar it is exactly Profile::operator() (a double).
template <typename T>
ParScalar<T> ProfileAt(const Profile& pr, double t) {
  if constexpr (!std::is_same_v<T, SensAD>) {
    return pr(t);
  } else {
    const std::vector<double>& x = pr.time;
    const std::vector<double>& y = pr.value;
    if (x.size() == 1) return Par<T>(y[0]);
    const std::size_t n = x.size() - 1;
    if (t <= x[0]) return Par<T>(y[0]);
    if (t >= x[n]) return Par<T>(y[n]);
    const std::size_t i = FindInterval(x, t);
    const T xi = Par<T>(x[i]), xj = Par<T>(x[i + 1]);
    const T yi = Par<T>(y[i]), yj = Par<T>(y[i + 1]);
    return yi + (yj - yi) / (xj - xi) * (t - xi);
  }
}

// The same at a time that may itself carry derivatives (a shift phase's time t − t_start,
// whose start moves with the parameters): with T = SensAD, d/dp of the knots and of t; for any
// other scalar exactly Profile::operator()(t).
template <typename T>
ParScalar<T> ProfileAtTime(const Profile& pr, const ParScalar<T>& t) {
  if constexpr (!std::is_same_v<T, SensAD>) {
    return pr(t);
  } else {
    const std::vector<double>& x = pr.time;
    const std::vector<double>& y = pr.value;
    const double tv = t.value();
    if (x.size() == 1) return Par<T>(y[0]);
    const std::size_t n = x.size() - 1;
    if (tv <= x[0]) return Par<T>(y[0]);
    if (tv >= x[n]) return Par<T>(y[n]);
    const std::size_t i = FindInterval(x, tv);
    const T xi = Par<T>(x[i]), xj = Par<T>(x[i + 1]);
    const T yi = Par<T>(y[i]), yj = Par<T>(y[i + 1]);
    return yi + (yj - yi) / (xj - xi) * (t - xi);
  }
}

}  // namespace wedgeshift
