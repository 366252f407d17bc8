#pragma once
// Running a shipped scenario of data/scenarios/ by its file stem, shared by the tests that
// check the shipped runs (tests/app/shift_scenarios_test.cc, shift_physics_test.cc).
#include <string>

#include <gtest/gtest.h>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace shipped_scenario {

inline const std::string kScenarios = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/";

// Loads data/scenarios/<stem>.yaml with the overrides and runs it; a failed run is a test
// failure naming the scenario (the outcome is returned either way).
inline SimulateOutcome RunScenario(const std::string& stem, const Overrides& o = {}) {
  Scenario sc;
  LoadScenarioFile(kScenarios + stem + ".yaml", &sc, o);
  SimulateOutcome r = Simulate(sc);
  EXPECT_TRUE(r.ok()) << stem << ": " << r.error;
  return r;
}

// A metric of the run by its key (NaN when absent).
inline double M(const SimulateOutcome& r, const std::string& key) {
  return r.result.MetricValue(key);
}

}  // namespace shipped_scenario
}  // namespace wedgeshift
