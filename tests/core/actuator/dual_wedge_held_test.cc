// The dual wedge of a stuck (held) clutch: its block's interface with the stuck plate is a
// friction contact with a stick state of its own (MODEL.md §3 revised, issue 20 §1). Stuck:
// θ̇_wb = 0 is a constraint and T_fw = W R_wb tan α F_n − n K_t I_m (eq 24 at rest), valid
// within μ_s R_cp F_n. Sliding: the slip law at ω_w = −θ̇_wb, opposing the motion. Checked
// without the powertrain: the two torque laws, the continuity at break-away, the event logic
// of WedgeUnit, AD against central differences, and an event-driven run whose interface never
// gives energy to the block.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/actuator/dual_wedge.h"
#include "core/common/autodiff.h"
#include "core/sim/wedge_unit.h"
#include "tests/core/test_support/rk4.h"

namespace wedgeshift {
namespace {

DualWedgeMode Held(int W, bool stuck, int b = +1) {
  DualWedgeMode m;
  m.W = W;
  m.contact = true;
  m.pushing = true;
  m.block_stuck = stuck;
  m.block_dir = b;
  return m;
}

// θ_wb on slope W where the spring pack pushes back F (N).
double AngleFor(const DualWedgeParams& p, int W, double F) {
  return W * (p.S_wb0 + F / p.k_wp) / WedgeLever(p);
}

TEST(HeldWedge, StuckBlockCarriesItsOwnBalance) {
  const DualWedgeParams p;
  for (int W : {+1, -1}) {
    for (double I : {-2.5, 0.0, 1.0, 3.0}) {
      const double th = AngleFor(p, W, 1625.0);
      const DualWedgeSignals<double> s =
          DualWedgeDynamics(p, Held(W, true), th, 0.0, I, 0.0, true);
      EXPECT_NEAR(s.F_n, 1625.0, 1e-9);
      EXPECT_NEAR(s.T_fw, W * WedgeLever(p) * s.F_n - p.n * p.K_t * I, 1e-12);
      EXPECT_EQ(s.theta_wb_ddot, 0.0);
      EXPECT_EQ(s.P_interface_loss, 0.0);  // no motion at the interface
      EXPECT_NEAR(s.T_fw_capacity, p.clutch.mu_s * p.clutch.R_cp * 1625.0, 1e-12);
    }
  }
}

TEST(HeldWedge, SlidingBlockMeetsTheSlipLawAndDissipates) {
  const DualWedgeParams p;
  const ClutchParams& c = p.clutch;
  for (int W : {+1, -1}) {
    for (double rate : {1e-4, 0.05, 0.3, 2.0}) {
      for (int b : {+1, -1}) {
        const double thd = b * rate;
        const double th = AngleFor(p, W, 2000.0);
        const DualWedgeSignals<double> s =
            DualWedgeDynamics(p, Held(W, false, b), th, thd, 2.0 * W, 0.0, true);
        const double mu = c.mu_k * (1.0 + (c.mu_s / c.mu_k - 1.0) * std::exp(-c.varsigma * rate));
        EXPECT_NEAR(s.T_fw, -b * mu * c.R_cp * s.F_n, 1e-12 * s.F_n);
        EXPECT_GT(s.P_interface_loss, 0.0);
        EXPECT_NEAR(s.P_interface_loss, -s.T_fw * thd, 1e-12 * std::abs(s.T_fw));
      }
    }
  }
}

// Break-away is torque-continuous: where the stuck balance reaches +capacity, the block slides
// with b = −sign(T_fw) and the slip law gives the same T_fw at θ̇_wb = 0⁺ (μ(0±) = ±μ_s).
TEST(HeldWedge, BreakAwayIsTorqueContinuous) {
  const DualWedgeParams p;
  for (int W : {+1, -1}) {
    for (int side : {+1, -1}) {
      // 400 N: both edges of the capacity within the 4 A current limit.
      const double th = AngleFor(p, W, 400.0);
      const double F = 400.0, cap = p.clutch.mu_s * p.clutch.R_cp * F;
      // n K_t I = W lever F − T_fw with T_fw = side · cap.
      const double I = (W * WedgeLever(p) * F - side * cap) / (p.n * p.K_t);
      const DualWedgeSignals<double> stuck = DualWedgeDynamics(p, Held(W, true), th, 0.0, I, 0.0, true);
      EXPECT_NEAR(stuck.T_fw, side * cap, 1e-9);
      const int b = stuck.T_fw > 0 ? -1 : +1;
      const DualWedgeSignals<double> slide =
          DualWedgeDynamics(p, Held(W, false, b), th, 0.0, I, 0.0, true);
      EXPECT_NEAR(slide.T_fw, stuck.T_fw, 1e-9 * cap);
      EXPECT_NEAR(slide.theta_wb_ddot, 0.0, 1e-9);  // the balance carries on
    }
  }
}

// WedgeUnit's held-block modes and events: where the root is, how it crosses, what follows.
TEST(HeldWedge, UnitStartsSticksBreaksAwayAndReverses) {
  const DualWedgeParams p;
  WedgeUnit u;
  u.name = "CB1R";
  u.p = &p;
  u.state = 0;
  u.mode = Held(-1, true);
  const double F = 1625.0, cap = p.clutch.mu_s * p.clutch.R_cp * F;
  double x[2] = {AngleFor(p, -1, F), 0.0};
  // −2.5 A on Slope B: T_fw = −lever F + 10.25 = −18.4 N·m, inside ±22.4 N·m.
  u.OnClutchHeld(x, -2.5);
  EXPECT_TRUE(u.mode.block_stuck);
  const double g = u.HeldBlockRoot<double>(x, -2.5, true);
  const double T_fw = -WedgeLever(p) * F + p.n * p.K_t * 2.5;
  EXPECT_NEAR(g, cap * cap - T_fw * T_fw, 1e-9);
  EXPECT_GT(g, 0.0);
  EXPECT_EQ(u.HeldBlockRoot<double>(x, -2.5, false), 1.0);  // clutch slipping: no root
  // The current that brings the balance to −capacity: the root is zero there, and the block
  // breaks away towards +θ (−T_fw > 0 drives it), Slope B's retreat.
  const double I_edge = (-WedgeLever(p) * F + cap) / (p.n * p.K_t);
  EXPECT_NEAR(u.HeldBlockRoot<double>(x, I_edge, true), 0.0, 1e-9 * cap * cap);
  std::vector<ModelEvent> log;
  EXPECT_FALSE(u.OnHeldBlockRoot<double>(0.1, x, I_edge, &log));
  EXPECT_FALSE(u.mode.block_stuck);
  EXPECT_EQ(u.mode.block_dir, +1);
  // Sliding, the root is b θ̇_wb; at rest again within capacity it sticks and θ̇ is zeroed.
  x[1] = 0.02;
  EXPECT_DOUBLE_EQ(u.HeldBlockRoot<double>(x, I_edge, true), 0.02);
  x[1] = -1e-15;
  EXPECT_TRUE(u.OnHeldBlockRoot<double>(0.2, x, -2.5, &log));
  EXPECT_TRUE(u.mode.block_stuck);
  EXPECT_EQ(x[1], 0.0);
  // At rest beyond capacity it slides back instead.
  u.mode = Held(-1, false, +1);
  const double I_far = (-WedgeLever(p) * F + 1.5 * cap) / (p.n * p.K_t);
  EXPECT_FALSE(u.OnHeldBlockRoot<double>(0.3, x, I_far, &log));
  EXPECT_FALSE(u.mode.block_stuck);
  EXPECT_EQ(u.mode.block_dir, -1);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0].what, "block slides on the held plate");
  EXPECT_EQ(log[1].what, "block sticks to the held plate");
  EXPECT_EQ(log[2].what, "block reverses on the held plate");
  // Held while moving: it slides the way it moves.
  x[1] = -0.1;
  u.OnClutchHeld(x, -2.5);
  EXPECT_FALSE(u.mode.block_stuck);
  EXPECT_EQ(u.mode.block_dir, -1);
}

