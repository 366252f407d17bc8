// A hydraulic piston on a driveline clutch read from a file (the powertrain's slot format and
// the shipped piston data), through a whole fill: the brake is free while the piston strokes,
// engages at the instant the piston lands on the pack (F_n rising from exactly 0), and locks
// when the disc stops; all the disc's kinetic energy is the brake's friction work.
// (tests/core/driveline/hydraulic_clutch_test.cc checks the pressing phase's closed form.)
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/sim/simulate.h"
#include "io/scenario_file.h"

namespace wedgeshift {
namespace {

TEST(DrivelineHydraulic, BrakeEngagesWhenThePistonLandsAndStopsTheDisc) {
  Scenario sc;
  LoadScenarioFile(std::string(WEDGESHIFT_SOURCE_DIR) +
                       "/tests/data/driveline/hydraulic_brake_fill.yaml", &sc);
  const SimulateOutcome out = Simulate(sc);
  ASSERT_TRUE(out.ok()) << out.error;
  const SimResult& r = out.result;
  double t_filled = NAN, t_engage = NAN, t_lock = NAN;
  for (const ModelEvent& e : r.events) {
    if (e.what == "filled") t_filled = e.time_s;
    if (e.what == "engage forward") t_engage = e.time_s;
    if (e.what == "lock") t_lock = e.time_s;
  }
  ASSERT_FALSE(std::isnan(t_filled));
  EXPECT_EQ(t_engage, t_filled);  // the same instant, not a later sample
  ASSERT_FALSE(std::isnan(t_lock));
  EXPECT_GT(t_lock, t_engage);
  const int w = r.trajectory.Column("disc_w_rad_s");
  const int f = r.trajectory.Column("B_fn_N");
  for (const auto& row : r.trajectory.rows) {
    if (row[0] < t_filled) {
      EXPECT_EQ(row[w], 50.0) << row[0];  // free while filling
      EXPECT_EQ(row[f], 0.0) << row[0];
    }
    if (row[0] > t_lock) EXPECT_EQ(row[w], 0.0) << row[0];
  }
  EXPECT_NEAR(r.MetricValue("clutch.B.friction_work_J"), 0.5 * 50.0 * 50.0, 1e-6 * 1250.0);
  EXPECT_NEAR(r.MetricValue("driveline.energy_balance_residual_J"), 0.0, 1e-6 * 1250.0);
}

}  // namespace
}  // namespace wedgeshift
