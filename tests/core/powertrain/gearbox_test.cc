#include "core/common/eigen.h"
#include "core/powertrain/gearbox.h"

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "tests/core/test_support/expect_input_error.h"
#include "tests/core/test_support/six_t40.h"

namespace wedgeshift {
namespace {

using test_support::SixT40;

// A chain of inertias: A -(AB)- B -(BC)- C -(brake CB)- case; input A, output C.
GearboxSpec Chain() {
  GearboxSpec g;
  g.members = {{"A", 0.1}, {"B", 0.2}, {"C", 0.3}};
  g.clutches = {{"AB", "A", "B"}, {"BC", "B", "C"}, {"CB", "C", "case"}};
  g.gears = {{"direct", {"AB", "BC"}}};
  g.input = "A";
  g.output = "C";
  return g;
}

using test_support::ExpectInputError;

// ω = G q must satisfy every planetary and link equation, independently of the implementation.
void ExpectConstraintsHold(const GearboxSpec& spec, const GearboxKinematics& k,
                           const Eigen::VectorXd& q) {
  const Eigen::VectorXd w = k.member_speed_map() * q;
  auto W = [&](const std::string& m) { return w(MemberIndex(spec, m)); };
  for (const PlanetarySet& s : spec.sets)
    EXPECT_NEAR(W(s.sun) + s.K * W(s.ring) - (1.0 + s.K) * W(s.carrier), 0.0, 1e-12) << s.name;
  for (const FixedLink& l : spec.fixed_links) EXPECT_NEAR(W(l.a), W(l.b), 1e-12);
  for (const std::string& c : k.locked()) {
    const ClutchSpec& cs = spec.clutches[ClutchIndex(spec, c)];
    EXPECT_NEAR(W(cs.a), cs.is_brake() ? 0.0 : W(cs.b), 1e-12) << c;
  }
}

TEST(Gearbox, SixT40Validates) { EXPECT_NO_THROW(SixT40().Validate("gearbox")); }

TEST(Gearbox, SixT40Ratios) {
  const GearboxSpec g = SixT40();
  const std::vector<GearAnalysis> a = AnalyzeAllGears(g);
  const std::vector<double> expected = {4.584, 2.965, 1.912, 1.446, 1.000, 0.746, -2.937};
  ASSERT_EQ(a.size(), expected.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].gear, g.gears[i].name);
    EXPECT_NEAR(a[i].ratio, expected[i], 1e-3) << "gear " << a[i].gear;
  }
}

TEST(Gearbox, SixT40Cb26SlipSigns) {
  // MODEL.md §5: opposite signs, hence Slope A for 1→2 and Slope B for 5→6.
  const GearboxSpec g = SixT40();
  const int cb26 = ClutchIndex(g, "CB26");
  EXPECT_NEAR(AnalyzeGear(g, FindGear(g, "1")).slip_per_input_speed[cb26], -0.641, 1e-3);
  EXPECT_NEAR(AnalyzeGear(g, FindGear(g, "5")).slip_per_input_speed[cb26], 1.000, 1e-3);
}

TEST(Gearbox, SixT40KinematicsEveryGear) {
  const GearboxSpec g = SixT40();
  for (const GearSpec& gear : g.gears) {
    const GearboxKinematics k = GearboxKinematics::Build(g, gear.locked);
    ASSERT_EQ(k.dof(), 1) << gear.name;
    EXPECT_EQ(k.coordinate_members(), std::vector<std::string>{"S2"});
    EXPECT_DOUBLE_EQ(k.input_row()(0), 1.0);
    ExpectConstraintsHold(g, k, Eigen::VectorXd::Constant(1, 1.0));
    for (const std::string& c : gear.locked)
      EXPECT_EQ(k.clutch_slip_map()(ClutchIndex(g, c), 0), 0.0) << gear.name << " " << c;
  }
}

