#pragma once
// A `kind: driveline` Scenario around a config, for the tests of core/driveline (one copy of
// what each test file used to build by hand): its duration, output rate and tolerances (the
// closed-form checks need tight ones).
#include <string>

#include "core/sim/scenario.h"

namespace wedgeshift {
namespace test_support {

inline Scenario DrivelineScenario(const DrivelineConfig& d, double t_end, double sample_rate_Hz,
                                  double rtol = 1e-10, double atol = 1e-12,
                                  const std::string& name = "test") {
  Scenario sc;
  sc.name = name;
  sc.kind = "driveline";
  sc.t_end = t_end;
  sc.sample_rate = sample_rate_Hz;
  sc.solver.rtol = rtol;
  sc.solver.atol = atol;
  sc.driveline = d;
  return sc;
}

}  // namespace test_support
}  // namespace wedgeshift
