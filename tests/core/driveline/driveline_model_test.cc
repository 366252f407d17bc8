// The generic driveline (issue 25): analytic lock and break-away times, the energy balance,
// the null-space DOF of stuck sets (an over-constrained one included) with its least-norm
// reactions, and the errors a user can meet.
#include "core/common/eigen.h"
#include "core/driveline/driveline_model.h"

#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/sim/simulate.h"
#include "tests/core/test_support/expect_input_error.h"
#include "tests/core/test_support/driveline_scenario.h"

namespace wedgeshift {
namespace {

using test_support::ExpectInputError;

DrivelineClutch Clutch(const std::string& name, const std::string& a, const std::string& b,
                       double fn, double mu = 0.5, double peak = 1.0) {
  DrivelineClutch c;
  c.name = name;
  c.a = a;
  c.b = b;
  c.fn = ForceSignal::Constant(fn);
  c.friction.law = "coulomb";
  c.friction.mu = mu;
  c.friction.peak = peak;
  return c;
}

Scenario DrivelineScenario(const DrivelineConfig& d, double t_end) {
  return test_support::DrivelineScenario(d, t_end, 1000.0, 1e-9, 1e-11);
}

double At(const SimResult& r, const std::string& col, double t) {
  for (const auto& row : r.trajectory.rows)
    if (std::abs(row[0] - t) < 1e-9) return row[r.trajectory.Column(col)];
  ADD_FAILURE() << "no row at " << t;
  return NAN;
}

// Two inertias, J1 = 1 at 10 rad/s driven by 3 N·m, J2 = 2 at rest, a clutch of 10 N·m
// (μ 0.5, F_n 20 N): slip' = (3 − 10)/1 − 10/2 = −12 rad/s², lock at 10/12 s; then both at
// 1 rad/s² with the clutch carrying J2 · 1 = 2 N·m, inside its 11 N·m static capacity.
TEST(DrivelineModel, TwoInertiasLockAtTheAnalyticTime) {
  DrivelineConfig d;
  d.members = {{"J1", 1.0, 10.0, 0.0}, {"J2", 2.0, 0.0, 0.0}};
  d.clutches = {Clutch("c", "J1", "J2", 20.0, 0.5, 1.1)};
  d.torques = {{"J1", TorqueSignal::Constant(3.0)}};
  const SimulateOutcome out = Simulate(DrivelineScenario(d, 1.5));
  ASSERT_TRUE(out.ok()) << out.error;
  ASSERT_EQ(out.result.events.size(), 1u);
  const double t_lock = 10.0 / 12.0;
  EXPECT_EQ(out.result.events[0].what, "lock");
  EXPECT_NEAR(out.result.events[0].time_s, t_lock, 1e-9);
  EXPECT_NEAR(out.result.events[0].value, 2.0, 1e-7);  // the reaction after the lock
  const double w_lock = 10.0 - 7.0 * t_lock;
  EXPECT_NEAR(At(out.result, "J1_w_rad_s", 0.5), 10.0 - 7.0 * 0.5, 1e-7);
  EXPECT_NEAR(At(out.result, "J2_w_rad_s", 0.5), 5.0 * 0.5, 1e-7);
  EXPECT_NEAR(At(out.result, "J1_w_rad_s", 1.5), w_lock + (1.5 - t_lock), 1e-7);
  EXPECT_NEAR(At(out.result, "J2_w_rad_s", 1.5), w_lock + (1.5 - t_lock), 1e-7);
  EXPECT_NEAR(At(out.result, "c_torque_Nm", 1.2), 2.0, 1e-7);
  EXPECT_EQ(At(out.result, "c_mode", 1.2), DrivelineModel::kStuck);
  // Friction work: ∫ T slip dt = 10 · (10 · t_lock / 2).
  EXPECT_NEAR(out.result.MetricValue("clutch.c.friction_work_J"), 10.0 * 10.0 * t_lock / 2, 1e-6);
}

// A brake holding J = 1 with capacity 1.0 · 0.5 · 20 = 10 N·m under τ = 20 t: break-away at
// 0.5 s, then ω' = 20 t − 10 (kinetic μ(0) F_n), ω(1) = 10 (1 − 0.25) − 10 (1 − 0.5) = 2.5.
TEST(DrivelineModel, BrakeBreaksAwayAtTheAnalyticTime) {
  DrivelineConfig d;
  d.members = {{"J", 1.0, 0.0, 0.0}};
  d.clutches = {Clutch("brake", "J", "ground", 20.0)};
  TorqueSignal ramp;
  ramp.table = Profile{{0.0, 2.0}, {0.0, 40.0}};
  d.torques = {{"J", ramp}};
  const SimulateOutcome out = Simulate(DrivelineScenario(d, 1.0));
  ASSERT_TRUE(out.ok()) << out.error;
  ASSERT_EQ(out.result.events.size(), 1u);
  EXPECT_EQ(out.result.events[0].what, "break-away forward");
  EXPECT_NEAR(out.result.events[0].time_s, 0.5, 1e-9);
  EXPECT_NEAR(At(out.result, "J_w_rad_s", 0.4), 0.0, 1e-12);
  EXPECT_NEAR(At(out.result, "brake_torque_Nm", 0.4), 8.0, 1e-9);  // the reaction = τ
  EXPECT_NEAR(At(out.result, "J_w_rad_s", 1.0), 2.5, 1e-7);
}

// Energy: a shaft (spring–damper) to ground, a slipping and locking clutch, a sine torque:
// work of the external torque = ΔKE + Δ(spring energy) + friction work + damping loss.
TEST(DrivelineModel, EnergyBalanceCloses) {
  DrivelineConfig d;
  d.members = {{"A", 0.5, 20.0, 0.0}, {"B", 1.5, 0.0, 0.0}, {"C", 0.8, 0.0, 0.0}};
  DrivelineShaft s;
  s.name = "shaft";
  s.a = "C";
  s.b = "ground";
  s.c = 200.0;
  s.d = 0.5;
  d.shafts = {s};
  d.clutches = {Clutch("c1", "A", "B", 30.0, 0.4, 1.2), Clutch("c2", "B", "C", 40.0, 0.3, 1.1)};
  TorqueSignal sine;
  sine.kind = "sine";
  sine.amplitude = 8.0;
  sine.f = 3.0;
  sine.offset = 2.0;
  d.torques = {{"A", sine}};
  const SimulateOutcome out = Simulate(DrivelineScenario(d, 2.0));
  ASSERT_TRUE(out.ok()) << out.error;
  EXPECT_GE(out.result.events.size(), 2u);
  // Every term from the trajectory, independent of the model's own balance: KE from the
  // speeds; the spring energy from the twist, integrated from the sampled C speed.
  const SimResult& r = out.result;
  const double work = r.MetricValue("driveline.external_work_J");
  const double fr = r.MetricValue("driveline.friction_work_J");
  const double damp = r.MetricValue("driveline.damping_loss_J");
  const double dke = r.MetricValue("driveline.kinetic_energy_change_J");
  const double dpe = r.MetricValue("driveline.spring_energy_change_J");
  EXPECT_GT(fr, 1.0);
  EXPECT_GT(damp, 0.0);
  EXPECT_NEAR(work, dke + dpe + fr + damp, 1e-6 * std::abs(work) + 1e-8);
  EXPECT_NEAR(r.MetricValue("driveline.lock_loss_J"), 0.0, 1e-9);
  const auto& last = r.trajectory.rows.back();
  const double ke = 0.5 * (0.5 * last[r.trajectory.Column("A_w_rad_s")] * last[r.trajectory.Column("A_w_rad_s")] +
                           1.5 * last[r.trajectory.Column("B_w_rad_s")] * last[r.trajectory.Column("B_w_rad_s")] +
                           0.8 * last[r.trajectory.Column("C_w_rad_s")] * last[r.trajectory.Column("C_w_rad_s")]);
  EXPECT_NEAR(dke, ke - 0.5 * 0.5 * 400.0, 1e-9);
  // Friction work is never negative (T has the slip's sign), per clutch.
  EXPECT_GE(r.MetricValue("clutch.c1.friction_work_J"), 0.0);
  EXPECT_GE(r.MetricValue("clutch.c2.friction_work_J"), 0.0);
}

DrivelineConfig Chain4() {
  DrivelineConfig d;
  for (const char* n : {"A", "B", "C", "D"}) d.members.push_back({n, 1.0, 0.0, 0.0});
  d.clutches = {Clutch("ab", "A", "B", 1.0), Clutch("bc", "B", "C", 1.0),
                Clutch("cd", "C", "D", 1.0), Clutch("da", "D", "A", 1.0),
                Clutch("brake", "A", "ground", 1.0)};
  return d;
}

TEST(DrivelineKinematics, DofOfStuckSets) {
  const DrivelineConfig d = Chain4();
  d.Validate("d");
  auto dof = [&](std::vector<bool> stuck) { return DrivelineKinematics::Build(d, stuck).dof(); };
  EXPECT_EQ(dof({false, false, false, false, false}), 4);
  EXPECT_EQ(dof({true, false, false, false, false}), 3);
  EXPECT_EQ(dof({true, true, true, false, false}), 1);
  EXPECT_EQ(dof({true, true, true, false, true}), 0);
  // The loop: four clutches around A–B–C–D–A, one row redundant.
  const DrivelineKinematics loop = DrivelineKinematics::Build(d, {true, true, true, true, false});
  EXPECT_EQ(loop.dof(), 1);
  EXPECT_EQ(loop.num_rows(), 4);
  EXPECT_EQ(loop.redundant_rows(), 1);
}

// A planetary set (the gearbox's PlanetarySet) and a fixed gear: DOF 2 free; a brake on the
// ring leaves 1 with ω_S = (1+K) ω_C; the gear ties a fourth member at ratio −2.
TEST(DrivelineKinematics, PlanetaryAndGearRows) {
  DrivelineConfig d;
  for (const char* n : {"S", "R", "C", "X"}) d.members.push_back({n, 0.1, 0.0, 0.0});
  d.planetary_sets = {{"P", 2.5, "S", "R", "C"}};
  d.gears = {{"g", "X", "C", -2.0}};
  d.clutches = {Clutch("ring_brake", "R", "ground", 1.0)};
  d.Validate("d");
  EXPECT_EQ(DrivelineKinematics::Build(d, {false}).dof(), 2);
  const DrivelineKinematics k = DrivelineKinematics::Build(d, {true});
  ASSERT_EQ(k.dof(), 1);
  const Eigen::VectorXd g = k.speed_map().col(0) / k.speed_map()(2, 0);  // ω_C = 1
  EXPECT_NEAR(g(0), 3.5, 1e-12);
  EXPECT_NEAR(g(1), 0.0, 1e-12);
  EXPECT_NEAR(g(3), -2.0, 1e-12);
  // Torque on S, ring held: the ring brake carries what the set puts on R.
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(4);
  tau(0) = 1.0;
  const Eigen::VectorXd T = k.reaction_map() * tau;
  ASSERT_EQ(T.size(), 1);
  const Eigen::VectorXd a = k.acceleration_map() * tau;
  // The set's multiplier from S's balance: λ_p = J_S a_S − τ_S; on R it puts K λ_p, which
  // the brake (−T on R) must cancel with R at rest.
  EXPECT_NEAR(a(1), 0.0, 1e-12);
  const double lambda_p = 0.1 * a(0) - 1.0;
  EXPECT_NEAR(T(0), 2.5 * lambda_p, 1e-10);
  EXPECT_LT(T(0), 0.0);
}

// Over-constrained: a torque on A with the A–B–C–D–A loop stuck. The reactions balance the
// system, and of all that do, they are the least-norm (their sum around the loop, the
// direction that leaves every member's torque unchanged, is 0).
TEST(DrivelineKinematics, OverConstrainedLoopGetsLeastNormReactions) {
  const DrivelineConfig d = Chain4();
  const DrivelineKinematics k = DrivelineKinematics::Build(d, {true, true, true, true, false});
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(4);
  tau(0) = 4.0;
  const Eigen::VectorXd T = k.reaction_map() * tau;
  const Eigen::VectorXd a = k.acceleration_map() * tau;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a(i), 1.0, 1e-12);
  // Member balance: J a = τ − T on side a + T on side b.
  Eigen::VectorXd net = tau;
  const int ai[4] = {0, 1, 2, 3}, bi[4] = {1, 2, 3, 0};
  for (int c = 0; c < 4; ++c) {
    net(ai[c]) -= T(c);
    net(bi[c]) += T(c);
  }
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(net(i), a(i), 1e-12);
  EXPECT_NEAR(T.sum(), 0.0, 1e-12);
  // By hand: ab carries 3 + x, bc 2 + x, cd 1 + x, da x; least norm at x = −1.5.
  EXPECT_NEAR(T(0), 1.5, 1e-12);
  EXPECT_NEAR(T(1), 0.5, 1e-12);
  EXPECT_NEAR(T(2), -0.5, 1e-12);
  EXPECT_NEAR(T(3), -1.5, 1e-12);
}

// The loop in a run: all four clutches lock at the same instant (all start at zero slip),
// and the model carries on with DOF 1 and the least-norm reactions.
TEST(DrivelineModel, OverConstrainedStuckSetRuns) {
  DrivelineConfig d = Chain4();
  d.clutches.pop_back();  // no brake
  for (DrivelineClutch& c : d.clutches) c.fn = ForceSignal::Constant(100.0);
  d.torques = {{"A", TorqueSignal::Constant(4.0)}};
  DrivelineModel m(d);
  std::vector<double> x = m.InitialState();
  for (int k = 0; k < 4; ++k) EXPECT_EQ(m.modes()[k], DrivelineModel::kStuck);
  EXPECT_EQ(m.dof(), 1);
  const std::vector<double> T = m.ClutchTorques(0.0, x.data());
  EXPECT_NEAR(T[0], 1.5, 1e-12);
  EXPECT_NEAR(T[3], -1.5, 1e-12);
  const SimulateOutcome out = Simulate(DrivelineScenario(d, 0.5));
  ASSERT_TRUE(out.ok()) << out.error;
  EXPECT_TRUE(out.result.events.empty());
  EXPECT_NEAR(At(out.result, "D_w_rad_s", 0.5), 0.5, 1e-9);
}

// Several switches at one instant: two clutches of a chain engage at zero slip at t = 0;
// the outer one is over-loaded and breaks away first, the inner one then holds.
TEST(DrivelineModel, SimultaneousResolutionReleasesTheWorstFirst) {
  DrivelineConfig d;
  d.members = {{"A", 1.0, 0.0, 0.0}, {"B", 1.0, 0.0, 0.0}, {"C", 1.0, 0.0, 0.0}};
  // τ = 6 on A. All stuck: a = 2, T_ab = 4, T_bc = 2. Capacities: ab 3 (fails), bc 5.
  // ab slipping at 0.5 · 6 = 3: B, C stuck together get 3/2 each, T_bc = 1.5 ≤ 5: holds.
  d.clutches = {Clutch("ab", "A", "B", 6.0), Clutch("bc", "B", "C", 10.0)};
  d.torques = {{"A", TorqueSignal::Constant(6.0)}};
  DrivelineModel m(d);
  std::vector<double> x = m.InitialState();
  EXPECT_EQ(m.modes()[0], DrivelineModel::kForward);
  EXPECT_EQ(m.modes()[1], DrivelineModel::kStuck);
  const std::vector<double> T = m.ClutchTorques(0.0, x.data());
  EXPECT_NEAR(T[0], 3.0, 1e-12);
  EXPECT_NEAR(T[1], 1.5, 1e-12);
}

// Two identical two-inertia systems side by side (the analytic case above twice): both slip
// roots fire at the same CVODE root, and both clutches lock at that one instant.
TEST(DrivelineModel, TwoLocksAtOneRoot) {
  DrivelineConfig d;
  d.members = {{"A", 1.0, 10.0, 0.0}, {"B", 2.0, 0.0, 0.0}, {"C", 1.0, 10.0, 0.0},
               {"D", 2.0, 0.0, 0.0}};
  d.clutches = {Clutch("ab", "A", "B", 20.0, 0.5, 1.1), Clutch("cd", "C", "D", 20.0, 0.5, 1.1)};
  d.torques = {{"A", TorqueSignal::Constant(3.0)}, {"C", TorqueSignal::Constant(3.0)}};
  const SimulateOutcome out = Simulate(DrivelineScenario(d, 1.0));
  ASSERT_TRUE(out.ok()) << out.error;
  ASSERT_EQ(out.result.events.size(), 2u);
  EXPECT_EQ(out.result.events[0].what, "lock");
  EXPECT_EQ(out.result.events[1].what, "lock");
  EXPECT_EQ(out.result.events[0].time_s, out.result.events[1].time_s);
  EXPECT_NEAR(out.result.events[0].time_s, 10.0 / 12.0, 1e-9);
  EXPECT_EQ(out.result.stats.events, 1);  // one root return for both
  EXPECT_EQ(At(out.result, "ab_mode", 0.9), DrivelineModel::kStuck);
  EXPECT_EQ(At(out.result, "cd_mode", 0.9), DrivelineModel::kStuck);
}

TEST(DrivelineSpec, ErrorsNameTheKey) {
  DrivelineConfig d;
  d.members = {{"J1", 1.0, 0.0, 0.0}, {"J2", 1.0, 0.0, 0.0}};
  d.clutches = {Clutch("c", "J1", "J9", 1.0)};
  ExpectInputError([&] { d.Validate("f.yaml: driveline"); },
                   {"f.yaml: driveline.clutches[0].b", "unknown member 'J9'", "J1, J2, ground"});
  d.clutches.clear();
  d.gears = {{"g", "J1", "J2", 2.0}};
  d.members[0].w0 = 1.0;
  ExpectInputError([&] { d.Validate("f.yaml: driveline"); },
                   {"driveline.gears[0].ratio", "initial speeds", "residual"});
  d.gears.clear();
  d.members[1].J = 0.0;
  ExpectInputError([&] { d.Validate("f.yaml: driveline"); }, {"driveline.members", "no inertia"});
  d.members[1] = {"ground", 1.0, 0.0, 0.0};
  ExpectInputError([&] { d.Validate("f.yaml: driveline"); }, {"members[1].name", "'ground'"});
}

}  // namespace
}  // namespace wedgeshift
