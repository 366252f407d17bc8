#pragma once
// The solver settings of the analytic sensitivity and event tests: rtol 1e-10, atol 1e-12,
// and room for the steps such tolerances take.
#include "core/sim/solver_options.h"

namespace wedgeshift {
namespace test_support {

inline SolverOptions Tight() {
  SolverOptions o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.max_steps = 200000;
  return o;
}

}  // namespace test_support
}  // namespace wedgeshift
