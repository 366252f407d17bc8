#include "core/actuator/dual_wedge.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/common/autodiff.h"
#include "core/common/error.h"
#include "tests/core/test_support/expect_input_error.h"
#include "tests/core/test_support/rk4.h"

namespace wedgeshift {
namespace {

// Table 1 as printed (J_m, J_ws in kg·m², MODEL.md §8).
DualWedgeParams Printed() {
  DualWedgeParams p;
  p.J_m = 4e-4;
  p.J_ws = 3e-3;
  return p;
}

DualWedgeParams WithLosses() {
  DualWedgeParams p;
  p.eta_worm = 0.9;
  p.T_c_m = 0.01;
  p.omega_loss = 0.05;
  return p;
}

double ContactAngle(const DualWedgeParams& p) { return p.S_wb0 / WedgeLever(p); }

DualWedgeMode Mode(int W, bool contact, bool pushing) {
  DualWedgeMode m;
  m.W = W;
  m.contact = contact;
  m.pushing = pushing;
  return m;
}

// ---------------------------------------------------------------- inertia (eqs 25, 27)

TEST(DualWedgeInertia, MatchesEquations25And27WithRwbInThePlateTerm) {
  const DualWedgeParams p;
  const double lever2 = std::pow(0.1 * std::tan(10.0 * kDeg), 2);
  const double J_o = 0.0036 + 164.0 * 164.0 * (3e-6 + 4e-7) + 0.0082 + 0.87 * lever2;
  EXPECT_NEAR(ReflectedInertia(p, false), J_o, 1e-15);
  EXPECT_NEAR(ReflectedInertia(p, true), J_o + 0.75 * lever2, 1e-15);
  // MODEL.md §8: the consistent set reflects ~0.1 kg·m², the printed one ~91 kg·m².
  EXPECT_NEAR(ReflectedInertia(p, false), 0.1035, 1e-3);
  EXPECT_NEAR(ReflectedInertia(Printed(), false), 91.5, 0.5);
}

// ---------------------------------------------------------------- modes and roots

TEST(DualWedgeModes, InitialModeFollowsSignAndContact) {
  const DualWedgeParams p;
  const double th0 = ContactAngle(p);
  DualWedgeMode m = InitialDualWedgeMode(p, 0.05, 0.0);
  EXPECT_EQ(m.W, +1);
  EXPECT_FALSE(m.contact);
  m = InitialDualWedgeMode(p, -0.05, 0.0);
  EXPECT_EQ(m.W, -1);
  EXPECT_FALSE(m.contact);
  m = InitialDualWedgeMode(p, 0.0, -1.0);
  EXPECT_EQ(m.W, -1);
  m = InitialDualWedgeMode(p, 0.0, 0.0);
  EXPECT_EQ(m.W, +1);
  m = InitialDualWedgeMode(p, -1.2 * th0, 0.0);
  EXPECT_EQ(m.W, -1);
  EXPECT_TRUE(m.contact);
  EXPECT_TRUE(m.pushing);
  // In contact, retracting so fast that k S_cp + c Ṡ_cp < 0: released branch.
  m = InitialDualWedgeMode(p, 1.0001 * th0, -10.0);
  EXPECT_TRUE(m.contact);
  EXPECT_FALSE(m.pushing);
}

TEST(DualWedgeRoots, ContactRootIsZeroAtTheKissPointForBothSlopes) {
  const DualWedgeParams p;
  const double th0 = ContactAngle(p);
  for (int W : {+1, -1}) {
    double g[kDualWedgeRoots];
    const DualWedgeMode open = Mode(W, false, true);
    DualWedgeRoots(p, open, W * th0, 0.0, g);
    EXPECT_NEAR(g[kDualWedgeRootContact], 0.0, 1e-18) << "W=" << W;
    DualWedgeRoots(p, open, W * th0 * (1.0 - 1e-9), 0.0, g);
    EXPECT_LT(g[kDualWedgeRootContact], 0.0);
    DualWedgeRoots(p, open, W * th0 * (1.0 + 1e-9), 0.0, g);
    EXPECT_GT(g[kDualWedgeRootContact], 0.0);
    // The open mode never watches the force.
    EXPECT_EQ(g[kDualWedgeRootForce], 1.0);
    // In contact the same root crosses at the same place.
    DualWedgeRoots(p, Mode(W, true, true), W * th0 * (1.0 - 1e-9), -W * 1.0, g);
    EXPECT_LT(g[kDualWedgeRootContact], 0.0);
  }
}

TEST(DualWedgeRoots, SlopeRootIsThetaAndContactRootContinuousWhenSlopeFlips) {
  const DualWedgeParams p;
  double gA[kDualWedgeRoots], gB[kDualWedgeRoots];
  DualWedgeRoots(p, Mode(+1, false, true), 0.0, 1.0, gA);
  DualWedgeRoots(p, Mode(-1, false, true), 0.0, 1.0, gB);
  EXPECT_EQ(gA[kDualWedgeRootSlope], 0.0);
  EXPECT_EQ(gA[kDualWedgeRootContact], -p.S_wb0);
  EXPECT_EQ(gB[kDualWedgeRootContact], -p.S_wb0);
  DualWedgeRoots(p, Mode(+1, false, true), -0.01, 1.0, gA);
  EXPECT_EQ(gA[kDualWedgeRootSlope], -0.01);
}

TEST(DualWedgeRoots, ForceRootIsTheSpringPackForceInContact) {
  const DualWedgeParams p;
  const double th = 1.1 * ContactAngle(p);
  for (int W : {+1, -1}) {
    double g[kDualWedgeRoots];
    DualWedgeRoots(p, Mode(W, true, true), W * th, W * 0.3, g);
    const DualWedgeSignals<double> s =
        DualWedgeDynamics(p, Mode(W, true, true), W * th, W * 0.3, 0.0, 0.0);
    EXPECT_NEAR(g[kDualWedgeRootForce], s.F_n, 1e-9);
    EXPECT_GT(s.F_n, 0.0);
    // The zero of the force root: Ṡ_cp = −(k/c) S_cp.
    const double S_cp = WedgeLever(p) * th - p.S_wb0;
    const double rate0 = -W * (p.k_wp / p.c_wp) * S_cp / WedgeLever(p);
    DualWedgeRoots(p, Mode(W, true, true), W * th, rate0, g);
    EXPECT_NEAR(g[kDualWedgeRootForce], 0.0, 1e-6);
    DualWedgeRoots(p, Mode(W, true, true), W * th, 1.01 * rate0, g);
    EXPECT_LT(g[kDualWedgeRootForce], 0.0);
  }
}

// A start at θ_wb = θ̇_wb = 0 has W = +1; if the integrator then misses the slope root (CVODE
// deactivates a root that is zero at t0), the contact is still found and fixes the slope.
TEST(DualWedgeModes, ContactRepairsAMissedSlopeRoot) {
  const DualWedgeParams p;
  const double th0 = ContactAngle(p);
  DualWedgeMode m = InitialDualWedgeMode(p, 0.0, 0.0);
  ASSERT_EQ(m.W, +1);
  double g[kDualWedgeRoots];
  DualWedgeRoots(p, m, -th0 * (1.0 - 1e-9), -1.0, g);
  EXPECT_LT(g[kDualWedgeRootContact], 0.0);
  DualWedgeRoots(p, m, -th0 * (1.0 + 1e-9), -1.0, g);
  EXPECT_GT(g[kDualWedgeRootContact], 0.0);
  double rate = -1.0;
  m = NextDualWedgeMode(p, m, kDualWedgeRootContact, +1, -th0, &rate);
  EXPECT_EQ(m.W, -1);
  EXPECT_TRUE(m.contact);
  EXPECT_TRUE(m.pushing);
  EXPECT_LT(rate, 0.0);
}

TEST(DualWedgeModes, ImpactConservesMomentumAboutTheBlockAxis) {
  const DualWedgeParams p;
  for (int W : {+1, -1}) {
    double rate = W * 2.0;
    const DualWedgeMode next = NextDualWedgeMode(p, Mode(W, false, true),
                                                 kDualWedgeRootContact, +1,
                                                 W * ContactAngle(p), &rate);
    EXPECT_TRUE(next.contact);
    EXPECT_TRUE(next.pushing);
    EXPECT_EQ(next.W, W);
    EXPECT_NEAR(ReflectedInertia(p, true) * rate, ReflectedInertia(p, false) * W * 2.0, 1e-14);
    EXPECT_LT(std::abs(rate), 2.0);
    // Plastic: kinetic energy is lost, never gained.
    EXPECT_LT(KineticEnergy(p, next, rate), KineticEnergy(p, Mode(W, false, true), 2.0));
  }
}

TEST(DualWedgeModes, TransitionsForEachRoot) {
  const DualWedgeParams p;
  double rate = -0.5;
  // Slope neutral crossed falling: Slope B, rate unchanged.
  DualWedgeMode m = NextDualWedgeMode(p, Mode(+1, false, true), kDualWedgeRootSlope, -1, 0.0,
                                      &rate);
  EXPECT_EQ(m.W, -1);
  EXPECT_FALSE(m.contact);
  EXPECT_EQ(rate, -0.5);
  m = NextDualWedgeMode(p, m, kDualWedgeRootSlope, +1, 0.0, &rate);
  EXPECT_EQ(m.W, +1);
  // Leaving contact: open, rate unchanged (the plate lands on its stop).
  rate = -0.5;
  m = NextDualWedgeMode(p, Mode(+1, true, false), kDualWedgeRootContact, -1, ContactAngle(p),
                        &rate);
  EXPECT_FALSE(m.contact);
  EXPECT_TRUE(m.pushing);
  EXPECT_EQ(rate, -0.5);
  // Force sign changes in contact.
  m = NextDualWedgeMode(p, Mode(-1, true, true), kDualWedgeRootForce, -1, -0.2, &rate);
  EXPECT_TRUE(m.contact);
  EXPECT_FALSE(m.pushing);
  EXPECT_EQ(m.W, -1);
  m = NextDualWedgeMode(p, m, kDualWedgeRootForce, +1, -0.2, &rate);
  EXPECT_TRUE(m.pushing);
  EXPECT_EQ(rate, -0.5);
  // Crossings that cannot switch in that mode leave it alone.
  m = NextDualWedgeMode(p, Mode(+1, true, true), kDualWedgeRootSlope, -1, 0.2, &rate);
  EXPECT_TRUE(m.contact);
  EXPECT_EQ(m.W, +1);
  m = NextDualWedgeMode(p, Mode(+1, false, true), kDualWedgeRootForce, -1, 0.05, &rate);
  EXPECT_FALSE(m.contact);
  EXPECT_TRUE(m.pushing);
  m = NextDualWedgeMode(p, Mode(+1, true, true), kDualWedgeRootContact, +1, 0.2, &rate);
  EXPECT_TRUE(m.contact);
  EXPECT_EQ(rate, -0.5);
}

// ---------------------------------------------------------------- dynamics

TEST(DualWedgeDynamics, OpenModeIsMotorTorqueOverJOpen) {
  const DualWedgeParams p;
  const DualWedgeSignals<double> s =
      DualWedgeDynamics(p, Mode(+1, false, true), 0.05, 1.0, 2.0, 50.0);
  EXPECT_NEAR(s.theta_wb_ddot, p.n * p.K_t * 2.0 / ReflectedInertia(p, false), 1e-12);
  EXPECT_EQ(s.F_n, 0.0);
  EXPECT_EQ(s.T_fw, 0.0);
  EXPECT_EQ(s.S_cp, 0.0);
  EXPECT_NEAR(s.S_wb, WedgeLever(p) * 0.05, 1e-15);
  EXPECT_NEAR(s.P_elec, 2.0 * (p.R_m * 2.0 + p.K_t * p.n * 1.0), 1e-12);
  EXPECT_NEAR(s.P_motor_mech, p.n * p.K_t * 2.0 * 1.0, 1e-12);
  EXPECT_EQ(s.P_worm_loss, 0.0);
}

TEST(DualWedgeDynamics, PushingModeMatchesEquation10) {
  const DualWedgeParams p;
  const double lever = WedgeLever(p);
  for (int W : {+1, -1}) {
    const double th = W * 1.3 * ContactAngle(p), thd = W * 0.4, I = W * 3.0, wp = 20.0;
    const DualWedgeSignals<double> s = DualWedgeDynamics(p, Mode(W, true, true), th, thd, I, wp);
    const double S_cp = lever * std::abs(th) - p.S_wb0;
    const double F = p.k_wp * S_cp + p.c_wp * lever * std::abs(thd);
    const double Tfw = SmoothFrictionCoefficient(p.clutch, wp - thd) * p.clutch.R_cp * F;
    EXPECT_NEAR(s.F_n, F, 1e-9);
    EXPECT_NEAR(s.T_fw, Tfw, 1e-9);
    EXPECT_NEAR(s.S_cp, S_cp, 1e-15);
    EXPECT_NEAR(s.theta_wb_ddot,
                (p.n * p.K_t * I + Tfw - W * lever * F) / ReflectedInertia(p, true), 1e-9);
    EXPECT_NEAR(s.P_spring_damping, p.c_wp * std::pow(lever * thd, 2), 1e-12);
    EXPECT_NEAR(s.P_interface_loss, Tfw * (wp - thd), 1e-9);
    EXPECT_GT(s.P_interface_loss, 0.0);
  }
}

TEST(DualWedgeDynamics, ReleasedModeClipsForceButKeepsThePlateOnTheBlock) {
  const DualWedgeParams p;
  const double th = 1.0001 * ContactAngle(p);
  const DualWedgeSignals<double> s =
      DualWedgeDynamics(p, Mode(+1, true, false), th, -10.0, 1.0, 20.0);
  EXPECT_EQ(s.F_n, 0.0);
  EXPECT_EQ(s.T_fw, 0.0);
  EXPECT_EQ(s.P_spring_damping, 0.0);
  EXPECT_GT(s.S_cp, 0.0);
  EXPECT_NEAR(s.theta_wb_ddot, p.n * p.K_t * 1.0 / ReflectedInertia(p, true), 1e-12);
}

TEST(DualWedgeDynamics, CurrentIsLimitedToImax) {
  const DualWedgeParams p;
  for (double I : {6.0, -6.0}) {
    const DualWedgeSignals<double> s = DualWedgeDynamics(p, Mode(+1, false, true), 0.05, 0.0,
                                                         I, 0.0);
    EXPECT_EQ(s.I_m, std::copysign(p.I_max, I));
    EXPECT_NEAR(s.T_motor, p.n * p.K_t * std::copysign(p.I_max, I), 1e-12);
  }
  const DualWedgeSignals<double> s =
      DualWedgeDynamics(p, Mode(+1, false, true), 0.05, 0.0, 3.9, 0.0);
  EXPECT_EQ(s.I_m, 3.9);
  // Saturated: the Jacobian sees no current dependence.
  const AD zero(0.0, DerivVector::Zero(1));
  const DualWedgeSignals<AD> sa =
      DualWedgeDynamics(p, Mode(+1, false, true), AD(0.05, DerivVector::Zero(1)), zero,
                        AD(6.0, 1, 0), zero);
  EXPECT_EQ(sa.theta_wb_ddot.derivatives()(0), 0.0);
}

// At rest with the plate slipping fast (μ = μ_k exactly), the statics of MODEL.md §1 hold:
// F_n = n K_t |I| / (R_wb tan α − s μ_k R_cp) gives θ̈ = 0.
TEST(DualWedgeDynamics, EquilibriumAtTheStaticForce) {
  const DualWedgeParams p;
  const double lever = WedgeLever(p), I = 2.5;
  for (int W : {+1, -1}) {
    for (int slip : {+1, -1}) {
      const int s = W * slip;
      const double F = p.n * p.K_t * I / (lever - s * p.clutch.mu_k * p.clutch.R_cp);
      const double th = W * (p.S_wb0 + F / p.k_wp) / lever;
      const DualWedgeSignals<double> sig =
          DualWedgeDynamics(p, Mode(W, true, true), th, 0.0, W * I, slip * 200.0);
      EXPECT_NEAR(sig.F_n, F, 1e-8);
      EXPECT_NEAR(sig.theta_wb_ddot, 0.0, 1e-9) << "W=" << W << " slip=" << slip;
    }
  }
}

TEST(DualWedgeDynamics, SlopeSymmetry) {
  for (const DualWedgeParams& p : {DualWedgeParams(), WithLosses()}) {
    const double th0 = ContactAngle(p);
    struct Case { bool contact, pushing; double th, thd, I, wp; };
    const std::vector<Case> cases = {{false, true, 0.5 * th0, 1.5, 2.0, 30.0},
                                     {true, true, 1.2 * th0, 0.3, 3.0, 5.0},
                                     {true, true, 1.4 * th0, -0.2, -1.0, -0.05},
                                     {true, false, 1.0001 * th0, -10.0, 1.0, 10.0}};
    for (const Case& c : cases) {
      const DualWedgeSignals<double> a =
          DualWedgeDynamics(p, Mode(+1, c.contact, c.pushing), c.th, c.thd, c.I, c.wp);
      const DualWedgeSignals<double> b =
          DualWedgeDynamics(p, Mode(-1, c.contact, c.pushing), -c.th, -c.thd, -c.I, -c.wp);
      EXPECT_NEAR(a.theta_wb_ddot, -b.theta_wb_ddot, 1e-9);
      EXPECT_NEAR(a.F_n, b.F_n, 1e-9);
      EXPECT_NEAR(a.T_fw, -b.T_fw, 1e-12);
      EXPECT_NEAR(a.S_wb, b.S_wb, 1e-15);
      EXPECT_NEAR(a.S_wb_dot, b.S_wb_dot, 1e-15);
      EXPECT_NEAR(a.S_cp, b.S_cp, 1e-15);
      EXPECT_NEAR(a.I_m, -b.I_m, 1e-15);
      EXPECT_NEAR(a.T_motor, -b.T_motor, 1e-12);
      EXPECT_NEAR(a.P_elec, b.P_elec, 1e-12);
      EXPECT_NEAR(a.P_motor_mech, b.P_motor_mech, 1e-12);
      EXPECT_NEAR(a.P_spring_damping, b.P_spring_damping, 1e-12);
      EXPECT_NEAR(a.P_friction_on_block, b.P_friction_on_block, 1e-12);
      EXPECT_NEAR(a.P_interface_loss, b.P_interface_loss, 1e-12);
      EXPECT_NEAR(a.P_worm_loss, b.P_worm_loss, 1e-12);
    }
  }
}

TEST(DualWedgeDynamics, WormEfficiencyAndCoulombLoss) {
  DualWedgeParams p;
  p.eta_worm = 0.9;
  const double J = ReflectedInertia(p, false);
  const double T = p.n * p.K_t * 2.0;
  // Driving fast forward: η of the motor torque arrives (|x|_ε differs from |x| by < ε).
  DualWedgeSignals<double> s = DualWedgeDynamics(p, Mode(+1, false, true), 0.05, 10.0, 2.0, 0.0);
  EXPECT_NEAR(s.theta_wb_ddot * J, 0.9 * T, 0.1 * p.n * p.K_t * kLossCurrentScale);
  // Back-driven (block moving against the current): (2 − η) of it.
  s = DualWedgeDynamics(p, Mode(+1, false, true), 0.05, -10.0, 2.0, 0.0);
  EXPECT_NEAR(s.theta_wb_ddot * J, 1.1 * T, 0.1 * p.n * p.K_t * kLossCurrentScale);
  EXPECT_GT(s.P_worm_loss, 0.0);
  // Coulomb loss at the motor: n T_c_m against the motion, zero at rest.
  p.eta_worm = 1.0;
  p.T_c_m = 0.02;
  s = DualWedgeDynamics(p, Mode(+1, false, true), 0.05, 10.0, 0.0, 0.0);
  EXPECT_NEAR(s.theta_wb_ddot * J, -p.n * p.T_c_m, 1e-9);
  EXPECT_NEAR(s.P_worm_loss, p.n * p.T_c_m * 10.0, 1e-8);
  s = DualWedgeDynamics(p, Mode(+1, false, true), 0.05, 0.0, 0.0, 0.0);
  EXPECT_EQ(s.theta_wb_ddot, 0.0);
}

// ---------------------------------------------------------------- AD vs finite differences

using SignalVector = std::vector<double>;

template <typename T>
std::vector<T> Flatten(const DualWedgeSignals<T>& s) {
  return {s.theta_wb_ddot, s.F_n, s.T_fw, s.S_wb, s.S_wb_dot, s.S_cp, s.I_m,
          s.T_motor, s.P_elec, s.P_motor_mech, s.P_spring_damping, s.P_friction_on_block,
          s.P_interface_loss, s.P_worm_loss};
}

void CheckDerivatives(const DualWedgeParams& p, const DualWedgeMode& m,
                      const std::vector<double>& x, const std::string& label) {
  std::vector<AD> xa;
  for (int i = 0; i < 4; ++i) xa.push_back(AD(x[i], 4, i));
  const std::vector<AD> ya = Flatten(DualWedgeDynamics(p, m, xa[0], xa[1], xa[2], xa[3]));
  for (int i = 0; i < 4; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
    std::vector<double> xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    const std::vector<double> yp = Flatten(DualWedgeDynamics(p, m, xp[0], xp[1], xp[2], xp[3]));
    const std::vector<double> ym = Flatten(DualWedgeDynamics(p, m, xm[0], xm[1], xm[2], xm[3]));
    for (std::size_t k = 0; k < ya.size(); ++k) {
      const double fd = (yp[k] - ym[k]) / (2.0 * h);
      const double ad = ya[k].derivatives()(i);
      // Truncation (relative) plus round-off of the difference quotient.
      const double tol = 1e-6 * std::max(1.0, std::abs(fd)) + 1e-14 * std::abs(yp[k]) / h;
      EXPECT_NEAR(ad, fd, tol)
          << label << ": d(signal " << k << ")/d(input " << i << ")";
    }
    // The values agree with the double instantiation.
    const std::vector<double> y = Flatten(DualWedgeDynamics(p, m, x[0], x[1], x[2], x[3]));
    for (std::size_t k = 0; k < y.size(); ++k) EXPECT_EQ(ya[k].value(), y[k]) << label;
  }
}

TEST(DualWedgeDerivatives, AutoDiffMatchesCentralDifferencesInEveryMode) {
  for (const DualWedgeParams& p : {DualWedgeParams(), WithLosses(), Printed()}) {
    const double th0 = ContactAngle(p);
    for (int W : {+1, -1}) {
      CheckDerivatives(p, Mode(W, false, true), {W * 0.5 * th0, W * 1.5, W * 2.0, 30.0}, "open");
      CheckDerivatives(p, Mode(W, true, true), {W * 1.2 * th0, W * 0.3, W * 3.0, 10.0},
                       "pushing, fast slip");
      // Slip of the wedge interface inside the tanh zone of eq 21.
      CheckDerivatives(p, Mode(W, true, true), {W * 1.3 * th0, W * 0.2, W * 1.0, W * 0.25},
                       "pushing, slow slip");
      CheckDerivatives(p, Mode(W, true, false), {W * 1.0001 * th0, -W * 10.0, W * 1.0, 10.0},
                       "released");
    }
  }
}

// ---------------------------------------------------------------- energy balance

// Fixed-step RK4 over y = (θ, θ̇, E_motor, E_friction, E_damping, E_loss) in one mode.
struct Balance {
  double work_in = 0;    // ∫ (P_motor_mech + P_friction_on_block − P_worm_loss) dt
  double stored = 0;     // Δ(KE + spring energy)
  double dissipated = 0; // ∫ P_spring_damping dt
  double min_force = 1e300;
  double max_S_wb = -1e300;  // stays below S_wb0 in the open mode
};

Balance RunBalance(const DualWedgeParams& p, const DualWedgeMode& m, double th, double thd,
                   const std::function<double(double)>& I, double wp, double t_end, int steps) {
  auto f = [&](double t, const double* y, double* dy) {
    const DualWedgeSignals<double> s = DualWedgeDynamics(p, m, y[0], y[1], I(t), wp);
    dy[0] = y[1];
    dy[1] = s.theta_wb_ddot;
    dy[2] = s.P_motor_mech;
    dy[3] = s.P_friction_on_block;
    dy[4] = s.P_spring_damping;
    dy[5] = s.P_worm_loss;
    return s.F_n;
  };
  double y[6] = {th, thd, 0, 0, 0, 0};
  const double h = t_end / steps;
  Balance b;
  const double E0 = KineticEnergy(p, m, thd) + SpringEnergy(p, th);
  for (int n = 0; n < steps; ++n) {
    const double t = n * h;
    double k1[6], k2[6], k3[6], k4[6], yt[6];
    b.min_force = std::min(b.min_force, f(t, y, k1));
    b.max_S_wb = std::max(b.max_S_wb, m.W * WedgeLever(p) * y[0]);
    for (int i = 0; i < 6; ++i) yt[i] = y[i] + 0.5 * h * k1[i];
    f(t + 0.5 * h, yt, k2);
    for (int i = 0; i < 6; ++i) yt[i] = y[i] + 0.5 * h * k2[i];
    f(t + 0.5 * h, yt, k3);
    for (int i = 0; i < 6; ++i) yt[i] = y[i] + h * k3[i];
    f(t + h, yt, k4);
    for (int i = 0; i < 6; ++i) y[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  b.work_in = y[2] + y[3] - y[5];
  b.stored = KineticEnergy(p, m, y[1]) + SpringEnergy(p, y[0]) - E0;
  b.dissipated = y[4];
  return b;
}

TEST(DualWedgeEnergy, BalanceInOpenMode) {
  for (const DualWedgeParams& p : {DualWedgeParams(), WithLosses()}) {
    const Balance b = RunBalance(p, Mode(+1, false, true), 0.0, 0.2,
                                 [](double t) { return 3.0 - 100.0 * t; }, 0.0, 0.02, 4000);
    ASSERT_LT(b.max_S_wb, p.S_wb0) << "reached the plate";
    EXPECT_GT(std::abs(b.work_in), 1e-3);
    EXPECT_NEAR(b.work_in, b.stored + b.dissipated, 1e-9 * std::abs(b.work_in));
  }
}

TEST(DualWedgeEnergy, BalanceInPushingMode) {
  for (const DualWedgeParams& p : {DualWedgeParams(), WithLosses()}) {
    for (int W : {+1, -1}) {
      for (double wp : {10.0, -10.0, W * 0.3}) {
        const Balance b = RunBalance(p, Mode(W, true, true), W * 1.3 * ContactAngle(p),
                                     W * 0.5, [W](double t) { return W * (3.0 + 10.0 * t); },
                                     wp, 0.05, 10000);
        ASSERT_GT(b.min_force, 0.0) << "left the pushing branch";
        EXPECT_GT(b.dissipated, 0.0);
        EXPECT_NEAR(b.work_in, b.stored + b.dissipated,
                    1e-8 * (std::abs(b.work_in) + std::abs(b.stored)))
            << "W=" << W << " wp=" << wp;
      }
    }
  }
}

TEST(DualWedgeEnergy, SpringAndKineticEnergy) {
  const DualWedgeParams p;
  const double th0 = ContactAngle(p);
  EXPECT_EQ(SpringEnergy(p, 0.9 * th0), 0.0);
  EXPECT_EQ(SpringEnergy(p, -0.9 * th0), 0.0);
  const double S = WedgeLever(p) * 1.5 * th0 - p.S_wb0;
  EXPECT_NEAR(SpringEnergy(p, 1.5 * th0), 0.5 * p.k_wp * S * S, 1e-12);
  EXPECT_NEAR(SpringEnergy(p, -1.5 * th0), 0.5 * p.k_wp * S * S, 1e-12);
  EXPECT_NEAR(KineticEnergy(p, Mode(+1, true, true), 2.0), 2.0 * ReflectedInertia(p, true),
              1e-15);
  EXPECT_NEAR(KineticEnergy(p, Mode(-1, false, true), 2.0), 2.0 * ReflectedInertia(p, false),
              1e-15);
}

// ---------------------------------------------------------------- a fill with events

// RK4 with event location by bisection of the step: from rest at θ = 0 on Slope B (current
// negative), the block crosses the clearance and hits the plate where the contact root says.
TEST(DualWedgeEvents, FillReachesContactAtTheClearance) {
  const DualWedgeParams p;
  DualWedgeMode m = InitialDualWedgeMode(p, 0.0, -1e-9);
  ASSERT_EQ(m.W, -1);
  const double I = -2.0, wp = -10.0;
  auto step = [&](const double* y, double h, double* out) {
    auto f = [&](const double* z, double* dz) {
      dz[0] = z[1];
      dz[1] = DualWedgeDynamics(p, m, z[0], z[1], I, wp).theta_wb_ddot;
    };
    test_support::Rk4Step<2>(f, y, h, out);
  };
  double y[2] = {0.0, -1e-9}, t = 0.0;
  const double h = 1e-4;
  bool hit = false;
  for (int n = 0; n < 100000 && !hit; ++n) {
    double g0[kDualWedgeRoots], g1[kDualWedgeRoots], y1[2];
    DualWedgeRoots(p, m, y[0], y[1], g0);
    step(y, h, y1);
    DualWedgeRoots(p, m, y1[0], y1[1], g1);
    if (g0[kDualWedgeRootContact] < 0.0 && g1[kDualWedgeRootContact] >= 0.0) {
      double lo = 0.0, hi = h;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        double ym[2], gm[kDualWedgeRoots];
        step(y, mid, ym);
        DualWedgeRoots(p, m, ym[0], ym[1], gm);
        (gm[kDualWedgeRootContact] < 0.0 ? lo : hi) = mid;
      }
      step(y, hi, y1);
      t += hi;
      hit = true;
    } else {
      t += h;
    }
    y[0] = y1[0];
    y[1] = y1[1];
  }
  ASSERT_TRUE(hit);
  EXPECT_NEAR(WedgeLever(p) * std::abs(y[0]), p.S_wb0, 1e-12);
  // Open-mode kinematics: θ = ½ (n K_t I / J_open) t².
  const double a = p.n * p.K_t * I / ReflectedInertia(p, false);
  EXPECT_NEAR(t, std::sqrt(2.0 * ContactAngle(p) / std::abs(a)), 1e-6);
  double rate = y[1];
  const DualWedgeMode next = NextDualWedgeMode(p, m, kDualWedgeRootContact, +1, y[0], &rate);
  EXPECT_TRUE(next.contact);
  EXPECT_TRUE(next.pushing);
  EXPECT_EQ(next.W, -1);
  EXPECT_NEAR(rate * ReflectedInertia(p, true), y[1] * ReflectedInertia(p, false), 1e-14);
  const DualWedgeSignals<double> s = DualWedgeDynamics(p, next, y[0], rate, I, wp);
  EXPECT_NEAR(s.F_n, p.c_wp * WedgeLever(p) * std::abs(rate), 1e-6);
}

// ---------------------------------------------------------------- validation

TEST(DualWedgeValidate, DefaultsAndPrintedSetAreValid) {
  EXPECT_NO_THROW(DualWedgeParams().Validate("actuator"));
  EXPECT_NO_THROW(Printed().Validate("actuator"));
  EXPECT_NO_THROW(WithLosses().Validate("actuator"));
}

void ExpectError(const DualWedgeParams& p, const std::vector<std::string>& parts) {
  test_support::ExpectInputError([&] { p.Validate("bench.actuator"); }, parts);
}

TEST(DualWedgeValidate, CoulombLossAboveStallTorque) {
  DualWedgeParams p;
  p.T_c_m = 0.1;  // K_t I_max = 0.1
  ExpectError(p, {"bench.actuator", "T_c_m_Nm", "K_t_Nm_per_A * I_max_A", "never"});
}

TEST(DualWedgeValidate, ZeroInertia) {
  DualWedgeParams p;
  p.J_m = p.J_ws = p.J_wg = p.J_wb = p.m_wb = 0.0;
  ExpectError(p, {"bench.actuator", "J_wg_kgm2", "must be > 0", "eq 27"});
}

TEST(DualWedgeValidate, ClutchErrorsNameTheNestedSection) {
  DualWedgeParams p;
  p.clutch.mu_s = 0.1;
  p.clutch.mu_k = 0.12;
  ExpectError(p, {"bench.actuator.clutch", "mu_s"});
}

}  // namespace
}  // namespace wedgeshift