// A step of the command (a restart: a phase change of the shift) that puts a stuck block's
// balance beyond μ_s R_cp F_n: the root, a crossing, cannot see it, so OnRestartHeld breaks the
// block away there, the way −T_fw drives it; within the capacity, or sliding, nothing changes.
TEST(HeldWedge, RestartBeyondCapacityBreaksAway) {
  const DualWedgeParams p;
  for (int W : {+1, -1}) {
    WedgeUnit u;
    u.name = "CB26";
    u.p = &p;
    u.state = 0;
    u.mode = Held(W, true);
    const double F = 739.0, cap = p.clutch.mu_s * p.clutch.R_cp * F;
    double x[2] = {AngleFor(p, W, F), 0.0};
    const double I_in = W * (WedgeLever(p) * F + 0.25 * cap) / (p.n * p.K_t);  // T_fw = −cap/4
    u.OnClutchHeld(x, I_in);
    ASSERT_TRUE(u.mode.block_stuck);
    EXPECT_FALSE(u.OnRestartHeld(x, I_in));
    EXPECT_TRUE(u.mode.block_stuck);
    // The release command: −4 A, T_fw = W lever F + 4 n K_t, beyond the capacity.
    const double I_out = -W * 4.0;
    const double T_fw = W * WedgeLever(p) * F - p.n * p.K_t * I_out;
    ASSERT_GT(std::abs(T_fw), cap);
    EXPECT_LT(u.HeldBlockRoot<double>(x, I_out, true), 0.0);  // already past the root
    EXPECT_TRUE(u.OnRestartHeld(x, I_out));
    EXPECT_FALSE(u.mode.block_stuck);
    EXPECT_EQ(u.mode.block_dir, T_fw > 0 ? -1 : +1);  // back towards the neutral
    EXPECT_EQ(u.mode.block_dir, -W);
    EXPECT_FALSE(u.OnRestartHeld(x, I_out));  // sliding: its own root (b θ̇_wb) decides
  }
}

