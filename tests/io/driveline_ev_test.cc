// The second transmission shipped as data (issue 25): data/scenarios/ev_two_speed_upshift_1_2.yaml,
// a two-speed EV gearbox (one planetary set, brake B1 for 1st, clutch C2 for 2nd) on the
// paper's vehicle through the driveline's vehicle component. Checked: the shift's events in
// order, the gear ratios before and after (1 + K = 3, then 1), the 1st-gear reaction of B1
// against the planetary set's statics, the start at 30 km/h, and the energy balance; the
// file's shift section: the shift metrics' times against the events, the vehicle
// acceleration column against eq A.30, the output-torque dip against the samples.
#include <algorithm>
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

// The shipped EV scenario and its run, simulated once for the tests that read them.
struct EvCase {
  Scenario sc;
  SimulateOutcome out;
};
const EvCase& EvRun() {
  static const EvCase ev = [] {
    EvCase e;
    LoadScenarioFile(kFile, &e.sc);
    e.out = Simulate(e.sc);
    return e;
  }();
  return ev;
}

TEST(DrivelineEv, TwoSpeedUpshiftShiftsFromFirstToSecond) {
  const Scenario& sc = EvRun().sc;
  const SimulateOutcome& out = EvRun().out;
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

TEST(DrivelineEv, ShiftMetricsFollowTheEventsAndTheSamples) {
  const Scenario& sc = EvRun().sc;
  const SimulateOutcome& out = EvRun().out;
  ASSERT_TRUE(out.ok()) << out.error;
  const SimResult& r = out.result;
  ASSERT_EQ(r.events.size(), 4u);
  const double t_cmd = 0.2, t_release = r.events[1].time_s, t_lock = r.events[3].time_s;
  EXPECT_EQ(r.MetricValue("shift.completed"), 1.0);
  EXPECT_NEAR(r.MetricValue("shift.shift_time_s"), t_lock - t_cmd, 1e-15);
  EXPECT_NEAR(r.MetricValue("shift.offgoing_release_s"), t_release - t_cmd, 1e-15);
  EXPECT_NEAR(r.MetricValue("shift.window_end_s"), t_lock + 0.3, 1e-15);

  // a_v = ω̇_v R_tr / i_d with J_v ω̇_v = T_v − T_L (eq A.30: the wheel member is the
  // vehicle's inertia alone, J_kgm2 0 in the file).
  const VehicleParams& p = sc.driveline.vehicles[0].data;
  const Trajectory& tr = r.trajectory;
  const int a = tr.Column("vehicle_accel_m_s2"), Tv = tr.Column("vehicle_shaft_torque_Nm"),
            TL = tr.Column("vehicle_road_load_Nm");
  for (const auto& row : tr.rows)
    EXPECT_NEAR(row[a], (row[Tv] - row[TL]) / p.J_v * p.R_tr / p.i_d, 1e-9) << row[0];

  // The dip: the pre-shift torque less the lowest in the window; the 1 kHz samples (no event
  // rows) are never lower than the metric's minimum, and close to it.
  double pre = 0.0, lowest = 1e300;
  for (const auto& row : tr.rows) {
    if (std::abs(row[0] - t_cmd) < 1e-9) pre = row[Tv];
    if (row[0] >= t_cmd && row[0] <= t_lock + 0.3) lowest = std::min(lowest, row[Tv]);
  }
  EXPECT_NEAR(r.MetricValue("shift.output_torque_pre_Nm"), pre, 1e-9);
  const double dip = r.MetricValue("shift.output_torque_dip_Nm");
  EXPECT_GE(dip, pre - lowest - 1e-9);
  EXPECT_LT(dip, pre - lowest + 1.0);
  EXPECT_GT(dip, 100.0);  // the torque phase's hole
}

}  // namespace
}  // namespace wedgeshift
