// The second transmission shipped as data (issue 25): data/scenarios/ev_two_speed_upshift_1_2.yaml,
// a two-speed EV gearbox (one planetary set, brake B1 for 1st, clutch C2 for 2nd) on the
// paper's vehicle through the driveline's vehicle component. Checked: the shift's events in
// order, the gear ratios before and after (1 + K = 3, then 1), the 1st-gear reaction of B1
// against the planetary set's statics, the start at 30 km/h, and the energy balance.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/sim/simulate.h"
#include "io/scenario_file.h"

namespace wedgeshift {
namespace {

const std::string kFile =
    std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/ev_two_speed_upshift_1_2.yaml";

TEST(DrivelineEv, TwoSpeedUpshiftShiftsFromFirstToSecond) {
  Scenario sc;
  LoadScenarioFile(kFile, &sc);
  const SimulateOutcome out = Simulate(sc);
  ASSERT_TRUE(out.ok()) << out.error;
  const SimResult& r = out.result;
  ASSERT_EQ(r.events.size(), 4u);
  EXPECT_EQ(r.events[0].actuator, "C2");
  EXPECT_EQ(r.events[0].what, "engage forward");
  EXPECT_NEAR(r.events[0].time_s, 0.2, 1e-12);
  EXPECT_EQ(r.events[1].actuator, "B1");
  EXPECT_EQ(r.events[1].what, "break-away forward");  // the torque phase hands over
  EXPECT_GT(r.events[1].time_s, 0.2);
  EXPECT_LT(r.events[1].time_s, 0.3);
  EXPECT_EQ(r.events[2].what, "free");
  EXPECT_EQ(r.events[3].actuator, "C2");
  EXPECT_EQ(r.events[3].what, "lock");
  const double t_lock = r.events[3].time_s;
  EXPECT_LT(t_lock, 0.5);
  EXPECT_EQ(r.MetricValue("clutch.C2.lock_time_s"), t_lock);  // the study's shift time
  EXPECT_THROW(r.MetricValue("clutch.B1.lock_time_s"), InputError);  // ends free: absent

  const auto& rows = r.trajectory.rows;
  const int motor = r.trajectory.Column("motor_w_rad_s");
  const int carrier = r.trajectory.Column("carrier_w_rad_s");
  const int b1 = r.trajectory.Column("B1_torque_Nm");
  EXPECT_NEAR(rows.front()[r.trajectory.Column("vehicle_speed_kmh")], 30.0, 1e-9);
  for (const auto& row : rows) {
    if (row[0] < 0.2) EXPECT_NEAR(row[motor], 3.0 * row[carrier], 1e-7 * row[motor]);
    if (row[0] > t_lock + 1e-3) EXPECT_NEAR(row[motor], row[carrier], 1e-7 * row[motor]);
  }
  // 1st, t = 0.1 s: the sun carries T_s = 120 − (J_motor + J_sun) ω̇_motor, the stuck ring
  // K T_s (T_S : T_R = 1 : K, MODEL.md §5), which B1 holds; ω̇ from the samples around it.
  const std::size_t i = 100;
  ASSERT_NEAR(rows[i][0], 0.1, 1e-12);
  const double wdot = (rows[i + 1][motor] - rows[i - 1][motor]) / (rows[i + 1][0] - rows[i - 1][0]);
  const double T_s = 120.0 - (0.04 + 0.002) * wdot;
  EXPECT_NEAR(std::abs(rows[i][b1]), 2.0 * T_s, 1e-3 * 2.0 * T_s);
  EXPECT_NEAR(r.MetricValue("driveline.energy_balance_residual_J"), 0.0,
              1e-6 * r.MetricValue("driveline.external_work_J"));
  EXPECT_LT(r.MetricValue("vehicle.vehicle.road_load_work_J"), 0.0);
}

}  // namespace
}  // namespace wedgeshift