// AD of the held dynamics (inputs θ_wb, θ̇_wb, I) against central differences, stuck and
// sliding either way.
TEST(HeldWedge, AutoDiffMatchesCentralDifferences) {
  const DualWedgeParams p;
  for (int W : {+1, -1}) {
    for (int mode = 0; mode < 3; ++mode) {
      const bool stuck = mode == 0;
      const int b = mode == 2 ? -1 : +1;
      const double thd = stuck ? 0.0 : b * 0.15;
      const std::vector<double> x = {AngleFor(p, W, 1900.0), thd, W * 2.5};
      auto eval = [&](const auto& v) {
        using T = std::decay_t<decltype(v[0])>;
        const DualWedgeSignals<T> s =
            DualWedgeDynamics(p, Held(W, stuck, b), v[0], v[1], v[2], T(0.0 * v[0]), true);
        return std::vector<T>{s.theta_wb_ddot, s.T_fw, s.P_friction_on_block, s.P_interface_loss,
                              s.F_n};
      };
      std::vector<AD> xa;
      for (int i = 0; i < 3; ++i) xa.push_back(AD(x[i], 3, i));
      const std::vector<AD> ya = eval(xa);
      const std::vector<double> y = eval(x);
      for (int i = 0; i < 3; ++i) {
        if (stuck && i == 1) continue;  // θ̇_wb ≡ 0 while stuck: not a direction of the mode
        const double hx = 1e-6 * std::max(1e-2, std::abs(x[i]));
        std::vector<double> xp = x, xm = x;
        xp[i] += hx;
        xm[i] -= hx;
        const std::vector<double> yp = eval(xp), ym = eval(xm);
        for (std::size_t k = 0; k < ya.size(); ++k) {
          EXPECT_EQ(ya[k].value(), y[k]);
          const double fd = (yp[k] - ym[k]) / (2.0 * hx);
          EXPECT_NEAR(ya[k].derivatives()(i), fd,
                      1e-6 * std::max(1.0, std::abs(fd)) + 1e-13 * std::abs(yp[k]) / hx)
              << "W=" << W << " mode=" << mode << ": d(out " << k << ")/d(in " << i << ")";
        }
      }
    }
  }
}

