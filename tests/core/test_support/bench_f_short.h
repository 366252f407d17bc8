#pragma once
// Scenario (f), Slope A, shortened to the first engage and release (one contact, one
// force < 0, one open): the bench case of the gradient tests (tests/core/sim/
// bench_gradient_test.cc, sensitivity_error_control_test.cc), at the given tolerances.
#include <string>

#include "core/sim/scenario.h"

namespace wedgeshift {
namespace test_support {

inline Scenario BenchFShort(const std::string& name, double rtol, double atol) {
  Scenario sc;
  sc.name = name;
  sc.kind = "bench";
  sc.t_end = 0.35;
  sc.sample_rate = 1000;
  sc.solver.rtol = rtol;
  sc.solver.atol = atol;
  sc.solver.max_steps = 200000;
  sc.bench.plate_speed = Profile::Constant(100.0 * kRpm);
  sc.bench.current = Profile{{0.0, 0.05, 0.15, 0.2}, {0.0, 2.0, 2.0, 0.0}};
  return sc;
}

}  // namespace test_support
}  // namespace wedgeshift
