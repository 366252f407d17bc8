#pragma once
// A shipped scenario (data/scenarios/<stem>.yaml) run at the given tolerances, for the tests
// that compare a driveline with the powertrain it rebuilds; and the worst difference such a
// comparison found, kept as the test's "worst_relative" property.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "core/sim/simulate.h"
#include "io/scenario_file.h"

namespace wedgeshift {
namespace test_support {

inline SimResult RunShippedAt(const std::string& stem, double rtol, double atol) {
  Scenario sc;
  LoadScenarioFile(std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/" + stem + ".yaml", &sc);
  sc.solver.rtol = rtol;
  sc.solver.atol = atol;
  const SimulateOutcome out = Simulate(sc);
  EXPECT_TRUE(out.ok()) << stem << ": " << out.error;
  return out.result;
}

inline void RecordWorstRelative(double worst, const std::string& which) {
  char text[96];
  std::snprintf(text, sizeof text, "%.3e (%s)", worst, which.c_str());
  ::testing::Test::RecordProperty("worst_relative", text);
}

}  // namespace test_support
}  // namespace wedgeshift
