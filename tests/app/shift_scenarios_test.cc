// The paper's shift scenarios as shipped (data/scenarios): what issue 3 asks them to show.
// These run the real data through the strict loader, so a broken data file fails here too.
#include <algorithm>
#include <cmath>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "core/common/error.h"
#include "core/sim/simulate.h"
#include "tests/app/test_support/shipped_scenario.h"

namespace wedgeshift {
namespace {

using shipped_scenario::kScenarios;
using shipped_scenario::M;
using shipped_scenario::RunScenario;

TEST(ShiftScenarios, A_UpshiftOnSlopeACompletes) {
  const SimulateOutcome a = RunScenario("a_upshift_1_2_slope_a");
  EXPECT_EQ(M(a, "shift.completed"), 1.0);
  EXPECT_EQ(M(a, "shift.oncoming_slope_W"), 1.0);  // the §4.1 rule picks Slope A
  EXPECT_GT(M(a, "shift.shift_time_s"), 0.1);
  EXPECT_LE(M(a, "shift.peak_current_A"), 4.0 + 1e-9);  // the current limit holds
  // After the shift the gear is 2nd: input / output speed = 2.965 (the final state is locked).
  EXPECT_NEAR(M(a, "final.input_speed_rpm") / M(a, "final.output_speed_rpm"), 2.965, 2e-3);
  EXPECT_EQ(M(a, "final.CB26_held"), 1.0);
  EXPECT_EQ(M(a, "final.CB1R_held"), 0.0);
}

TEST(ShiftScenarios, B_WrongSlopeNeverLocksAndCarriesLessTorque) {
  const SimulateOutcome a = RunScenario("a_upshift_1_2_slope_a");
  const SimulateOutcome b = RunScenario("b_upshift_1_2_slope_b");
  EXPECT_EQ(M(b, "shift.oncoming_slope_W"), -1.0);
  EXPECT_EQ(M(b, "shift.completed"), 0.0);
  EXPECT_EQ(M(b, "final.CB26_held"), 0.0);
  EXPECT_GT(std::abs(M(b, "final.CB26_slip_rpm")), 100.0);  // still slipping at the end
  // Self-weakened: much less force, and less output torque over (a)'s shift.
  EXPECT_LT(M(b, "shift.oncoming_peak_F_n_N"), 0.6 * M(a, "shift.oncoming_peak_F_n_N"));
  const double t0 = M(a, "shift.command_time_s"), t1 = t0 + M(a, "shift.shift_time_s");
  EXPECT_LT(b.result.trajectory.MeanOver("output_torque_Nm", t0, t1),
            0.9 * a.result.trajectory.MeanOver("output_torque_Nm", t0, t1));
}

TEST(ShiftScenarios, C_HydraulicBaselineCompletes) {
  const SimulateOutcome c = RunScenario("c_upshift_1_2_hydraulic");
  EXPECT_EQ(M(c, "shift.completed"), 1.0);
  EXPECT_EQ(M(c, "shift.peak_current_A"), 0.0);
  EXPECT_NEAR(M(c, "final.input_speed_rpm") / M(c, "final.output_speed_rpm"), 2.965, 2e-3);
}

TEST(ShiftScenarios, D_PowerOffDownshiftCompletesOnTheRuleSlopeAndFailsOnTheOther) {
  const SimulateOutcome d = RunScenario("d_downshift_2_1_slope_a");
  EXPECT_EQ(M(d, "shift.completed"), 1.0);
  EXPECT_EQ(M(d, "shift.oncoming_slope_W"), 1.0);  // Slope A, as the paper
  EXPECT_LT(M(d, "shift.output_torque_pre_Nm"), 0.0);  // power off: the vehicle drives
  EXPECT_NEAR(M(d, "final.input_speed_rpm") / M(d, "final.output_speed_rpm"), 4.584, 3e-3);
  const SimulateOutcome w = RunScenario("d_downshift_2_1_wrong_slope");
  EXPECT_EQ(M(w, "shift.oncoming_slope_W"), -1.0);
  EXPECT_EQ(M(w, "shift.completed"), 0.0);
  EXPECT_LT(M(w, "shift.oncoming_peak_F_n_N"), 0.6 * M(d, "shift.oncoming_peak_F_n_N"));
}

TEST(ShiftScenarios, E_UpshiftFiveSixOnSlopeBCompletesAndDegradesOnSlopeA) {
  const SimulateOutcome e = RunScenario("e_upshift_5_6_slope_b");
  EXPECT_EQ(M(e, "shift.completed"), 1.0);
  EXPECT_EQ(M(e, "shift.oncoming_slope_W"), -1.0);  // the on-coming slip is negative: Slope B
  EXPECT_NEAR(M(e, "final.input_speed_rpm") / M(e, "final.output_speed_rpm"), 0.746, 2e-3);
  // The other slope still locks this light shift, but later, with more current and flare.
  const SimulateOutcome w = RunScenario("e_upshift_5_6_wrong_slope");
  EXPECT_EQ(M(w, "shift.oncoming_slope_W"), 1.0);
  const bool failed = M(w, "shift.completed") == 0.0;
  EXPECT_TRUE(failed || M(w, "shift.shift_time_s") > 1.3 * M(e, "shift.shift_time_s"));
  EXPECT_GT(M(w, "shift.engine_flare_rpm"), M(e, "shift.engine_flare_rpm"));
}

TEST(ShiftScenarios, G_DynoShiftWithHydraulicOffgoingCompletes) {
  const SimulateOutcome g = RunScenario("g_dyno_1_2_15pct");
  EXPECT_EQ(M(g, "shift.completed"), 1.0);
  EXPECT_EQ(M(g, "shift.oncoming_slope_W"), 1.0);
}

// Peak |v| of a trajectory column over t0 <= t <= t1.
double PeakOver(const Trajectory& tr, const std::string& column, double t0, double t1) {
  const auto t = tr.Series("time_s");
  const auto v = tr.Series(column);
  double p = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) p = std::max(p, std::abs(v[i]));
  return p;
}

// Issue 11 §1: a held wedge is damped by its own interface (MODEL.md §3), so with the default
// lossless actuator neither block rings while its clutch holds: CB1R holding 1st before the
// command, CB26 holding 2nd from 0.1 s after its lock (the fixed share λ/N left them ringing
// at ±0.27–0.42 and ±0.12–0.23 rad/s).
TEST(ShiftScenarios, A_HeldWedgesDoNotRing) {
  const SimulateOutcome a = RunScenario("a_upshift_1_2_slope_a");
  const Trajectory& tr = a.result.trajectory;
  EXPECT_EQ(PeakOver(tr, "CB1R_held", 1.5, 3.0), 1.0);
  EXPECT_LT(PeakOver(tr, "CB1R_theta_wb_dot_rad_s", 1.5, 3.0), 0.05);
  const double lock = M(a, "shift.command_time_s") + M(a, "shift.shift_time_s");
  const double t_end = tr.rows.back()[0];
  ASSERT_LT(lock + 0.3, t_end);
  const auto t = tr.Series("time_s");
  const auto held = tr.Series("CB26_held");
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > lock + 1e-3) EXPECT_EQ(held[i], 1.0) << "t " << t[i];
  EXPECT_LT(PeakOver(tr, "CB26_theta_wb_dot_rad_s", lock + 0.1, t_end), 0.05);
}

