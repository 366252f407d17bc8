#pragma once
// A piecewise-linear time series (SI values), held constant before the first and after the
// last point. Its breakpoints are where the integrator must stop and re-initialise (the input
// has a kink there), so they are exposed.
#include <cstddef>
#include <vector>

#include "core/common/interp.h"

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

}  // namespace wedgeshift