TEST(Gearbox, SixT40PowerAndTorqueBalance) {
  const GearboxSpec g = SixT40();
  for (const GearSpec& gear : g.gears) {
    const GearAnalysis a = AnalyzeGear(g, gear);
    ASSERT_EQ(a.locked_torque_per_input_torque.size(), gear.locked.size());
    // Power: T_in ω_in = T_out ω_out + Σ T_locked · slip_locked (slips are zero).
    double p_clutch = 0.0;
    for (std::size_t j = 0; j < gear.locked.size(); ++j)
      p_clutch += a.locked_torque_per_input_torque[j] *
                  a.slip_per_input_speed[ClutchIndex(g, gear.locked[j])];
    EXPECT_NEAR(1.0, a.output_torque_per_input_torque / a.ratio + p_clutch, 1e-9) << gear.name;
    EXPECT_NEAR(a.output_torque_per_input_torque, a.ratio, 1e-9) << gear.name;
    // Torque balance of the whole box: T_in − T_out + Σ brake reactions on their members = 0
    // (rotating clutches are internal). An independent check of the multipliers' signs.
    double brakes = 0.0;
    for (std::size_t j = 0; j < gear.locked.size(); ++j)
      if (g.clutches[ClutchIndex(g, gear.locked[j])].is_brake())
        brakes += a.locked_torque_per_input_torque[j];
    EXPECT_NEAR(1.0 - a.output_torque_per_input_torque + brakes, 0.0, 1e-9) << gear.name;
  }
}

TEST(Gearbox, LockedTorqueMatchesReleasedClutchEquilibrium) {
  // Release one locked clutch (DOF 2) and hold the box in equilibrium with that clutch's
  // torque as an external pair (+λ on a, −λ on b): the generalized forces must vanish, giving
  // the same λ and T_out as the multipliers of AnalyzeGear. Different code path, same answer.
  const GearboxSpec g = SixT40();
  for (const GearSpec& gear : g.gears) {
    const GearAnalysis a = AnalyzeGear(g, gear);
    for (std::size_t j = 0; j < gear.locked.size(); ++j) {
      const std::vector<std::string> kept = {gear.locked[1 - j]};
      const GearboxKinematics k = GearboxKinematics::Build(g, kept);
      ASSERT_EQ(k.dof(), 2);
      const int c = ClutchIndex(g, gear.locked[j]);
      // Gᵀ(e_in·1 − e_out·T_out) + λ Sᵀ_c = 0  →  [−G_outᵀ, S_cᵀ] [T_out; λ] = −G_inᵀ.
      Eigen::Matrix2d M;
      M.col(0) = -k.output_row().transpose();
      M.col(1) = k.clutch_slip_map().row(c).transpose();
      const Eigen::Vector2d x = M.partialPivLu().solve(-k.input_row().transpose());
      EXPECT_NEAR(x(0), a.output_torque_per_input_torque, 1e-9) << gear.name;
      EXPECT_NEAR(x(1), a.locked_torque_per_input_torque[j], 1e-9)
          << gear.name << " " << gear.locked[j];
    }
  }
}

TEST(Gearbox, SixT40ShiftStateCoordinates) {
  // 1→2 shift: C1234 stays locked; the paper's independent speeds are S2 and C1 (A.25).
  const GearboxSpec g = SixT40();
  const GearboxKinematics k = GearboxKinematics::Build(g, {"C1234"});
  EXPECT_EQ(k.dof(), 2);
  EXPECT_EQ(k.coordinate_members(), (std::vector<std::string>{"S2", "C1"}));
  EXPECT_EQ(k.input_row(), (Eigen::RowVector2d(1.0, 0.0)));
  EXPECT_EQ(k.output_row(), (Eigen::RowVector2d(0.0, 1.0)));
  // At the 1st-gear speeds (CB1R slip 0) CB26 slips at −0.641 ω_in; at 2nd-gear speeds, 0.
  const GearAnalysis g1 = AnalyzeGear(g, FindGear(g, "1"));
  const GearAnalysis g2 = AnalyzeGear(g, FindGear(g, "2"));
  const Eigen::Vector2d q1(1.0, 1.0 / g1.ratio), q2(1.0, 1.0 / g2.ratio);
  const int cb26 = ClutchIndex(g, "CB26"), cb1r = ClutchIndex(g, "CB1R");
  EXPECT_NEAR(k.clutch_slip_map().row(cb1r).dot(q1), 0.0, 1e-12);
  EXPECT_NEAR(k.clutch_slip_map().row(cb26).dot(q1), -0.641, 1e-3);
  EXPECT_NEAR(k.clutch_slip_map().row(cb26).dot(q2), 0.0, 1e-12);
  ExpectConstraintsHold(g, k, Eigen::Vector2d(0.7, -1.3));
}

