// Monitor roots (issue 20 §4, MODEL.md §4: "peaks located exactly, a root of the derivative"):
// a root function that is a signal's time derivative marks the signal's extremum; it switches
// nothing, so the integrator stops there without a restart, counts no event and reports the
// row (OdeSystem::OnMonitorRoot; with sensitivities an EventRowSide::kMonitor row whose time
// moves as dτ/dp). Closed form: x'' = −ω² x, x(0) = A, ẋ(0) = 0, so x = A cos ωt, whose
// extrema are at τ_k = kπ/ω with x(τ_k) = (−1)^k A: dτ_k/dω = −kπ/ω², dτ_k/dA = 0, and the
// value at the moving extremum has dx/dA = (−1)^k, dx/dω = 0 (ẋ = 0 there).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/parameter_seed.h"
#include "core/sim/autodiff_system.h"
#include "core/sim/cvode_integrator.h"
#include "core/sim/sensitivity_integrator.h"
#include "core/sim/sensitivity_system.h"
#include "tests/core/test_support/tight_solver.h"

namespace wedgeshift {
namespace {

struct OscParams {
  double omega = 7.0, A = 0.3;
};

class Oscillator : public AutoDiffOdeSystem<Oscillator, SensitivitySystem> {
 public:
  Oscillator(const OscParams& p, bool monitor) : p_(p), monitor_(monitor) {}
  int size() const override { return 2; }
  template <typename T>
  void Eval(double, const T* x, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = -(Par<T>(p_.omega) * Par<T>(p_.omega)) * x[0];
  }
  void StateScales(double* s) const override { s[0] = s[1] = 1.0; }
  int num_roots() const override { return monitor_ ? 1 : 0; }
  int first_monitor_root() const override { return 0; }
  void Roots(double, const double* x, double* g) override { g[0] = x[1]; }  // ẋ: x's extrema
  bool OnRoots(double, double*, const int*) override {
    ++switches;
    return false;
  }
  void OnMonitorRoot(double t, const double* x) override {
    monitor_t.push_back(t);
    monitor_x.push_back(x[0]);
  }
  void RhsAD(double t, const SensAD* x, SensAD* xdot) override { Eval<SensAD>(t, x, xdot); }
  void RootsAD(double, const SensAD* x, SensAD* g) override { g[0] = x[1]; }
  void OnRootsAD(double, SensAD*, const int*) override { ++switches; }
  std::vector<SensAD> BreakpointsAD() const override { return {}; }
  std::vector<SensAD> InitialStateAD() const override {
    return {Par<SensAD>(p_.A), 0.0 * Par<SensAD>(p_.A)};
  }

  int switches = 0;
  std::vector<double> monitor_t, monitor_x;

 private:
  const OscParams& p_;
  bool monitor_;
};

using test_support::Tight;

constexpr double kEnd = 2.0;  // 4 extrema at ω = 7 (π/7 = 0.449 s apart)

TEST(MonitorRoot, StopsAtEveryExtremumWithoutARestartOrAnEvent) {
  OscParams p;
  Oscillator with(p, true), without(p, false);
  std::vector<double> x1{p.A, 0.0}, x2{p.A, 0.0};
  // A coarse output grid (0.37 s): the extrema fall between its samples.
  const SolverStats s1 = Integrate(with, 0.0, kEnd, x1, Tight(), 0.37, {}, nullptr);
  const SolverStats s2 = Integrate(without, 0.0, kEnd, x2, Tight(), 0.37, {}, nullptr);
  ASSERT_EQ(with.monitor_t.size(), 4u);
  for (std::size_t k = 0; k < with.monitor_t.size(); ++k) {
    const double tau = (k + 1) * M_PI / p.omega;
    EXPECT_NEAR(with.monitor_t[k], tau, 1e-9) << "extremum " << k + 1;
    EXPECT_NEAR(with.monitor_x[k], (k % 2 == 0 ? -1.0 : 1.0) * p.A, 1e-8) << "extremum " << k + 1;
  }
  EXPECT_EQ(with.switches, 0);
  EXPECT_EQ(s1.events, 0);
  EXPECT_EQ(s1.restarts, 0);
  EXPECT_EQ(s1.continued, 0);
  // CVODE's steps are not changed by stopping on the monitors: the same steps, the same end.
  EXPECT_EQ(s1.steps, s2.steps);
  EXPECT_EQ(x1[0], x2[0]);
  EXPECT_EQ(x1[1], x2[1]);
}

TEST(MonitorRoot, ItsRowMovesWithTheExtremumTime) {
  OscParams p;
  Oscillator model(p, true);
  std::vector<double> x{p.A, 0.0}, S;
  const std::vector<const double*> params{&p.omega, &p.A};
  std::vector<double> times;
  std::vector<std::vector<double>> dtaus, Ds;
  IntegrateSensitivities(model, params, {p.omega, p.A}, 0.0, kEnd, x, S, Tight(), 0.37, nullptr,
                         nullptr, nullptr,
                         [&](double t, const double*, const double* D,
                             const std::vector<double>& dtau, EventRowSide side) {
                           ASSERT_EQ(side, EventRowSide::kMonitor);
                           times.push_back(t);
                           dtaus.push_back(dtau);
                           Ds.emplace_back(D, D + 4);  // n = 2 states × 2 parameters
                         });
  ASSERT_EQ(times.size(), 4u);
  EXPECT_EQ(model.switches, 0);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double j = static_cast<double>(k + 1);
    EXPECT_NEAR(times[k], j * M_PI / p.omega, 1e-9);
    EXPECT_NEAR(dtaus[k][0], -j * M_PI / (p.omega * p.omega), 1e-7) << "dτ/dω, extremum " << j;
    EXPECT_NEAR(dtaus[k][1], 0.0, 1e-9) << "dτ/dA, extremum " << j;
    // D[k_param * n + i]: x's total derivative at the moving extremum.
    EXPECT_NEAR(Ds[k][0 * 2 + 0], 0.0, 1e-7) << "dx(τ)/dω, extremum " << j;
    EXPECT_NEAR(Ds[k][1 * 2 + 0], k % 2 == 0 ? -1.0 : 1.0, 1e-8) << "dx(τ)/dA, extremum " << j;
  }
}

}  // namespace
}  // namespace wedgeshift
