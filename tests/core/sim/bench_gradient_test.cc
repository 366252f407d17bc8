// Exact gradients of the bench scenario (f) through its contact / release / slope events
// against central finite differences of plain runs (issue 7). A few pinned pairs; the full
// step study with the FD noise floor is docs/gradients.md (`wedgeshift gradient --fd-steps`).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/gradient.h"
#include "tests/core/test_support/bench_f_short.h"

namespace wedgeshift {
namespace {

// Scenario (f), Slope A, shortened to the first engage and release (1 contact, 1 force<0,
// 1 open), at tight tolerances so the FD floor sits well below the 1e-4 agreement.
Scenario BenchF() { return test_support::BenchFShort("bench_f_short", 1e-10, 1e-12); }

const std::vector<std::string> kWrt = {
    "bench.actuator.alpha_deg",     "bench.actuator.n",        "bench.actuator.k_wp_N_per_m",
    "bench.actuator.clutch.mu_k",   "bench.actuator.S_wb0_m",  "bench.current.current_A[1]",
    "bench.current.time_s[1]",      "bench.current.time_s[3]"};

TEST(BenchGradient, MatchesCentralFiniteDifferencesThroughEvents) {
  const Scenario sc = BenchF();
  GradientRequest rq;
  rq.wrt = kWrt;
  rq.metrics = {"event.contact.time_s", "F_n_N@0.12", "clutch.friction_work_J",
                "actuator.electrical_energy_J", "final.theta_wb_rad", "event.open.time_s"};
  const GradientResult g = ComputeGradient(sc, rq);
  ASSERT_EQ(g.metrics.size(), rq.metrics.size());
  const auto fd = FiniteDifferenceGradient(sc, kWrt, rq.metrics, 1e-5);
  for (std::size_t i = 0; i < rq.metrics.size(); ++i) {
    const MetricGradient& m = g.metrics[i];
    ASSERT_TRUE(m.differentiable) << m.name << ": " << m.note;
    double scale = 0.0;  // the metric's gradient norm: entries far below it are FD noise
    for (double v : m.gradient) scale = std::max(scale, std::abs(v));
    for (std::size_t k = 0; k < kWrt.size(); ++k) {
      const double ex = m.gradient[k], f = fd[i][k];
      EXPECT_NEAR(ex, f, 1e-4 * std::abs(ex) + 1e-6 * scale) << m.name << " d/d " << kWrt[k];
    }
  }
}

TEST(BenchGradient, CountsAndFlatPeaksAreReportedNotDifferentiable) {
  const Scenario sc = BenchF();
  GradientRequest rq;
  rq.wrt = {"bench.actuator.alpha_deg"};
  rq.metrics = {"events.count", "max.current_cmd_A", "event.contact[7].time_s"};
  const GradientResult g = ComputeGradient(sc, rq);
  for (const MetricGradient& m : g.metrics) {
    EXPECT_FALSE(m.differentiable) << m.name;
    EXPECT_TRUE(m.gradient.empty()) << m.name;
    EXPECT_FALSE(m.note.empty()) << m.name;
  }
}

// What a fit's Jacobian uses: every signal's gradient at every sample, the same numbers as the
// metric at that sample.
TEST(BenchGradient, KeptSignalGradientsAreTheSampleMetrics) {
  const Scenario sc = BenchF();
  GradientRequest rq;
  rq.wrt = {"bench.actuator.alpha_deg", "bench.current.time_s[1]"};
  rq.metrics = {"F_n_N@0.12", "final.theta_wb_rad"};
  rq.keep_signal_gradients = true;
  const GradientResult g = ComputeGradient(sc, rq);
  const int col = g.trajectory.Column("F_n_N");
  ASSERT_EQ(g.trajectory.rows.size(), g.signal_gradients.size());
  std::size_t row = 0;
  while (row < g.trajectory.rows.size() && std::abs(g.trajectory.rows[row][0] - 0.12) > 5e-4) ++row;
  ASSERT_LT(row, g.trajectory.rows.size());
  for (int k = 0; k < 2; ++k)
    EXPECT_EQ(g.signal_gradients[row][col * 2 + k], g.metrics[0].gradient[k]);
  const int th = g.trajectory.Column("theta_wb_rad");
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR(g.signal_gradients.back()[th * 2 + k], g.metrics[1].gradient[k],
                1e-9 * std::abs(g.metrics[1].gradient[k]));
}

TEST(BenchGradient, UnknownMetricOrParameterIsAOneLineInputError) {
  const Scenario sc = BenchF();
  GradientRequest rq;
  rq.wrt = {"bench.actuator.alpha_deg"};
  rq.metrics = {"final.F_n"};
  try {
    ComputeGradient(sc, rq);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("F_n_N"), std::string::npos) << e.what();
  }
  rq.metrics = {"final.F_n_N"};
  rq.wrt = {"bench.actuator.alpha"};
  EXPECT_THROW(ComputeGradient(sc, rq), InputError);
}

}  // namespace
}  // namespace wedgeshift