TEST(Gearbox, VirtualWorkDof2) {
  // Σ generalized forces · q = Σ member torques · member speeds, for random q and torques.
  const GearboxSpec g = SixT40();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const char* kept : {"C1234", "C456", "CB26"}) {
    const GearboxKinematics k = GearboxKinematics::Build(g, {kept});
    ASSERT_EQ(k.dof(), 2);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::Vector2d q(u(rng), u(rng));
      const Eigen::VectorXd w = k.member_speed_map() * q;
      Eigen::VectorXd tau_members = Eigen::VectorXd::Zero(g.members.size());
      Eigen::VectorXd F = Eigen::VectorXd::Zero(2);
      for (std::size_t m = 0; m < g.members.size(); ++m) {
        const double tau = u(rng);
        tau_members(m) += tau;
        F += k.MemberTorqueForce(static_cast<int>(m), tau);
      }
      double dissipated = 0.0;
      for (std::size_t c = 0; c < g.clutches.size(); ++c) {
        const double T = u(rng);
        const ClutchSpec& cs = g.clutches[c];
        tau_members(MemberIndex(g, cs.a)) -= T;
        if (!cs.is_brake()) tau_members(MemberIndex(g, cs.b)) += T;
        F += k.ClutchTorqueForce(static_cast<int>(c), T);
        // Friction with the slip's sign dissipates.
        const double slip = k.clutch_slip_map().row(c).dot(q);
        const double Tf = 0.5 * slip;
        dissipated += -k.ClutchTorqueForce(static_cast<int>(c), Tf).dot(q);
      }
      EXPECT_NEAR(F.dot(q), tau_members.dot(w), 1e-12) << kept;
      EXPECT_GE(dissipated, 0.0);
    }
  }
}

TEST(Gearbox, ReducedInertiaIsKineticEnergy) {
  GearboxSpec g = SixT40();
  for (std::size_t m = 0; m < g.members.size(); ++m) g.members[m].J = 0.01 * (m + 1);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const std::vector<std::string>& locked :
       {std::vector<std::string>{"C1234"}, std::vector<std::string>{"C1234", "CB26"},
        std::vector<std::string>{"CB26", "C456"}}) {
    const GearboxKinematics k = GearboxKinematics::Build(g, locked);
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd q(k.dof());
      for (int i = 0; i < k.dof(); ++i) q(i) = u(rng);
      const Eigen::VectorXd w = k.member_speed_map() * q;
      double ke = 0.0;
      for (std::size_t m = 0; m < g.members.size(); ++m) ke += 0.5 * g.members[m].J * w(m) * w(m);
      EXPECT_NEAR(0.5 * q.dot(k.member_inertia() * q), ke, 1e-12);
    }
    const Eigen::MatrixXd M = k.member_inertia();
    EXPECT_NEAR((M - M.transpose()).norm(), 0.0, 1e-15);
  }
}

TEST(Gearbox, ChainDof2) {
  const GearboxSpec g = Chain();
  const GearboxKinematics k = GearboxKinematics::Build(g, {"AB"});
  ASSERT_EQ(k.dof(), 2);
  EXPECT_EQ(k.coordinate_members(), (std::vector<std::string>{"A", "C"}));
  Eigen::MatrixXd G(3, 2);
  G << 1, 0, 1, 0, 0, 1;
  EXPECT_EQ(k.member_speed_map(), G);
  Eigen::MatrixXd S(3, 2);
  S << 0, 0, 1, -1, 0, 1;  // AB locked; BC = ω_B − ω_C; brake CB = ω_C
  EXPECT_EQ(k.clutch_slip_map(), S);
  Eigen::Matrix2d M;
  M << 0.3, 0, 0, 0.3;  // J_A + J_B on q0, J_C on q1
  EXPECT_NEAR((k.member_inertia() - M).norm(), 0.0, 1e-15);
  // BC friction T acts −T on B (hence on q0) and +T on C (q1).
  EXPECT_EQ(k.ClutchTorqueForce(1, 2.0), (Eigen::Vector2d(-2.0, 2.0)));
  EXPECT_EQ(k.MemberTorqueForce(1, 3.0), (Eigen::Vector2d(3.0, 0.0)));
}

