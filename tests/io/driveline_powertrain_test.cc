// The paper's powertrain as a driveline (issue 25): data/scenarios/launch_50pct_driveline.yaml
// assembles the engine map, the converter, the 6T40 sets in 1st and the vehicle from the
// driveline's elements; it must run the same equations as the `powertrain` kind's
// launch_50pct.yaml. Compared at every output sample: the engine, input, output and vehicle
// speeds, the engine, pump, turbine and output-shaft torques, each relative to the largest
// magnitude of its column over the run. Both are run with CVODE at rtol 1e-10 so the
// difference is the models' and not the two integrations' (their state vectors differ: the
// powertrain integrates the reduced gearbox coordinate and the shaft twist, the driveline
// every member's angle and speed).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/field.h"
#include "core/sim/simulate.h"
#include "io/scenario_file.h"
#include "tests/io/test_support/shipped_run.h"

namespace wedgeshift {
namespace {

const std::string kDir = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/";
using test_support::RecordWorstRelative;
using test_support::RunShippedAt;

struct Pair {
  const char* powertrain;
  const char* driveline;
  double driveline_to_powertrain;  // unit factor
};

// Worst |Δ| / max|column| over the pairs; the name of the worst column in *which.
double WorstRelative(const SimResult& p, const SimResult& d, std::string* which) {
  const double to_rpm = 1.0 / kRpm;
  const std::vector<Pair> pairs = {
      {"engine_speed_rpm", "crank_w_rad_s", to_rpm},
      {"input_speed_rpm", "S2_w_rad_s", to_rpm},
      {"output_speed_rpm", "C1_w_rad_s", to_rpm},
      {"vehicle_speed_kmh", "vehicle_speed_kmh", 1.0},
      {"engine_torque_Nm", "engine_torque_Nm", 1.0},
      {"pump_torque_Nm", "tc_pump_torque_Nm", 1.0},
      {"turbine_torque_Nm", "tc_turbine_torque_Nm", 1.0},
      {"output_torque_Nm", "vehicle_shaft_torque_Nm", 1.0},
  };
  EXPECT_EQ(p.trajectory.rows.size(), d.trajectory.rows.size());
  const std::size_t n = std::min(p.trajectory.rows.size(), d.trajectory.rows.size());
  double worst = 0.0;
  for (const Pair& c : pairs) {
    const int ip = p.trajectory.Column(c.powertrain), id = d.trajectory.Column(c.driveline);
    double scale = 0.0, diff = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(p.trajectory.rows[i][0], d.trajectory.rows[i][0]);
      const double a = p.trajectory.rows[i][ip];
      const double b = d.trajectory.rows[i][id] * c.driveline_to_powertrain;
      scale = std::max(scale, std::abs(a));
      diff = std::max(diff, std::abs(a - b));
    }
    EXPECT_GT(scale, 0.0) << c.powertrain;
    if (diff / scale > worst) {
      worst = diff / scale;
      *which = c.powertrain;
    }
  }
  return worst;
}

TEST(DrivelinePowertrain, LaunchAsADrivelineMatchesThePowertrainKind) {
  const SimResult p = RunShippedAt("launch_50pct", 1e-10, 1e-12);
  const SimResult d = RunShippedAt("launch_50pct_driveline", 1e-10, 1e-12);
  ASSERT_FALSE(p.trajectory.rows.empty());
  std::string which;
  const double worst = WorstRelative(p, d, &which);
  RecordWorstRelative(worst, which);
  EXPECT_LT(worst, 1e-6) << "worst column: " << which;
  // The launch is not trivial: the turbine passes 3000 rpm by 3.09 s (MODEL.md §6: ≈ 3700).
  EXPECT_GT(d.trajectory.rows.back()[d.trajectory.Column("S2_w_rad_s")] / kRpm, 3000.0);
  // The driveline's own balance closes (the engine's work against KE, spring, damping,
  // converter loss and road load).
  EXPECT_NEAR(d.MetricValue("driveline.energy_balance_residual_J"), 0.0,
              1e-6 * d.MetricValue("engine.engine.work_J"));
}

// At the files' own tolerances (CVODE's defaults, rtol 1e-6) the two integrations differ by
// their error control only: recorded, and bounded loosely.
TEST(DrivelinePowertrain, LaunchAtTheShippedTolerances) {
  const SolverOptions defaults;
  const SimResult p = RunShippedAt("launch_50pct", defaults.rtol, defaults.atol);
  const SimResult d = RunShippedAt("launch_50pct_driveline", defaults.rtol, defaults.atol);
  std::string which;
  const double worst = WorstRelative(p, d, &which);
  RecordWorstRelative(worst, which);
  EXPECT_LT(worst, 1e-3) << "worst column: " << which;
}

}  // namespace
}  // namespace wedgeshift