// The end phase's "time to the peak" (paper §5: 0.08–0.14 s) is measured within the shift:
// from the end phase's start to the earlier of its end and the shift window's end (lock +
// 0.3 s), never from the slow creep of the locked clutch long after (it came out longer than
// the whole shift for (d) and (e)). Checked on the real runs against their trajectories.
TEST(ShiftScenarios, EndPhaseTimeToPeakLiesWithinTheShift) {
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"a_upshift_1_2_slope_a", "CB26"}, {"d_downshift_2_1_slope_a", "CB1R"},
      {"e_upshift_5_6_slope_b", "CB26"}, {"g_dyno_1_2_15pct", "CB26"}};
  for (const auto& [stem, oncoming] : runs) {
    SCOPED_TRACE(stem);
    const SimulateOutcome r = RunScenario(stem);
    const double t_cmd = M(r, "shift.command_time_s");
    const double te = t_cmd + M(r, "shift.phase.end.start_s");
    const double te_end = std::min(te + M(r, "shift.phase.end.duration_s"),
                                   M(r, "shift.window_end_s"));
    const double ttp = M(r, "shift.end_phase.time_to_peak_s");
    EXPECT_GE(ttp, 0.0);
    EXPECT_LE(te + ttp, te_end + 1e-12);
    EXPECT_LT(ttp, M(r, "shift.shift_time_s"));
    // The peak is the trajectory's largest on-coming F_n in that span, or above it by what
    // lies between samples (the parabola through the samples around a smooth peak, or the
    // row at an event), within a sample interval of it.
    const Trajectory& tr = r.result.trajectory;
    const std::string col = oncoming + "_F_n_N";
    const double peak = PeakOver(tr, col, te, te_end);
    const double metric = M(r, "shift.end_phase.F_n_peak_N");
    EXPECT_GE(metric, peak - 1e-9 * peak);
    EXPECT_LE(metric, peak * (1.0 + 2e-4));
    const auto t = tr.Series("time_s");
    const auto F = tr.Series(col);
    double nearest = 1e9;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (std::abs(t[i] - (te + ttp)) <= 1e-3 + 1e-12) nearest = std::min(nearest, metric - F[i]);
    EXPECT_LE(nearest, 2e-4 * peak) << "no sample near te + time_to_peak holds the peak";
  }
}

