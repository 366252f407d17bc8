// The units of `gradient` parameters (issue 7): a gradient is per key unit of each parameter;
// the static friction coefficient μ_s (key `mu_s`) has none, although its key ends in a unit
// token (`_s`). Pinned through the resolver, ComputeGradient (against a finite difference
// taken on the SI field itself, so the resolver's conversion is not assumed) and the CLI.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "core/common/parameter_path.h"
#include "core/sim/gradient.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

const std::string kScenario =
    std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/a_shift_only_1_2.yaml";
// The on-coming CB26's actuator: its μ_s bounds the stick condition at the lock.
const std::string kMuS = "powertrain.wedge_actuators[1].hardware.clutch.mu_s";
const std::string kMuK = "powertrain.wedge_actuators[1].hardware.clutch.mu_k";
const std::string kTime = "powertrain.shift.command_time_s";

Scenario Load() {
  Scenario sc;
  LoadScenarioFile(kScenario, &sc, Overrides::Parse({"solver.rtol=1e-10", "solver.atol=1e-12"}));
  return sc;
}

TEST(GradientUnits, MuSHasNoUnitAndNoConversion) {
  EXPECT_EQ(UnitOfKey("mu_s"), "");
  EXPECT_EQ(UnitOfKey("mu_k"), "");
  EXPECT_EQ(UnitOfKey("command_time_s"), "s");  // a real `_s` key keeps its unit
  EXPECT_EQ(UnitOfKey("t_s"), "s");
  Scenario sc = Load();
  const ParameterRef mu_s = ResolveParameter(&sc, kMuS);
  EXPECT_EQ(mu_s.value, &sc.powertrain.wedge_actuators[1].hardware.clutch.mu_s);
  EXPECT_EQ(mu_s.unit, "");
  EXPECT_EQ(mu_s.to_si, 1.0);
  EXPECT_EQ(ResolveParameter(&sc, kTime).unit, "s");
}

TEST(GradientUnits, MuSGradientIsPerUnitCoefficient) {
  const Scenario sc = Load();
  GradientRequest rq;
  rq.wrt = {kMuS, kMuK};
  rq.metrics = {"shift.shift_time_s", "shift.friction_energy.CB26_J"};
  const GradientResult g = ComputeGradient(sc, rq);
  ASSERT_EQ(g.parameters.size(), 2u);
  EXPECT_EQ(g.parameters[0].unit, "");
  EXPECT_EQ(g.parameters[0].to_si, 1.0);
  EXPECT_DOUBLE_EQ(g.parameter_values[0], 0.14);  // the key value as the file gives it
  EXPECT_TRUE(g.unread.empty());
  // Central difference on the SI field, by hand: no resolver, no unit.
  const double mu = sc.powertrain.wedge_actuators[1].hardware.clutch.mu_s, h = 1e-4 * mu;
  Scenario up = sc, down = sc;
  up.powertrain.wedge_actuators[1].hardware.clutch.mu_s = mu + h;
  down.powertrain.wedge_actuators[1].hardware.clutch.mu_s = mu - h;
  const SimulateOutcome ou = Simulate(up), od = Simulate(down);
  ASSERT_TRUE(ou.ok() && od.ok()) << ou.error << od.error;
  const SimResult &ru = ou.result, &rd = od.result;
  for (std::size_t i = 0; i < rq.metrics.size(); ++i) {
    const MetricGradient& m = g.metrics[i];
    ASSERT_TRUE(m.differentiable) << m.name << ": " << m.note;
    const double fd = (MetricFromRun(ru, m.name) - MetricFromRun(rd, m.name)) / (2 * h);
    ASSERT_TRUE(std::isfinite(fd)) << m.name;
    EXPECT_NE(m.gradient[0], 0.0) << m.name;
    EXPECT_NEAR(m.gradient[0], fd, 1e-3 * std::abs(fd)) << m.name;
  }
}

}  // namespace
}  // namespace wedgeshift