TEST(Gearbox, ChainDof1) {
  const GearboxSpec g = Chain();
  const GearboxKinematics k = GearboxKinematics::Build(g, {"AB", "BC"});
  ASSERT_EQ(k.dof(), 1);
  EXPECT_NEAR((k.member_speed_map() - Eigen::MatrixXd::Ones(3, 1)).norm(), 0.0, 1e-14);
  EXPECT_NEAR(k.member_inertia()(0, 0), 0.6, 1e-15);
  const GearAnalysis a = AnalyzeGear(g, FindGear(g, "direct"));
  EXPECT_DOUBLE_EQ(a.ratio, 1.0);
  ASSERT_EQ(a.slip_per_input_speed.size(), 3u);
  EXPECT_EQ(a.slip_per_input_speed[0], 0.0);  // locked rows are exact zeros
  EXPECT_EQ(a.slip_per_input_speed[1], 0.0);
  EXPECT_NEAR(a.slip_per_input_speed[2], 1.0, 1e-14);
  // A: T_in + λ_AB = 0; B: −λ_AB + λ_BC = 0; C: −λ_BC − T_out = 0.
  ASSERT_EQ(a.locked_torque_per_input_torque.size(), 2u);
  EXPECT_NEAR(a.locked_torque_per_input_torque[0], -1.0, 1e-12);
  EXPECT_NEAR(a.locked_torque_per_input_torque[1], -1.0, 1e-12);
  EXPECT_NEAR(a.output_torque_per_input_torque, 1.0, 1e-12);
}

TEST(Gearbox, SecondCoordinateWhenOutputDependsOnInput) {
  // A = B (fixed link), C free behind clutch AC: DOF 2, ω_out = ω_in, so q1 is member C.
  GearboxSpec g;
  g.members = {{"A", 0.0}, {"B", 0.0}, {"C", 0.05}};
  g.fixed_links = {{"A", "B"}};
  g.clutches = {{"AC", "A", "C"}};
  g.input = "A";
  g.output = "B";
  const GearboxKinematics k = GearboxKinematics::Build(g, {});
  ASSERT_EQ(k.dof(), 2);
  EXPECT_EQ(k.coordinate_members(), (std::vector<std::string>{"A", "C"}));
  EXPECT_EQ(k.output_row(), (Eigen::RowVector2d(1.0, 0.0)));
  EXPECT_EQ(k.clutch_slip_map(), (Eigen::RowVector2d(1.0, -1.0)));
  // Massless C: the free motion of C has no inertia.
  g.members[2].J = 0.0;
  ExpectInputError([&] { GearboxKinematics::Build(g, {}); },
                   {"locked {}", "under-constrained (DOF 2)", "massless", "(C)", "J_kgm2"});
}

// ---- errors a user can meet --------------------------------------------------------------

TEST(GearboxErrors, UnknownMember) {
  GearboxSpec g = SixT40();
  g.sets[1].ring = "R9";
  ExpectInputError([&] { g.Validate("gearbox"); },
                   {"gearbox.planetary_sets[1].ring: unknown member 'R9'",
                    "(members: S1, R1, C1, S2, R2, C2, S3, R3, C3)"});
  g = SixT40();
  g.fixed_links[2].b = "X";
  ExpectInputError([&] { g.Validate("gearbox"); }, {"gearbox.fixed_links[2].b", "'X'"});
  g = SixT40();
  g.clutches[3].b = "X";
  ExpectInputError([&] { g.Validate(""); }, {"clutches[3].b: unknown member 'X'"});
  g = SixT40();
  g.output = "C9";
  ExpectInputError([&] { g.Validate("gearbox"); }, {"gearbox.output_member", "'C9'"});
  ExpectInputError([&] { MemberIndex(SixT40(), "Q"); }, {"unknown member 'Q'", "S1, R1"});
}

TEST(GearboxErrors, UnknownClutch) {
  const GearboxSpec g0 = SixT40();
  ExpectInputError([&] { ClutchIndex(g0, "C99"); },
                   {"unknown clutch 'C99'", "(clutches: C1234, CB1R, CB26, C35R, C456)"});
  ExpectInputError([&] { GearboxKinematics::Build(g0, {"C1234", "C99"}); },
                   {"locked {C1234, C99}", "unknown clutch 'C99'", "clutches: C1234"});
  GearboxSpec g = SixT40();
  g.gears[2].locked[1] = "C3R";
  ExpectInputError([&] { g.Validate("gearbox"); },
                   {"gearbox.gears[2].locked[1]: unknown clutch 'C3R'"});
  ExpectInputError([&] { FindGear(g0, "7"); }, {"unknown gear '7'", "1, 2, 3, 4, 5, 6, R"});
  ExpectInputError([&] { GearboxKinematics::Build(g0, {"CB26", "CB26"}); }, {"listed twice"});
}