TEST(ShiftScenarios, PositionTrackingFollowsTheDesiredForce) {
  // Inertia phase of (a): the on-coming F_n tracks the calibration's desired force (1200 N
  // at 0.05 s into the phase, rising to 1500 N at 0.6 s).
  const SimulateOutcome a = RunScenario("a_upshift_1_2_slope_a");
  const double ts = M(a, "shift.command_time_s") + M(a, "shift.phase.inertia.start_s");
  const auto t = a.result.trajectory.Series("time_s");
  const auto F = a.result.trajectory.Series("CB26_F_n_N");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double tau = t[i] - ts;
    if (tau < 0.1 || tau > 0.15) continue;
    const double F_d = 1200.0 + (1500.0 - 1200.0) * (tau - 0.05) / 0.55;
    EXPECT_NEAR(F[i], F_d, 0.1 * F_d) << "t = " << t[i];
  }
}

TEST(ShiftScenarios, InitialOutputTorqueWindsUpTheShaft) {
  // a_shift_only_1_2 starts at output_torque0_Nm = 330: T_v = k_v φ at equal speeds (A.31).
  const SimulateOutcome a = RunScenario("a_shift_only_1_2");
  EXPECT_NEAR(a.result.trajectory.rows.front()[a.result.trajectory.Column("output_torque_Nm")],
              330.0, 1e-9);
}

TEST(ShiftScenarios, CalibrationCurrentLimitHolds) {
  Overrides o;
  o.Set("powertrain.shift.current_limit_A", 2.0);
  const SimulateOutcome a = RunScenario("a_shift_only_1_2", o);
  EXPECT_LE(M(a, "shift.peak_current_A"), 2.0 + 1e-9);
  EXPECT_GT(M(a, "shift.peak_current_A"), 1.9);  // the tracker does hit the limit
}

