// solver.sensitivity_error_control (issue 7, core/sim/solver_options.h): with it off the error
// test of the sensitivity system runs on the states and quadratures alone (as CVODES'
// CVodeSetSensErrCon / CVodeSetQuadSensErrCon false), so a run whose sensitivities vary faster
// than its states takes fewer steps and fewer error-test failures; the gradients are then as
// accurate as that step sequence makes them, still close to finite differences at a looser
// tolerance.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/gradient.h"
#include "tests/core/test_support/bench_f_short.h"

namespace wedgeshift {
namespace {

// The bench (f) through its first engage and release (contact, force < 0, open): the
// sensitivities to the wedge angle and the ramp time swing through the contact while the
// states barely change, which is where the sensitivity error test adds steps.
Scenario BenchF(bool sensitivity_error_control) {
  Scenario sc = test_support::BenchFShort("bench_f_error_control", 1e-8, 1e-10);
  sc.solver.sensitivity_error_control = sensitivity_error_control;
  return sc;
}

const std::vector<std::string> kWrt = {"bench.actuator.alpha_deg", "bench.actuator.k_wp_N_per_m",
                                       "bench.actuator.clutch.mu_k", "bench.current.time_s[1]"};
const std::vector<std::string> kMetrics = {"event.contact.time_s", "F_n_N@0.12",
                                           "clutch.friction_work_J", "final.theta_wb_rad"};

GradientResult Gradient(const Scenario& sc) {
  GradientRequest rq;
  rq.wrt = kWrt;
  rq.metrics = kMetrics;
  return ComputeGradient(sc, rq);
}

TEST(SensitivityErrorControl, OffTakesFewerStepsThanOn) {
  const GradientResult on = Gradient(BenchF(true));
  const GradientResult off = Gradient(BenchF(false));
  // Same run of the states: the same events, the same metric values to the tolerance.
  EXPECT_EQ(on.stats.solver.events, off.stats.solver.events);
  for (std::size_t i = 0; i < kMetrics.size(); ++i)
    EXPECT_NEAR(on.metrics[i].value, off.metrics[i].value,
                1e-5 * std::max(1.0, std::abs(on.metrics[i].value)))
        << kMetrics[i];
  // On, the sensitivities' error test rejects steps and shortens them; off, only the states'
  // can.
  EXPECT_GT(on.stats.solver.error_test_failures, off.stats.solver.error_test_failures)
      << "on " << on.stats.solver.error_test_failures << ", off "
      << off.stats.solver.error_test_failures;
  EXPECT_GT(on.stats.solver.steps, off.stats.solver.steps + off.stats.solver.steps / 10)
      << "on " << on.stats.solver.steps << " steps, off " << off.stats.solver.steps;
}

// Worst |exact − FD| of the metrics relative to each metric's sensitivity norm
// max_k |p_k ∂m/∂p_k| (parameters of different units compare on a log scale).
double WorstFdError(const Scenario& sc) {
  const GradientResult g = Gradient(sc);
  const auto fd = FiniteDifferenceGradient(sc, kWrt, kMetrics, 1e-5);
  double worst = 0.0;
  for (std::size_t i = 0; i < kMetrics.size(); ++i) {
    const MetricGradient& m = g.metrics[i];
    EXPECT_TRUE(m.differentiable) << m.name << ": " << m.note;
    if (!m.differentiable) continue;
    double norm = 0.0;
    for (std::size_t k = 0; k < kWrt.size(); ++k)
      norm = std::max(norm, std::abs(m.gradient[k] * g.parameter_values[k]));
    for (std::size_t k = 0; k < kWrt.size(); ++k)
      worst = std::max(worst, std::abs(m.gradient[k] - fd[i][k]) *
                                  std::abs(g.parameter_values[k]) / norm);
  }
  return worst;
}

// At rtol 1e-8, on: within ~2e-4 of FD (h = 1e-5). Off: the ramp-time sensitivities after the
// breakpoint jump are a few per cent off (measured 2.5 % of the norm for event.contact.time_s
// d/d time_s[1]), the physical ones still ~1e-5.
TEST(SensitivityErrorControl, OffIsLooserButStillAgreesWithFiniteDifferences) {
  const double on = WorstFdError(BenchF(true));
  const double off = WorstFdError(BenchF(false));
  EXPECT_LT(on, 2e-3);
  EXPECT_LT(off, 0.1) << "on " << on;
}

}  // namespace
}  // namespace wedgeshift