TEST(GearboxErrors, DuplicateName) {
  GearboxSpec g = SixT40();
  g.members[4].name = "S1";
  ExpectInputError([&] { g.Validate("gearbox"); },
                   {"gearbox.members[4].name: duplicate member name 'S1'", "members[0]"});
  g = SixT40();
  g.clutches[2].name = "CB1R";
  ExpectInputError([&] { g.Validate("gearbox"); }, {"clutches[2].name: duplicate clutch"});
  g = SixT40();
  g.gears[6].name = "1";
  ExpectInputError([&] { g.Validate("gearbox"); }, {"gears[6].name: duplicate gear"});
}

TEST(GearboxErrors, BadFields) {
  GearboxSpec g = SixT40();
  g.sets[0].K = 0.9;
  ExpectInputError([&] { g.Validate("gearbox"); }, {"planetary_sets[0].K", "[1.2, 5]"});
  g = SixT40();
  g.sets[2].carrier = "S3";
  ExpectInputError([&] { g.Validate("gearbox"); }, {"planetary_sets[2]", "three different"});
  g = SixT40();
  g.members[0].J = -1.0;
  ExpectInputError([&] { g.Validate("gearbox"); }, {"members[0].J_kgm2", "[0, 10]"});
  g = SixT40();
  g.members[0].name = "case";
  ExpectInputError([&] { g.Validate("gearbox"); }, {"members[0].name", "reserved"});
  g = SixT40();
  g.clutches[4].b = "S2";
  ExpectInputError([&] { g.Validate("gearbox"); }, {"clutches[4].b", "itself"});
  g = SixT40();
  g.output = "S2";
  ExpectInputError([&] { g.Validate("gearbox"); }, {"output_member", "must differ"});
}

TEST(GearboxErrors, OverConstrained) {
  const GearboxSpec g = SixT40();
  ExpectInputError([&] { GearboxKinematics::Build(g, {"C1234", "CB1R", "CB26"}); },
                   {"locked {C1234, CB1R, CB26}", "over-constrained (DOF 0)"});
  // Output held while the input still turns (chain: brake on the output member).
  ExpectInputError([&] { GearboxKinematics::Build(Chain(), {"AB", "CB"}); },
                   {"locked {AB, CB}", "over-constrained (DOF 1)", "output member 'C'"});
  ExpectInputError([&] { GearboxKinematics::Build(Chain(), {"AB", "BC", "CB"}); },
                   {"over-constrained (DOF 0)"});
}

TEST(GearboxErrors, UnderConstrained) {
  const GearboxSpec g = SixT40();
  ExpectInputError([&] { GearboxKinematics::Build(g, {}); },
                   {"locked {}", "under-constrained (DOF 3)"});
  ExpectInputError([&] { GearboxKinematics::Build(Chain(), {}); },
                   {"under-constrained (DOF 3)"});
}

TEST(GearboxErrors, MasslessFreeMotion) {
  // Chain with B massless and released on both sides: the motion of B alone has no inertia.
  GearboxSpec g = Chain();
  g.members[1].J = 0.0;
  ExpectInputError([&] { GearboxKinematics::Build(g, {}); }, {"under-constrained (DOF 3)"});
  g.members.push_back({"D", 0.0});
  g.clutches.push_back({"BD", "B", "D"});
  // Lock AB: A=B, C free, D free and massless → DOF 3 again; lock BC too: D alone is free.
  ExpectInputError([&] { GearboxKinematics::Build(g, {"AB", "BC"}); },
                   {"locked {AB, BC}", "under-constrained (DOF 2)", "massless", "(D)"});
}

TEST(GearboxErrors, GearThatIsNotAGear) {
  GearboxSpec g = SixT40();
  g.gears.push_back({"shift", {"C1234"}});
  ExpectInputError([&] { AnalyzeGear(g, g.gears.back()); },
                   {"gear 'shift'", "DOF 2", "must leave DOF 1"});
  g.gears.back().locked = {"C1234", "CB1R", "CB26"};
  ExpectInputError([&] { AnalyzeAllGears(g); }, {"gear 'shift'", "over-constrained (DOF 0)"});
}

}  // namespace
}  // namespace wedgeshift