TEST(ShiftScenarios, ModelJerkIsTheDerivativeOfTheAcceleration) {
  // vehicle_jerk_raw_m_s3 comes from the state derivative; it must match the central
  // difference of the sampled acceleration (1 kHz); vehicle_jerk_m_s3, the filtered jerk
  // (core/shift/jerk_filter.h), that of the filtered acceleration. The tolerance scales with the signal: 0.5 % of the
  // difference plus 0.2 % of the window's RMS jerk. (The road-load term of the jerk is ≈ 3 %
  // of it here: the absolute floor of 0.05 m/s³ used before, ≈ 25 % of the jerk, let a
  // flipped sign of that term pass.) The window starts after the converter's speed ratio
  // crosses its table node λ = 0.9 at 0.718 s. Run at rtol 1e-8 (the file: 1e-6): with the
  // C¹ converter curves CVODE takes long steps here, and at 1e-6 the samples it interpolates
  // within a step carry ~0.8 % error in the difference quotient — the interpolation's, not
  // the jerk's; at 1e-8 the check measures the jerk.
  Overrides tight;
  tight.Set("solver.rtol", 1e-8);
  const SimulateOutcome r = RunScenario("gear1_throttle_steps", tight);
  const auto t = r.result.trajectory.Series("time_s");
  const auto a = r.result.trajectory.Series("vehicle_accel_m_s2");
  const auto j = r.result.trajectory.Series("vehicle_jerk_raw_m_s3");
  const auto af = r.result.trajectory.Series("vehicle_accel_filtered_m_s2");
  const auto jf = r.result.trajectory.Series("vehicle_jerk_m_s3");
  const double t0 = 0.77, t1 = 1.1;
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) sum += j[i] * j[i], ++n;
  ASSERT_GT(n, 300);
  const double rms = std::sqrt(sum / n);
  EXPECT_GT(rms, 0.1);
  int checked = 0;
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    if (t[i] < t0 || t[i] > t1) continue;
    const double fd = (a[i + 1] - a[i - 1]) / (t[i + 1] - t[i - 1]);
    EXPECT_NEAR(j[i], fd, 5e-3 * std::abs(fd) + 2e-3 * rms) << "t = " << t[i];
    const double fdf = (af[i + 1] - af[i - 1]) / (t[i + 1] - t[i - 1]);
    EXPECT_NEAR(jf[i], fdf, 5e-3 * std::abs(fdf) + 2e-3 * rms) << "filtered, t = " << t[i];
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

TEST(ShiftScenarios, ConcurrentRunsShareNothing) {
  // No globals: the same shift on four threads at once gives the sequential result exactly.
  Scenario sc;
  LoadScenarioFile(kScenarios + "a_shift_only_1_2.yaml", &sc);
  const SimulateOutcome ref = Simulate(sc);
  std::vector<SimulateOutcome> out(4);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) threads.emplace_back([&, k] { out[k] = Simulate(sc); });
  for (auto& t : threads) t.join();
  for (const auto& r : out) {
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(r.result.trajectory.rows, ref.result.trajectory.rows);
    EXPECT_EQ(r.result.stats.steps, ref.result.stats.steps);
  }
}

TEST(ShiftScenarios, BadCalibrationsGiveClearErrors) {
  auto expect = [](const Overrides& o, const std::vector<std::string>& parts) {
    Scenario sc;
    try {
      LoadScenarioFile(kScenarios + "a_upshift_1_2_slope_a.yaml", &sc, o);
      Simulate(sc);
      FAIL() << "expected an InputError";
    } catch (const InputError& e) {
      for (const auto& p : parts)
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " / " << p;
    }
  };
  Overrides order;
  order.Set("powertrain.shift.phases[1].name", "inertia");
  expect(order, {"phases[1].name", "fill, torque, inertia, end"});
  Overrides cond;
  cond.Set("powertrain.shift.phases[0].end_when", "whenever");
  expect(cond, {"phases[0].end_when", "duration", "offgoing_torque_zero"});
  Overrides gear;
  gear.Set("powertrain.shift.to_gear", "3");
  expect(gear, {"powertrain.shift", "on-coming", "'C35R' has no actuator"});  // 1->3: C35R
  Overrides not_c2c;
  not_c2c.Set("powertrain.shift.to_gear", "5");
  expect(not_c2c, {"powertrain.shift", "not a clutch-to-clutch shift"});
  Overrides no_gear;
  no_gear.Set("powertrain.shift.to_gear", "9");
  expect(no_gear, {"9"});
}

}  // namespace
}  // namespace wedgeshift
