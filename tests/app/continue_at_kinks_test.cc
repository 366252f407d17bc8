// solver.restart_at_kinks false (issue 24, core/sim/cvode_support.h SwitchCheck) on every
// shipped scenario: each run completes and takes the default run's event path (the same model
// events in the same order, at times within the solver tolerance), with stops that keep
// CVODE's history. Before the rule that restarts after a root whose function stays at 0, the
// 1→2 shift at 15 % throttle failed at its break-away with CVODE's "Root found at and very
// near t" (flag −22).
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/overrides.h"
#include "tests/app/test_support/shipped_scenario.h"

namespace wedgeshift {
namespace {

using shipped_scenario::kScenarios;
using shipped_scenario::RunScenario;

std::vector<std::string> ShippedStems() {
  std::vector<std::string> stems;
  for (const auto& e : std::filesystem::directory_iterator(kScenarios))
    if (e.is_regular_file() && e.path().extension() == ".yaml")
      stems.push_back(e.path().stem().string());
  return stems;
}

TEST(ContinueAtKinks, EveryShippedScenarioCompletesOnTheDefaultEventPath) {
  const std::vector<std::string> stems = ShippedStems();
  ASSERT_GE(stems.size(), 10u);
  long continued = 0;
  for (const std::string& stem : stems) {
    const SimulateOutcome ref = RunScenario(stem);
    const SimulateOutcome go =
        RunScenario(stem, Overrides::Parse({"solver.restart_at_kinks=false"}));
    if (!ref.ok() || !go.ok()) continue;  // RunScenario reported it
    EXPECT_EQ(ref.result.stats.continued, 0) << stem;
    continued += go.result.stats.continued;
    const auto& a = ref.result.events;
    const auto& b = go.result.events;
    ASSERT_EQ(a.size(), b.size()) << stem;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].actuator + ": " + a[i].what, b[i].actuator + ": " + b[i].what)
          << stem << " event " << i;
      EXPECT_NEAR(a[i].time_s, b[i].time_s, 1e-5) << stem << " event " << i << " " << a[i].what;
    }
  }
  EXPECT_GT(continued, 0);  // the continuation was exercised
}

}  // namespace
}  // namespace wedgeshift
