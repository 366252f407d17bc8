// The second transmission with dual wedges (issue 25): data/scenarios/
// ev_two_speed_wedge_upshift_1_2.yaml, the two-speed EV gearbox with the powertrain's dual
// wedge on B1 (off-going ring brake) and C2 (on-coming sun-carrier clutch), driven by the
// powertrain's shift sequencer (data/shifts/ev_two_speed_upshift_1_2.yaml, position
// tracking). Checked: the phases in order and on their conditions, the slope rule, 1st held
// by B1 within its static capacity (the set's statics: the ring carries K/(1+K) of the
// carrier's torque), one release and one lock, the energy balance against the sources, and
// the filtered jerk independent of the output rate (MODEL.md §4).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/simulate.h"
#include "io/scenario_file.h"

namespace wedgeshift {
namespace {

const std::string kFile =
    std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/ev_two_speed_wedge_upshift_1_2.yaml";

SimResult RunEv(double sample_rate_Hz = 0.0) {
  Scenario sc;
  LoadScenarioFile(kFile, &sc);
  if (sample_rate_Hz > 0) sc.sample_rate = sample_rate_Hz;
  const SimulateOutcome out = Simulate(sc);
  EXPECT_TRUE(out.ok()) << out.error;
  return out.result;
}

const SimResult& Shipped() {
  static const SimResult r = RunEv();
  return r;
}

std::vector<const ModelEvent*> Events(const SimResult& r, const std::string& who) {
  std::vector<const ModelEvent*> e;
  for (const ModelEvent& x : r.events)
    if (x.actuator == who) e.push_back(&x);
  return e;
}

TEST(DrivelineEvWedge, SequencerRunsThePhasesOnTheirConditions) {
  const SimResult& r = Shipped();
  const auto sh = Events(r, "shift");
  ASSERT_EQ(sh.size(), 5u);
  EXPECT_EQ(sh[0]->what, "phase starts: fill");
  EXPECT_DOUBLE_EQ(sh[0]->time_s, 0.2);
  EXPECT_EQ(sh[1]->what, "phase starts: torque");
  EXPECT_NEAR(sh[1]->time_s, 0.24, 1e-12);  // the fill's 0.04 s
  EXPECT_EQ(sh[2]->what, "phase starts: inertia");
  EXPECT_EQ(sh[2]->value, 1.0);  // ended by its condition: B1's torque at zero
  EXPECT_LT(sh[2]->time_s, 0.24 + 0.15);
  EXPECT_EQ(sh[3]->what, "phase starts: end");
  EXPECT_EQ(sh[3]->value, 1.0);  // C2's slip below 100 rpm
  EXPECT_EQ(sh[4]->what, "shift phases done");
  // B1's torque is at zero when the torque phase ends (|T| = 1 N·m, the condition's level).
  const Trajectory& tr = r.trajectory;
  const int t = tr.Column("time_s"), tb = tr.Column("B1_torque_Nm");
  for (const auto& row : tr.rows)
    if (std::abs(row[t] - sh[2]->time_s) < 0.5e-3) EXPECT_LT(std::abs(row[tb]), 30.0);
  EXPECT_EQ(r.MetricValue("shift.oncoming_slope_W"), 1.0);  // C2's slip +205 rad/s: Slope A
  EXPECT_EQ(r.MetricValue("shift.completed"), 1.0);
}

TEST(DrivelineEvWedge, FirstIsHeldByB1WithinItsCapacityUntilTheCommand) {
  const SimResult& r = Shipped();
  for (const ModelEvent* e : Events(r, "B1")) EXPECT_GE(e->time_s, 0.2) << e->what;
  // Static capacity μ_s N R_cp F_n against the reaction, and the ring's share of the set's
  // torques (T_S : T_R : T_C = 1 : K : −(1+K)): with the sun's side carrying the motor's
  // torque less its inertia's, the ring reacts K times the sun's.
  const Trajectory& tr = r.trajectory;
  const int t = tr.Column("time_s"), tb = tr.Column("B1_torque_Nm"), fb = tr.Column("B1_fn_N"),
            mb = tr.Column("B1_mode");
  int n = 0;
  for (const auto& row : tr.rows) {
    if (row[t] >= 0.2) break;
    ++n;
    EXPECT_EQ(row[mb], 0.0);  // stuck
    EXPECT_LE(std::abs(row[tb]), 0.14 * 8 * 0.105 * row[fb]);
    // K · T_motor less the inertias' share, once the half-shaft has wound up from its
    // untwisted start (≈ 5 ms).
    if (row[t] > 0.02) EXPECT_NEAR(std::abs(row[tb]), 2.0 * 120.0, 0.05 * 240.0);
  }
  EXPECT_GT(n, 100);
}

TEST(DrivelineEvWedge, OneReleaseOneLockAndTheBalanceCloses) {
  const SimResult& r = Shipped();
  int b1_locks = 0, c2_locks = 0, b1_free = 0;
  for (const ModelEvent* e : Events(r, "B1")) {
    b1_locks += e->what == "lock";
    b1_free += e->what == "free";
  }
  for (const ModelEvent* e : Events(r, "C2")) c2_locks += e->what == "lock";
  // The released block is parked by the tracker (-1300 N, clearance): B1 never re-engages.
  EXPECT_EQ(b1_locks, 0);
  EXPECT_EQ(b1_free, 1);
  EXPECT_EQ(c2_locks, 1);
  EXPECT_NEAR(r.MetricValue("clutch.C2.lock_time_s") - 0.2, r.MetricValue("shift.shift_time_s"),
              1e-12);
  const double sources = std::abs(r.MetricValue("driveline.external_work_J"));
  EXPECT_GT(sources, 1e4);
  EXPECT_NEAR(r.MetricValue("driveline.energy_balance_residual_J"), 0.0, 1e-5 * sources);
  // The shift's heat is C2's; B1 releases at (almost) zero slip.
  EXPECT_GT(r.MetricValue("clutch.C2.friction_work_J"), 1000.0);
  EXPECT_LT(r.MetricValue("clutch.B1.friction_work_J"), 1.0);
}

TEST(DrivelineEvWedge, JerkIsTheFilterStateNotTheSamples) {
  // The jerk filter's states make the RMS a quadrature and the dip a refined extremum:
  // independent of sample_rate_Hz (a sampled derivative is not).
  const SimResult& a = Shipped();  // 1000 Hz
  const SimResult b = RunEv(250.0), c = RunEv(4000.0);
  for (const SimResult* s : {&b, &c}) {
    EXPECT_NEAR(s->MetricValue("shift.jerk_rms_m_s3"), a.MetricValue("shift.jerk_rms_m_s3"),
                1e-8 * a.MetricValue("shift.jerk_rms_m_s3"));
    EXPECT_NEAR(s->MetricValue("shift.output_torque_dip_Nm"),
                a.MetricValue("shift.output_torque_dip_Nm"),
                1e-8 * a.MetricValue("shift.output_torque_dip_Nm"));
    // The peak is the largest sample of a smooth state: within its curvature over a sample.
    EXPECT_NEAR(s->MetricValue("shift.jerk_peak_m_s3"), a.MetricValue("shift.jerk_peak_m_s3"),
                2e-3 * a.MetricValue("shift.jerk_peak_m_s3"));
  }
  EXPECT_GT(a.MetricValue("shift.jerk_rms_m_s3"), 1.0);
}

}  // namespace
}  // namespace wedgeshift
