// A driveline with more members than the AutoDiff derivative vector holds (issue 25: the
// 20-member cap lifted; the Jacobian is taken in chunks of kMaxStates columns,
// core/sim/autodiff_system.h): the chunked Jacobian against central differences, and a
// 30-member chain run against its conservation laws.
#include "core/driveline/driveline_model.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include "tests/core/test_support/driveline_scenario.h"

#include "core/common/autodiff.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

constexpr double kPi = 3.14159265358979323846;

// n members in a chain of spring–dampers, a sine torque on the first, a slipping clutch
// between the last two (so a mode and friction enter), nothing to ground.
DrivelineConfig Chain(int n) {
  DrivelineConfig d;
  for (int i = 0; i < n; ++i)
    d.members.push_back({"m" + std::to_string(i), 0.1 + 0.01 * i, 5.0 + 0.1 * i, 0.001 * i});
  for (int i = 0; i + 2 < n; ++i) {
    DrivelineShaft s;
    s.name = "s" + std::to_string(i);
    s.a = "m" + std::to_string(i);
    s.b = "m" + std::to_string(i + 1);
    s.c = 500.0 + 10.0 * i;
    s.d = 0.2;
    d.shafts.push_back(s);
  }
  DrivelineClutch c;
  c.name = "c";
  c.a = "m" + std::to_string(n - 2);
  c.b = "m" + std::to_string(n - 1);
  c.fn = ForceSignal::Constant(2.0);
  d.clutches = {c};
  TorqueSignal sine;
  sine.kind = "sine";
  sine.amplitude = 3.0;
  sine.f = 2.0;
  d.torques = {{"m0", sine}};
  return d;
}

TEST(LargeDriveline, ChunkedJacobianMatchesFiniteDifferences) {
  const DrivelineConfig d = Chain(30);
  DrivelineModel model(d);
  std::vector<double> x = model.InitialState();
  const int m = model.size() - model.num_quadratures();
  ASSERT_GT(m, kMaxStates);  // the chunked path
  ASSERT_EQ(model.modes()[0], DrivelineModel::kBackward);  // slipping: the friction is in f
  std::vector<double> J(m * m), fp(model.size()), fm(model.size());
  model.Jacobian(0.1, x.data(), J.data());
  double worst = 0.0, norm = 0.0;
  for (int j = 0; j < m; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    model.Rhs(0.1, xp.data(), fp.data());
    model.Rhs(0.1, xm.data(), fm.data());
    for (int i = 0; i < m; ++i) {
      const double fd = (fp[i] - fm[i]) / (2.0 * h);
      worst = std::max(worst, std::abs(J[j * m + i] - fd));
      norm = std::max(norm, std::abs(fd));
    }
  }
  EXPECT_GT(norm, 1000.0);
  EXPECT_LT(worst, 1e-6 * norm);
}

// Nothing holds the chain to ground: Σ J_i ω_i(t) = Σ J_i ω_i(0) + ∫τ dt, with
// ∫₀ᵗ 3 sin(4π s) ds = 3 (1 − cos 4πt) / (4π); and the energy balance closes.
TEST(LargeDriveline, ThirtyMembersKeepMomentumAndEnergy) {
  const int n = 30;
  const Scenario sc = test_support::DrivelineScenario(Chain(n), 0.3, 100.0, 1e-9, 1e-11, "chain");
  const SimulateOutcome out = Simulate(sc);
  ASSERT_TRUE(out.ok()) << out.error;
  const SimResult& r = out.result;
  double p0 = 0.0, p1 = 0.0;
  const auto& last = r.trajectory.rows.back();
  for (int i = 0; i < n; ++i) {
    const DrivelineMember& mem = sc.driveline.members[i];
    p0 += mem.J * mem.w0;
    p1 += mem.J * last[r.trajectory.Column(mem.name + "_w_rad_s")];
  }
  const double t = last[0];
  EXPECT_NEAR(t, 0.3, 1e-12);
  EXPECT_NEAR(p1, p0 + 3.0 * (1.0 - std::cos(4.0 * kPi * t)) / (4.0 * kPi), 1e-7 * p0);
  const double work = std::abs(r.MetricValue("driveline.friction_work_J")) +
                      std::abs(r.MetricValue("driveline.kinetic_energy_change_J"));
  EXPECT_GT(r.MetricValue("clutch.c.friction_work_J"), 0.0);
  EXPECT_NEAR(r.MetricValue("driveline.energy_balance_residual_J"), 0.0, 1e-6 * work);
}

}  // namespace
}  // namespace wedgeshift