// Event-driven RK4 of a held block (CB1R holding 1st, Slope B): the holding current is ramped
// towards release and back. The block sticks, breaks away when its balance reaches the
// capacity, slides and sticks again. At every step the interface's dissipation is ≥ 0 and
// the block's energy balance closes: motor work + interface work = Δ(kinetic + spring) +
// damping loss.
TEST(HeldWedge, EventDrivenRunNeverGainsEnergyAtTheInterface) {
  const DualWedgeParams p;
  WedgeUnit u;
  u.name = "CB1R";
  u.p = &p;
  u.state = 0;
  u.mode = Held(-1, true);
  const double th0 = AngleFor(p, -1, 1625.0);
  // −2.5 A → −1.0 A over 0.2 s (the balance passes −capacity near −1.15 A: the spring pack
  // back-drives the block, which slides back until friction and the weaker pack hold it,
  // F_n ≈ 0.8–1.4 kN, still pressing), held to 0.3 s, then back to −2.5 A.
  auto I_of = [](double t) {
    return t < 0.2 ? -2.5 + 7.5 * t : t < 0.3 ? -1.0 : std::max(-2.5, -1.0 - 15.0 * (t - 0.3));
  };
  double y[6] = {th0, 0.0, 0, 0, 0, 0};  // θ, θ̇, ∫P_motor, ∫T_fw θ̇, ∫c Ṡ², ∫P_loss
  u.OnClutchHeld(y, I_of(0.0));
  ASSERT_TRUE(u.mode.block_stuck);
  double t = 0.0;
  const double h = 1e-5;
  auto step = [&](const double* z0, double dt, double* out) {
    const double I = I_of(t + 0.5 * dt);
    auto f = [&](const double* z, double* dz) {
      const DualWedgeSignals<double> s = DualWedgeDynamics(p, u.mode, z[0], z[1], I, 0.0, true);
      dz[0] = u.mode.block_stuck ? 0.0 : z[1];
      dz[1] = s.theta_wb_ddot;
      dz[2] = s.P_motor_mech;
      dz[3] = s.P_friction_on_block;
      dz[4] = s.P_spring_damping;
      dz[5] = s.P_interface_loss;
    };
    test_support::Rk4Step<6>(f, z0, dt, out);
  };
  std::vector<std::string> events;
  double min_loss = 0.0;
  while (t < 0.5) {
    double y1[6];
    const double g0 = u.HeldBlockRoot<double>(y, I_of(t), true);
    step(y, h, y1);
    const double g1 = u.HeldBlockRoot<double>(y1, I_of(t + h), true);
    double dt = h;
    bool hit = g0 > 0.0 && g1 <= 0.0;
    if (hit) {
      double lo = 0.0, hi = h;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        double ym[6];
        step(y, mid, ym);
        (u.HeldBlockRoot<double>(ym, I_of(t + mid), true) > 0.0 ? lo : hi) = mid;
      }
      dt = hi;
      step(y, dt, y1);
    }
    const DualWedgeSignals<double> s = DualWedgeDynamics(p, u.mode, y1[0], y1[1], I_of(t + dt), 0.0, true);
    ASSERT_GT(s.F_n, 0.0) << "t " << t;  // stays pressing (the force root is not handled here)
    min_loss = std::min(min_loss, s.P_interface_loss);
    t += dt;
    std::copy(y1, y1 + 6, y);
    if (hit) {
      std::vector<ModelEvent> log;
      u.OnHeldBlockRoot<double>(t, y, I_of(t), &log);
      for (const auto& e : log) events.push_back(e.what);
    }
  }
  ASSERT_GE(events.size(), 2u);
  EXPECT_EQ(events[0], "block slides on the held plate");
  EXPECT_EQ(events.back(), "block sticks to the held plate");
  EXPECT_GE(min_loss, -1e-12);  // round-off where the bisection lands a hair past rest
  EXPECT_GT(y[5], 0.0);                          // it did slide and dissipate
  EXPECT_NEAR(y[5], -y[3], 1e-12 + 1e-9 * y[5]);  // plate at rest: loss = −∫T_fw θ̇
  const double stored = KineticEnergy(p, u.mode, y[1]) + SpringEnergy(p, y[0]) - SpringEnergy(p, th0);
  EXPECT_NEAR(y[2] + y[3], stored + y[4], 1e-6 * std::abs(y[2]) + 1e-9);
}

}  // namespace
}  // namespace wedgeshift
