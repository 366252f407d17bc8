// Shift metrics on synthetic signals with known answers.
#include "core/shift/shift_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace wedgeshift {
namespace {

// 0..2 s at 1 kHz: acceleration a = 2 t (jerk 2), output torque 300 N·m with a dip to 200
// between 1.1 and 1.2 s, a friction work growing at 100 W, an on-coming force that starts its
// end phase (t = 1.5 s) at 1000 N and ramps to 3000 N in 0.1 s.
Trajectory Synthetic() {
  Trajectory tr;
  tr.columns = {"time_s",          "vehicle_accel_m_s2", "output_torque_Nm", "input_speed_rpm",
                "output_speed_rpm", "CB26_friction_work_J", "CB26_F_n_N", "CB26_current_A",
                "CB26_clutch_torque_Nm", "CB1R_clutch_torque_Nm"};
  for (int i = 0; i <= 2000; ++i) {
    const double t = i * 1e-3;
    const double Tv = (t > 1.1 && t < 1.2) ? 200.0 : 300.0;
    const double F = t < 1.5 ? 1000.0 : std::min(3000.0, 1000.0 + 20000.0 * (t - 1.5));
    const double I = t < 1.3 ? 1.0 : -3.5;
    // Both clutches carry torque between 1.0 and 1.1 s: the smaller one peaks at 40 N·m.
    const double Ton = t < 1.0 ? 0.0 : 80.0, Toff = t < 1.1 ? 40.0 : 0.0;
    tr.rows.push_back({t, 2.0 * t, Tv, 3000.0 - 500.0 * t, 1000.0, 100.0 * t, F, I, Ton, Toff});
  }
  return tr;
}

ShiftTimeline Timeline() {
  ShiftTimeline tl;
  tl.active = true;
  tl.oncoming = "CB26";
  tl.offgoing = "CB1R";
  tl.command_time = 1.0;
  tl.phase_names = {"fill", "torque", "inertia", "end"};
  tl.phase_starts = {1.0, 1.1, 1.2, 1.5, 1.7};
  tl.lock_time = 1.6;
  tl.oncoming_slope = 1;
  return tl;
}

double Get(const std::vector<Metric>& m, const std::string& key) {
  for (const auto& x : m)
    if (x.key == key) return x.value;
  ADD_FAILURE() << "no metric " << key;
  return std::nan("");
}

TEST(ShiftMetrics, JerkOfAKnownRamp) {
  ShiftMetricInputs in;
  in.kind = "upshift";
  const auto m = ComputeShiftMetrics(Synthetic(), Timeline(), in);
  EXPECT_NEAR(Get(m, "shift.jerk_peak_m_s3"), 2.0, 1e-9);
  EXPECT_NEAR(Get(m, "shift.jerk_rms_m_s3"), 2.0, 1e-9);
}

// A jerk that is not constant, so RMS and peak differ: the model's own jerk column with a
// sine of amplitude 3 m/s³ and period 0.3 s over the window (command 1.0 s to lock + 0.3 =
// 1.9 s, three whole periods: RMS = 3/√2 exactly, trapezoid error ~1e-10), then a linear
// ramp 10 (t − 1) m/s³ (RMS over the window 10·0.9/√3, peak 9; 20 m/s³ at the run's end,
// outside the window).
TEST(ShiftMetrics, JerkRmsOfANonConstantJerkIsNotItsPeak) {
  ShiftMetricInputs in;
  in.kind = "upshift";
  in.after_lock = 0.3;
  const double pi = std::acos(-1.0);
  for (int shape = 0; shape < 2; ++shape) {
    Trajectory tr = Synthetic();
    tr.columns.push_back("vehicle_jerk_m_s3");
    for (auto& row : tr.rows) {
      const double t = row[0];
      const double j = shape == 0 ? 3.0 * std::sin(2.0 * pi * (t - 1.0) / 0.3) : 10.0 * (t - 1.0);
      row.push_back(j);
    }
    const auto m = ComputeShiftMetrics(tr, Timeline(), in);
    const double rms = shape == 0 ? 3.0 / std::sqrt(2.0) : 9.0 / std::sqrt(3.0);
    const double peak = shape == 0 ? 3.0 : 9.0;
    EXPECT_NEAR(Get(m, "shift.jerk_rms_m_s3"), rms, 1e-4 * rms) << shape;
    EXPECT_NEAR(Get(m, "shift.jerk_peak_m_s3"), peak, 1e-4 * peak) << shape;
  }
}

TEST(ShiftMetrics, TimesEnergiesAndTorqueDip) {
  ShiftMetricInputs in;
  in.kind = "upshift";
  in.after_lock = 0.3;
  const auto m = ComputeShiftMetrics(Synthetic(), Timeline(), in);
  EXPECT_EQ(Get(m, "shift.completed"), 1.0);
  EXPECT_NEAR(Get(m, "shift.shift_time_s"), 0.6, 1e-12);
  EXPECT_NEAR(Get(m, "shift.phase.torque.start_s"), 0.1, 1e-12);
  EXPECT_NEAR(Get(m, "shift.phase.inertia.duration_s"), 0.3, 1e-12);
  // Window: command 1.0 s to lock + 0.3 = 1.9 s; 100 W for 0.9 s.
  EXPECT_NEAR(Get(m, "shift.friction_energy.CB26_J"), 90.0, 1e-9);
  EXPECT_NEAR(Get(m, "shift.output_torque_pre_Nm"), 300.0, 1e-12);
  EXPECT_NEAR(Get(m, "shift.output_torque_dip_Nm"), 100.0, 1e-12);
  EXPECT_NEAR(Get(m, "shift.output_torque_overshoot_Nm"), 0.0, 1e-12);
  EXPECT_NEAR(Get(m, "shift.peak_current_A"), 3.5, 1e-12);
  EXPECT_NEAR(Get(m, "shift.tie_up_torque_Nm"), 40.0, 1e-12);
  EXPECT_NEAR(Get(m, "shift.engine_flare_rpm"), 0.0, 1e-12);  // input speed only falls
}

TEST(ShiftMetrics, EndPhaseForceRise) {
  ShiftMetricInputs in;
  in.kind = "upshift";
  const auto m = ComputeShiftMetrics(Synthetic(), Timeline(), in);
  EXPECT_NEAR(Get(m, "shift.end_phase.F_n_start_N"), 1000.0, 1e-9);
  EXPECT_NEAR(Get(m, "shift.end_phase.F_n_peak_N"), 3000.0, 1e-9);
  EXPECT_NEAR(Get(m, "shift.end_phase.time_to_peak_s"), 0.1, 1.1e-3);
  EXPECT_NEAR(Get(m, "shift.end_phase.rise_time_90_s"), 0.09, 1.1e-3);
}

// The end phase's peak is searched within the shift: from the end phase's start to the
// earlier of its end (1.7 s here) and the window's end (lock + after_lock). A later, larger
// force (the locked clutch's creep long after the shift) must not become the "peak".
TEST(ShiftMetrics, EndPhasePeakIsWithinTheShift) {
  Trajectory tr = Synthetic();
  const int F = tr.Column("CB26_F_n_N");
  for (auto& row : tr.rows)
    if (row[0] > 1.75) row[F] = 3000.0 + 5000.0 * (row[0] - 1.75);  // creeps up after the phase
  ShiftMetricInputs in;
  in.kind = "upshift";
  in.after_lock = 0.3;  // window to 1.9 s; the end phase (1.5–1.7 s) ends first
  auto m = ComputeShiftMetrics(tr, Timeline(), in);
  EXPECT_NEAR(Get(m, "shift.end_phase.F_n_peak_N"), 3000.0, 1e-9);
  EXPECT_NEAR(Get(m, "shift.end_phase.time_to_peak_s"), 0.1, 1.1e-3);
  // A window that closes inside the end phase (lock 1.55 s + 0.03 = 1.58 s) caps it there.
  ShiftTimeline early = Timeline();
  early.lock_time = 1.55;
  in.after_lock = 0.03;
  m = ComputeShiftMetrics(tr, early, in);
  EXPECT_NEAR(Get(m, "shift.end_phase.F_n_peak_N"), 1000.0 + 20000.0 * 0.08, 1e-6);
  EXPECT_NEAR(Get(m, "shift.end_phase.time_to_peak_s"), 0.08, 1e-9);
}

TEST(ShiftMetrics, NotLockedInTimeIsNotCompleted) {
  ShiftTimeline tl = Timeline();
  tl.lock_time = -1.0;
  ShiftMetricInputs in;
  in.kind = "upshift";
  auto m = ComputeShiftMetrics(Synthetic(), tl, in);
  EXPECT_EQ(Get(m, "shift.completed"), 0.0);
  for (const auto& x : m) EXPECT_NE(x.key, "shift.shift_time_s");
  tl.lock_time = 1.6;
  in.time_limit = 0.5;  // locked 0.6 s after the command: too late
  m = ComputeShiftMetrics(Synthetic(), tl, in);
  EXPECT_EQ(Get(m, "shift.completed"), 0.0);
}

TEST(ShiftMetrics, DownshiftFlareIsAboveTheTargetSpeed) {
  ShiftMetricInputs in;
  in.kind = "downshift";
  in.ratio_to = 2.0;  // target input speed 2000 rpm; the input starts at 2500 rpm at 1.0 s
  const auto m = ComputeShiftMetrics(Synthetic(), Timeline(), in);
  EXPECT_NEAR(Get(m, "shift.engine_flare_rpm"), 500.0, 1e-9);
}

TEST(ShiftMetrics, DerivativeAndHelpers) {
  const std::vector<double> t{0, 1, 2, 3}, y{0, 1, 4, 9};
  const auto d = Derivative(t, y);
  EXPECT_DOUBLE_EQ(d[1], 2.0);
  EXPECT_DOUBLE_EQ(d[2], 4.0);
  EXPECT_DOUBLE_EQ(ValueAt(t, y, 1.5), 2.5);
  EXPECT_DOUBLE_EQ(FirstReach(t, y, 0.0, 4.0), 2.0);
  EXPECT_DOUBLE_EQ(FirstReach(t, y, 0.0, 100.0), -1.0);
  EXPECT_DOUBLE_EQ(PeakAbs(t, y, 0.5, 2.5), 4.0);
}

}  // namespace
}  // namespace wedgeshift

namespace wedgeshift {
namespace {

// Issue 20 §6: a run that ends inside the metric window is refused, naming t_end_s and the
// end it needs; one that holds the window (or never locked) passes.
TEST(ShiftMetrics, WindowMustFitInTheRun) {
  ShiftTimeline tl;
  tl.active = true;
  tl.command_time = 0.01;
  tl.lock_time = 0.586;
  ShiftMetricInputs in;
  in.after_lock = 0.3;
  EXPECT_EQ(MetricWindowError(tl, in, 0.9), "");
  EXPECT_EQ(MetricWindowError(tl, in, 0.886), "");
  const std::string e = MetricWindowError(tl, in, 0.75);
  EXPECT_NE(e.find("t_end_s = 0.75 s"), std::string::npos) << e;
  EXPECT_NE(e.find("at least 0.886 s"), std::string::npos) << e;
  tl.lock_time = -1.0;  // no lock: the shift failed, its window is the run
  EXPECT_EQ(MetricWindowError(tl, in, 0.75), "");
}

}  // namespace
}  // namespace wedgeshift
