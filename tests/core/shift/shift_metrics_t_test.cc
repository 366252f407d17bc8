// The shift metrics on AutoDiff samples (core/shift/shift_metrics_t.h, issue 7): with each
// sample carrying d signal/dp and the lock time carrying dτ/dp, the metrics' derivatives are
// the closed forms of the synthetic signals below; on doubles they are the metrics.
#include "core/shift/shift_metrics_t.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/common/autodiff.h"

namespace wedgeshift {
namespace {

using shift_metrics_t::ShiftMetricsT;

// 0..1 s at 1 kHz. Parameter p (= 1) scales the jerk, jerk = p cos(8t); the friction work grows
// as w = 50 t²; the output torque is 300 − p·40 sin(πt) (a dip of 40 p at t = 0.5 s); the
// lock at 0.6 s moves with dτ/dp = 0.25 (a second direction q moves the command time).
struct Synthetic {
  std::vector<std::string> columns = {"time_s", "vehicle_jerk_m_s3", "output_torque_Nm",
                                      "input_speed_rpm", "output_speed_rpm", "CB26_friction_work_J"};
  std::vector<std::vector<SensAD>> rows;
  Synthetic() {
    const auto d = [](double a, double b) {
      SensDerivVector v(2);
      v << a, b;
      return v;
    };
    for (int i = 0; i <= 1000; ++i) {
      const double t = i * 1e-3;
      rows.push_back({SensAD(t, d(0, 0)), SensAD(std::cos(8 * t), d(std::cos(8 * t), 0)),
                      SensAD(300 - 40 * std::sin(M_PI * t), d(-40 * std::sin(M_PI * t), 0)),
                      SensAD(2000, d(0, 0)), SensAD(1000, d(0, 0)), SensAD(50 * t * t, d(0, 0))});
    }
  }
};

ShiftTimeline Timeline() {
  ShiftTimeline tl;
  tl.active = true;
  tl.oncoming = "CB26";
  tl.offgoing = "CB1R";
  tl.command_time = 0.1;
  tl.lock_time = 0.6;
  tl.phase_names = {"only"};
  tl.phase_starts = {0.1, 0.6};
  return tl;
}

const shift_metrics_t::MetricT<SensAD>& Find(const std::vector<shift_metrics_t::MetricT<SensAD>>& m,
                                             const std::string& key) {
  for (const auto& v : m)
    if (v.key == key) return v;
  ADD_FAILURE() << "no metric " << key;
  static shift_metrics_t::MetricT<SensAD> none;
  return none;
}

TEST(ShiftMetricsT, DerivativesFollowTheSamplesAndTheLockTime) {
  const Synthetic s;
  const ShiftTimeline tl = Timeline();
  SensDerivVector dl(2), dc(2), z = SensDerivVector::Zero(2);
  dl << 0.25, 0.0;
  dc << 0.0, 1.0;
  shift_metrics_t::Times<SensAD> tm{SensAD(0.1, dc), SensAD(0.6, dl), SensAD(-1.0, z),
                                    {SensAD(0.1, dc), SensAD(0.6, dl)}};
  shift_metrics_t::Table<SensAD> table{&s.columns, &s.rows, SensAD(0.0, z)};
  ShiftMetricInputs in;
  in.kind = "upshift";
  in.after_lock = 0.2;
  const auto m = ShiftMetricsT<SensAD>(table, tl, tm, in);
  // Shift time τ − t_cmd: ∂/∂p = 0.25, ∂/∂q = −1.
  const SensAD& ts = Find(m, "shift.shift_time_s").value;
  EXPECT_DOUBLE_EQ(ts.value(), 0.5);
  EXPECT_NEAR(ts.derivatives()(0), 0.25, 1e-12);
  EXPECT_NEAR(ts.derivatives()(1), -1.0, 1e-12);
  // RMS of p·cos(8t) over the window is p times the RMS of cos: d/dp = the RMS itself (the
  // window end moves with p too, but the sample set does not change under a small move).
  const SensAD& rms = Find(m, "shift.jerk_rms_m_s3").value;
  EXPECT_NEAR(rms.derivatives()(0), rms.value(), 1e-12);
  // Friction energy w(t1) − w(t_cmd), t1 = τ + 0.2 = 0.8: d/dp = w'(0.8) dτ/dp = 100·0.8·0.25
  // (interpolated between samples: exact for the sampled slope to O(dt)), d/dq = −w'(0.1).
  const SensAD& e = Find(m, "shift.friction_energy.CB26_J").value;
  EXPECT_NEAR(e.value(), 50 * (0.64 - 0.01), 1e-9);
  EXPECT_NEAR(e.derivatives()(0), 100 * 0.8 * 0.25, 100 * 1e-3 * 0.25);
  EXPECT_NEAR(e.derivatives()(1), -100 * 0.1, 100 * 1e-3);
  // The dip 40 p sin(π·0.5) at the unique minimum sample: d/dp = 40 (the pre-shift level
  // 300 − 40 sin(0.1π) moves too: −40 sin(0.1π)).
  const auto& dip = Find(m, "shift.output_torque_dip_Nm");
  EXPECT_TRUE(dip.smooth);
  EXPECT_NEAR(dip.value.derivatives()(0), 40.0 - 40.0 * std::sin(0.1 * M_PI), 1e-6);
  // The flag has a zero derivative; no flare (the input speed never rises): 0 and d/dp = 0.
  EXPECT_EQ(Find(m, "shift.completed").value.derivatives().norm(), 0.0);
  EXPECT_EQ(Find(m, "shift.engine_flare_rpm").value.value(), 0.0);
  EXPECT_EQ(Find(m, "shift.engine_flare_rpm").value.derivatives().norm(), 0.0);
}

TEST(ShiftMetricsT, DoubleInstantiationIsComputeShiftMetrics) {
  const Synthetic s;
  Trajectory tr;
  tr.columns = s.columns;
  for (const auto& r : s.rows) {
    tr.rows.emplace_back();
    for (const SensAD& v : r) tr.rows.back().push_back(v.value());
  }
  ShiftMetricInputs in;
  in.kind = "upshift";
  const std::vector<Metric> plain = ComputeShiftMetrics(tr, Timeline(), in);
  const SensDerivVector z = SensDerivVector::Zero(2);
  shift_metrics_t::Times<SensAD> tm{SensAD(0.1, z), SensAD(0.6, z), SensAD(-1.0, z),
                                    {SensAD(0.1, z), SensAD(0.6, z)}};
  shift_metrics_t::Table<SensAD> table{&s.columns, &s.rows, SensAD(0.0, z)};
  const auto ad = ShiftMetricsT<SensAD>(table, Timeline(), tm, in);
  ASSERT_EQ(plain.size(), ad.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(plain[i].key, ad[i].key);
    EXPECT_DOUBLE_EQ(plain[i].value, ad[i].value.value()) << plain[i].key;
  }
}

// The on-coming force of an end phase from te = 0.3 s: a ramp F = 1000 + k (t − te), k = 10 kN/s,
// until its block sticks at τ = 0.3505 s (two event rows at τ, whose time column carries
// dτ/dp = 1), then the plateau P = 1000 + k (τ − te) (its rows move with k dτ/dp). So
// F_n_peak = P with dP/dp = k; time_to_peak = τ − te with d/dp = 1; the 90 % crossing lies on
// the ramp at te + 0.9 (τ − te) with d/dp = 0.9 (the level moves, the ramp does not).
// `plateau_slopes`: the plateau rows' dF/dp alternate between k and this times k.
struct EndPhase {
  std::vector<std::string> columns = {"time_s", "vehicle_jerk_m_s3", "output_torque_Nm",
                                      "input_speed_rpm", "output_speed_rpm", "CB26_F_n_N"};
  std::vector<std::vector<SensAD>> rows;
  static constexpr double te = 0.3, tau = 0.3505, k = 1e4;
  explicit EndPhase(double plateau_slopes = 1.0) {
    const auto d = [](double a) {
      SensDerivVector v(1);
      v << a;
      return v;
    };
    const double P = 1000 + k * (tau - te);
    const auto row = [&](double t, double dt, double F, double dF) {
      rows.push_back({SensAD(t, d(dt)), SensAD(0.0, d(0)), SensAD(300.0, d(0)), SensAD(2000, d(0)),
                      SensAD(1000, d(0)), SensAD(F, d(dF))});
    };
    int n = 0;
    for (int i = 0; i <= 1000; ++i) {
      const double t = i * 1e-3;
      if (t > tau && rows.size() > 0 && rows.back()[0].value() < tau) {
        row(tau, 1.0, P, k);  // the stick: the state just before and just after, one instant
        row(tau, 1.0, P, k);
      }
      if (t < tau) row(t, 0.0, t < te ? 1000.0 : 1000 + k * (t - te), 0.0);
      else row(t, 0.0, P, (n++ % 2 == 0) ? k : plateau_slopes * k);
    }
  }
};

std::vector<shift_metrics_t::MetricT<SensAD>> EndPhaseMetrics(const EndPhase& s) {
  ShiftTimeline tl;
  tl.active = true;
  tl.oncoming = "CB26";
  tl.offgoing = "CB1R";
  tl.command_time = 0.1;
  tl.lock_time = 0.6;
  tl.phase_names = {"end"};
  tl.phase_starts = {EndPhase::te};
  const SensDerivVector z = SensDerivVector::Zero(1);
  shift_metrics_t::Times<SensAD> tm{SensAD(0.1, z), SensAD(0.6, z), SensAD(-1.0, z),
                                    {SensAD(EndPhase::te, z)}};
  shift_metrics_t::Table<SensAD> table{&s.columns, &s.rows, SensAD(0.0, z)};
  ShiftMetricInputs in;
  in.kind = "upshift";
  in.after_lock = 0.2;
  return ShiftMetricsT<SensAD>(table, tl, tm, in);
}

// Issue 20 §4: a peak on a plateau (a held block's force) is differentiable when the plateau
// moves as one, and its time is the plateau's first row, an event row whose time moves.
TEST(ShiftMetricsT, APlateauFromAStickIsDifferentiableWithItsTimeAndTheCrossing) {
  const auto m = EndPhaseMetrics(EndPhase());
  const auto& peak = Find(m, "shift.end_phase.F_n_peak_N");
  EXPECT_TRUE(peak.smooth);
  EXPECT_DOUBLE_EQ(peak.value.value(), 1000 + EndPhase::k * (EndPhase::tau - EndPhase::te));
  EXPECT_NEAR(peak.value.derivatives()(0), EndPhase::k, 1e-9);
  const auto& tp = Find(m, "shift.end_phase.time_to_peak_s");
  EXPECT_TRUE(tp.smooth);
  EXPECT_NEAR(tp.value.value(), EndPhase::tau - EndPhase::te, 1e-15);
  EXPECT_NEAR(tp.value.derivatives()(0), 1.0, 1e-12);
  const auto& t90 = Find(m, "shift.end_phase.rise_time_90_s");
  EXPECT_TRUE(t90.smooth);
  EXPECT_NEAR(t90.value.value(), 0.9 * (EndPhase::tau - EndPhase::te), 1e-12);
  EXPECT_NEAR(t90.value.derivatives()(0), 0.9, 1e-9);
}

// A plateau whose rows move differently (every other row at half the rate): the peak jumps
// between rows under a perturbation, so it is flagged, and so is its time.
TEST(ShiftMetricsT, APlateauThatDoesNotMoveAsOneIsFlagged) {
  const auto m = EndPhaseMetrics(EndPhase(0.5));
  EXPECT_FALSE(Find(m, "shift.end_phase.F_n_peak_N").smooth);
  EXPECT_FALSE(Find(m, "shift.end_phase.time_to_peak_s").smooth);
  EXPECT_FALSE(Find(m, "shift.end_phase.rise_time_90_s").smooth);
}

}  // namespace
}  // namespace wedgeshift
