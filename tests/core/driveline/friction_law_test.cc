// The driveline's friction laws (issue 25): the table law as MSL's Clutch reads mu_pos
// (linear segments, extrapolation from the last two points), the MODEL.md §3 hybrid law's
// torque-continuous break-away, and a planetary driveline run against its lever equations.
#include <cmath>

#include <gtest/gtest.h>

#include "core/driveline/driveline_model.h"
#include "core/sim/simulate.h"
#include "tests/core/test_support/rk4.h"
#include "tests/core/test_support/driveline_scenario.h"

namespace wedgeshift {
namespace {

TEST(FrictionLaw, TableIsLinearAndExtrapolatesFromTheLastTwoPoints) {
  FrictionLawSpec f;
  f.law = "table";
  f.table_w = {0.0, 1.0, 2.0};
  f.table_mu = {0.5, 0.4, 0.35};
  f.peak = 1.2;
  f.Validate("f");
  EXPECT_DOUBLE_EQ(f.Mu(0.5), 0.45);
  EXPECT_DOUBLE_EQ(f.Mu(1.5), 0.375);
  EXPECT_NEAR(f.Mu(3.0), 0.30, 1e-15);  // beyond the table: the last segment's line
  EXPECT_DOUBLE_EQ(f.Mu0(), 0.5);
  EXPECT_DOUBLE_EQ(f.StaticMu(), 0.6);
}

TEST(FrictionLaw, HybridIsMuSAtZeroAndTendsToMuK) {
  FrictionLawSpec f;
  f.law = "hybrid";
  f.mu_s = 0.14;
  f.mu_k = 0.12;
  f.varsigma = 6.0;
  EXPECT_DOUBLE_EQ(f.Mu0(), 0.14);
  EXPECT_DOUBLE_EQ(f.StaticMu(), 0.14);
  EXPECT_NEAR(f.Mu(1.0), 0.12 * (1.0 + (0.14 / 0.12 - 1.0) * std::exp(-6.0)), 1e-15);
  EXPECT_NEAR(f.Mu(100.0), 0.12, 1e-12);
}

// A brake (hybrid law: μ_s 0.5, μ_k 0.3, ς 2 s/rad, F_n 20 N) holding J = 1 under τ = 20 t:
// break-away at μ_s F_n = 10 N·m, t = 0.5 s, with no torque step (μ(0) = μ_s); then
// ω' = 20 t − 20 μ(ω), integrated here by RK4.
TEST(FrictionLaw, HybridBreakAwayIsTorqueContinuous) {
  DrivelineConfig d;
  d.members = {{"J", 1.0, 0.0, 0.0}};
  DrivelineClutch c;
  c.name = "brake";
  c.a = "J";
  c.b = "ground";
  c.fn = ForceSignal::Constant(20.0);
  c.friction.law = "hybrid";
  c.friction.mu_s = 0.5;
  c.friction.mu_k = 0.3;
  c.friction.varsigma = 2.0;
  d.clutches = {c};
  TorqueSignal ramp;
  ramp.table = Profile{{0.0, 2.0}, {0.0, 40.0}};
  d.torques = {{"J", ramp}};
  const SimulateOutcome out =
      Simulate(test_support::DrivelineScenario(d, 1.0, 1000.0, 1e-10, 1e-12, "hybrid"));
  ASSERT_TRUE(out.ok()) << out.error;
  ASSERT_EQ(out.result.events.size(), 1u);
  EXPECT_NEAR(out.result.events[0].time_s, 0.5, 1e-9);
  EXPECT_NEAR(out.result.events[0].value, 10.0, 1e-6);  // the slip torque just after = cap
  const Trajectory& tr = out.result.trajectory;
  const int cw = tr.Column("J_w_rad_s"), ct = tr.Column("brake_torque_Nm");
  double before = 0.0, after = 0.0;
  for (const auto& r : tr.rows) {
    if (std::abs(r[0] - 0.499) < 1e-9) before = r[ct];
    if (std::abs(r[0] - 0.501) < 1e-9) after = r[ct];
  }
  EXPECT_NEAR(before, 9.98, 1e-6);
  EXPECT_NEAR(after, 10.0, 0.03);  // continuous: μ(ω) ≈ μ_s just after, no drop to μ_k
  // Reference: RK4 from the break-away.
  auto mu = [](double w) { return 0.3 * (1.0 + (0.5 / 0.3 - 1.0) * std::exp(-2.0 * w)); };
  double y[2] = {0.5, 0.0};  // t, ω
  const double h = 1e-5;
  for (int i = 0; i < 50000; ++i) {
    double out2[2];
    test_support::Rk4Step<2>(
        [&](const double* s, double* ds) {
          ds[0] = 1.0;
          ds[1] = 20.0 * s[0] - 20.0 * mu(s[1]);
        },
        y, h, out2);
    y[0] = out2[0];
    y[1] = out2[1];
  }
  EXPECT_NEAR(tr.rows.back()[cw], y[1], 1e-6);
}

// A planetary set, torque 10 N·m on the sun, the ring held by a brake, J_S = 0.01,
// J_R = 0.02, J_C = 0.5: ω_S = (1+K) ω_C, so the carrier accelerates at
// (1+K) τ / (J_S (1+K)² + J_C), and the brake carries the ring's K-share of the sun's net torque.
TEST(DrivelinePlanetary, RingBrakedSetFollowsTheLever) {
  const double K = 2.5, tau = 10.0, JS = 0.01, JR = 0.02, JC = 0.5;
  DrivelineConfig d;
  d.members = {{"S", JS, 0.0, 0.0}, {"R", JR, 0.0, 0.0}, {"C", JC, 0.0, 0.0}};
  d.planetary_sets = {{"P", K, "S", "R", "C"}};
  DrivelineClutch b;
  b.name = "ring_brake";
  b.a = "R";
  b.b = "ground";
  b.fn = ForceSignal::Constant(1000.0);
  b.friction.mu = 0.5;
  d.clutches = {b};
  d.torques = {{"S", TorqueSignal::Constant(tau)}};
  Scenario sc;
  sc.name = "planetary";
  sc.kind = "driveline";
  sc.t_end = 1.0;
  sc.driveline = d;
  const SimulateOutcome out = Simulate(sc);
  ASSERT_TRUE(out.ok()) << out.error;
  const double aC = (1 + K) * tau / (JS * (1 + K) * (1 + K) + JC);
  const auto& last = out.result.trajectory.rows.back();
  const Trajectory& tr = out.result.trajectory;
  EXPECT_NEAR(last[tr.Column("C_w_rad_s")], aC * 1.0, 1e-6);
  EXPECT_NEAR(last[tr.Column("S_w_rad_s")], (1 + K) * aC * 1.0, 1e-6);
  EXPECT_NEAR(last[tr.Column("R_w_rad_s")], 0.0, 1e-9);
  // Sun: J_S a_S = τ + λ; ring: 0 = K λ − T_brake.
  const double lambda = JS * (1 + K) * aC - tau;
  EXPECT_NEAR(last[tr.Column("ring_brake_torque_Nm")], K * lambda, 1e-6);
  EXPECT_EQ(last[tr.Column("ring_brake_mode")], DrivelineModel::kStuck);
}

}  // namespace
}  // namespace wedgeshift
