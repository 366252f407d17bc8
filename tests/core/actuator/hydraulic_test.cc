#include "core/actuator/hydraulic.h"

#include <gtest/gtest.h>

#include <algorithm>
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

HydraulicMode Phase(HydraulicPhase ph) {
  HydraulicMode m;
  m.phase = ph;
  return m;
}

// The stroke where the pressing piston is at rest: F_n = k_pack δ = F_net(s_fill + δ).
double SteadyStroke(const HydraulicParams& p, double pressure) {
  return p.s_fill + (p.A_p * pressure - p.F_return - p.k_return * p.s_fill) / (p.k_pack + p.k_return);
}

TEST(Hydraulic, DefaultsGiveAbout5000NAt10Bar) {
  const HydraulicParams p;
  const HydraulicSignals<double> s = HydraulicDynamics(
      p, Phase(HydraulicPhase::kFilled), 10e5, SteadyStroke(p, 10e5), 10e5);
  EXPECT_NEAR(s.F_n, 5000.0, 0.02 * 5000.0);
}

TEST(Hydraulic, SteadyForceIsPistonForceMinusReturnSpring) {
  // At rest on the pack the contact force is the rigid model's A_p p − F_spring.
  HydraulicParams p;
  for (double bar : {1.0, 4.0, 10.0, 15.0}) {
    const double pr = bar * kBar, st = SteadyStroke(p, pr);
    const HydraulicSignals<double> s =
        HydraulicDynamics(p, Phase(HydraulicPhase::kFilled), pr, st, pr);
    EXPECT_EQ(s.p_dot, 0.0);  // steady: pressure at its command
    EXPECT_NEAR(s.s_dot, 0.0, 1e-15);
    EXPECT_NEAR(s.F_n, p.A_p * pr - p.F_return, 1e-6);
  }
  p.k_return = 1e5;  // optional rate: the spring is further compressed beyond s_fill
  const double st = SteadyStroke(p, 5e5);
  const HydraulicSignals<double> s =
      HydraulicDynamics(p, Phase(HydraulicPhase::kFilled), 5e5, st, 5e5);
  EXPECT_NEAR(s.F_n, p.A_p * 5e5 - p.F_return - 1e5 * st, 1e-6);
}

TEST(Hydraulic, ContactForceStartsFromZeroAtTheFillEnd) {
  // Issue 20 §3: at s = s_fill the pressing mode gives F_n = 0 and the same ṡ as filling, so
  // the switch changes neither the force nor the piston's speed; F_n = k_pack δ beyond.
  const HydraulicParams p;
  for (double pr : {2e5, 6e5, 12e5}) {
    const HydraulicSignals<double> fill =
        HydraulicDynamics(p, Phase(HydraulicPhase::kFilling), pr, p.s_fill, pr);
    const HydraulicSignals<double> press =
        HydraulicDynamics(p, Phase(HydraulicPhase::kFilled), pr, p.s_fill, pr);
    EXPECT_EQ(press.F_n, 0.0);
    EXPECT_EQ(fill.F_n, 0.0);
    EXPECT_DOUBLE_EQ(press.s_dot, fill.s_dot);
    const HydraulicSignals<double> in =
        HydraulicDynamics(p, Phase(HydraulicPhase::kFilled), pr, p.s_fill + 1e-4, pr);
    EXPECT_NEAR(in.F_n, p.k_pack * 1e-4, 1e-9);
  }
}

TEST(Hydraulic, PressureLagHasTimeConstantTauP) {
  const HydraulicParams p;
  const double pc = 8e5;
  // The right-hand side is the first-order law.
  const HydraulicSignals<double> s0 =
      HydraulicDynamics(p, Phase(HydraulicPhase::kAtStop), 2e5, 0.0, pc);
  EXPECT_NEAR(s0.p_dot, (pc - 2e5) / p.tau_p, 1e-6);
  // Integrated from 0 (RK4, fixed step), p(τ_p) = p_cmd (1 − e^−1).
  const int steps = 1000;
  const double h = p.tau_p / steps;
  double pr = 0.0;
  auto f = [&](double x) {
    return HydraulicDynamics(p, Phase(HydraulicPhase::kFilling), x, 1e-4, pc).p_dot;
  };
  for (int i = 0; i < steps; ++i) {
    const double k1 = f(pr), k2 = f(pr + 0.5 * h * k1), k3 = f(pr + 0.5 * h * k2),
                 k4 = f(pr + h * k3);
    pr += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR(pr, pc * (1.0 - std::exp(-1.0)), 1e-6 * pc);
}

TEST(Hydraulic, CommandIsClampedToZeroAndPmax) {
  const HydraulicParams p;
  HydraulicSignals<double> s = HydraulicDynamics(p, Phase(HydraulicPhase::kFilled), 1e5,
                                                 p.s_fill + 1e-4, 50e5);
  EXPECT_EQ(s.p_cmd, p.p_max);
  s = HydraulicDynamics(p, Phase(HydraulicPhase::kFilled), 1e5, p.s_fill + 1e-4, -2e5);
  EXPECT_EQ(s.p_cmd, 0.0);
  EXPECT_NEAR(s.p_dot, -1e5 / p.tau_p, 1e-6);
}

TEST(Hydraulic, FillingMovesThePistonAtTheFlowLimitedSpeed) {
  HydraulicParams p;
  p.k_return = 2e4;
  const double pr = 2e5, st = 0.5e-3;
  const HydraulicSignals<double> s =
      HydraulicDynamics(p, Phase(HydraulicPhase::kFilling), pr, st, pr);
  EXPECT_NEAR(s.s_dot, (p.A_p * pr - p.F_return - p.k_return * st) / p.c_fill, 1e-15);
  EXPECT_EQ(s.F_n, 0.0);
  // At the stop the piston stays put and presses nothing.
  const HydraulicSignals<double> a =
      HydraulicDynamics(p, Phase(HydraulicPhase::kAtStop), 0.5e5, 0.0, 0.5e5);
  EXPECT_EQ(a.s_dot, 0.0);
  EXPECT_EQ(a.F_n, 0.0);
  EXPECT_LT(a.F_net, 0.0);
}

TEST(Hydraulic, InitialModes) {
  const HydraulicParams p;
  EXPECT_EQ(InitialHydraulicMode(p, 0.0, 0.0).phase, HydraulicPhase::kAtStop);
  EXPECT_EQ(InitialHydraulicMode(p, 5e5, 0.0).phase, HydraulicPhase::kFilling);
  EXPECT_EQ(InitialHydraulicMode(p, 0.0, 0.5e-3).phase, HydraulicPhase::kFilling);
  EXPECT_EQ(InitialHydraulicMode(p, 5e5, p.s_fill).phase, HydraulicPhase::kFilled);
  EXPECT_EQ(InitialHydraulicMode(p, 0.5e5, p.s_fill).phase, HydraulicPhase::kFilling);
  EXPECT_EQ(InitialHydraulicMode(p, 0.0, p.s_fill + 1e-4).phase, HydraulicPhase::kFilled);
}

TEST(Hydraulic, RootsPerMode) {
  const HydraulicParams p;
  double g[kHydraulicRoots];
  HydraulicRoots(p, Phase(HydraulicPhase::kFilling), 2e5, 1e-3, g);
  EXPECT_NEAR(g[kHydraulicRootFillEnd], 1e-3 - p.s_fill, 1e-18);
  EXPECT_EQ(g[kHydraulicRootNetForce], 1.0);
  EXPECT_EQ(g[kHydraulicRootStop], 1e-3);
  HydraulicRoots(p, Phase(HydraulicPhase::kFilling), 2e5, p.s_fill, g);
  EXPECT_EQ(g[kHydraulicRootFillEnd], 0.0);
  // Pressing: the contact root is the penetration, zero where F_n = k_pack δ is.
  HydraulicRoots(p, Phase(HydraulicPhase::kFilled), 2e5, p.s_fill + 1e-4, g);
  EXPECT_NEAR(g[kHydraulicRootFillEnd], 1e-4, 1e-18);
  EXPECT_EQ(g[kHydraulicRootNetForce], 1.0);
  EXPECT_EQ(g[kHydraulicRootStop], 1.0);
  HydraulicRoots(p, Phase(HydraulicPhase::kAtStop), 0.0, 0.0, g);
  EXPECT_EQ(g[kHydraulicRootNetForce], -p.F_return);
  EXPECT_EQ(g[kHydraulicRootFillEnd], 1.0);
  EXPECT_EQ(g[kHydraulicRootStop], 1.0);
}

TEST(Hydraulic, TransitionsAndStrokeSnapping) {
  const HydraulicParams p;
  double st = p.s_fill * (1.0 + 1e-10);
  HydraulicMode m = NextHydraulicMode(p, Phase(HydraulicPhase::kFilling), kHydraulicRootFillEnd,
                                      +1, 3e5, &st);
  EXPECT_EQ(m.phase, HydraulicPhase::kFilled);
  EXPECT_EQ(st, p.s_fill * (1.0 + 1e-10));  // no snap: F_n = k_pack δ is continuous
  m = NextHydraulicMode(p, m, kHydraulicRootFillEnd, -1, p.F_return / p.A_p, &st);
  EXPECT_EQ(m.phase, HydraulicPhase::kFilling);
  st = -1e-12;
  m = NextHydraulicMode(p, m, kHydraulicRootStop, -1, 0.0, &st);
  EXPECT_EQ(m.phase, HydraulicPhase::kAtStop);
  EXPECT_EQ(st, 0.0);
  m = NextHydraulicMode(p, m, kHydraulicRootNetForce, +1, p.F_return / p.A_p, &st);
  EXPECT_EQ(m.phase, HydraulicPhase::kFilling);
  // Crossings that cannot switch leave the mode alone.
  m = NextHydraulicMode(p, Phase(HydraulicPhase::kFilled), kHydraulicRootNetForce, +1, 3e5, &st);
  EXPECT_EQ(m.phase, HydraulicPhase::kFilled);
  m = NextHydraulicMode(p, Phase(HydraulicPhase::kFilling), kHydraulicRootFillEnd, -1, 3e5, &st);
  EXPECT_EQ(m.phase, HydraulicPhase::kFilling);
}

// Event-driven RK4 (bisection on the step): a 3 bar step from rest starts the piston when
// A_p p = F_return, fills the clearance and touches the pack at s_fill at the contact root;
// dropping the command to 0 lets the pack push the piston back (the contact root falls when
// F_n has come back to 0) and the piston returns to its stop. No switch steps F_n.
TEST(Hydraulic, FillCompletesAtSfillWithTheRootAndReleases) {
  const HydraulicParams p;
  double pc = 3e5;
  HydraulicMode m = InitialHydraulicMode(p, 0.0, 0.0);
  ASSERT_EQ(m.phase, HydraulicPhase::kAtStop);
  auto step = [&](const double* y, double h, double* out) {
    auto f = [&](const double* z, double* dz) {
      const HydraulicSignals<double> s = HydraulicDynamics(p, m, z[0], z[1], pc);
      dz[0] = s.p_dot;
      dz[1] = s.s_dot;
    };
    test_support::Rk4Step<2>(f, y, h, out);
  };
  struct Event { double t; int index; HydraulicPhase after; double p, s; };
  std::vector<Event> events;
  double y[2] = {0.0, 0.0}, t = 0.0;
  const double h = 1e-4;
  double max_dF = 0.0;
  while (t < 0.6) {
    if (t >= 0.3) pc = 0.0;
    const HydraulicMode m_before = m;
    const double h_now = (t < 0.3 && t + h > 0.3) ? 0.3 - t : h;
    double g0[kHydraulicRoots], g1[kHydraulicRoots], y1[2];
    HydraulicRoots(p, m, y[0], y[1], g0);
    step(y, h_now, y1);
    HydraulicRoots(p, m, y1[0], y1[1], g1);
    int hit = -1;
    for (int i = 0; i < kHydraulicRoots; ++i)
      if ((g0[i] < 0.0) != (g1[i] < 0.0) && g0[i] != 0.0) hit = i;
    double dt = h_now;
    if (hit >= 0) {
      double lo = 0.0, hi = h_now;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        double ym[2], gm[kHydraulicRoots];
        step(y, mid, ym);
        HydraulicRoots(p, m, ym[0], ym[1], gm);
        ((gm[hit] < 0.0) == (g0[hit] < 0.0) ? lo : hi) = mid;
      }
      dt = hi;
      step(y, dt, y1);
      const int dir = g0[hit] < 0.0 ? +1 : -1;
      m = NextHydraulicMode(p, m, hit, dir, y1[0], &y1[1]);
      events.push_back({t + dt, hit, m.phase, y1[0], y1[1]});
    }
    // F_n across a switch, at the same state in the old and the new mode (issue 20 §3).
    const double F0 = HydraulicDynamics(p, m_before, y1[0], y1[1], pc).F_n;
    const double F1 = HydraulicDynamics(p, m, y1[0], y1[1], pc).F_n;
    max_dF = std::max(max_dF, std::abs(F1 - F0));
    t += dt;
    y[0] = y1[0];
    y[1] = y1[1];
  }
  EXPECT_LT(max_dF, 1.0) << "largest F_n step at a mode switch";
  ASSERT_EQ(events.size(), 4u);
  // 1: the piston starts when the pressure beats the preload, at t = −τ ln(1 − p*/p_cmd).
  const double p_start = p.F_return / p.A_p;
  EXPECT_EQ(events[0].index, kHydraulicRootNetForce);
  EXPECT_EQ(events[0].after, HydraulicPhase::kFilling);
  EXPECT_NEAR(events[0].p, p_start, 1e-6 * p_start);
  EXPECT_NEAR(events[0].t, -p.tau_p * std::log(1.0 - p_start / 3e5), 1e-9);
  // 2: the piston touches the pack at s_fill.
  EXPECT_EQ(events[1].index, kHydraulicRootFillEnd);
  EXPECT_EQ(events[1].after, HydraulicPhase::kFilled);
  EXPECT_NEAR(events[1].s, p.s_fill, 1e-12);
  EXPECT_LT(events[1].t, 0.3);
  // 3: it leaves the pack when the penetration is back to 0, after the pressure has fallen
  // below the preload's (F_net < 0: the pack and the spring push it back).
  EXPECT_EQ(events[2].index, kHydraulicRootFillEnd);
  EXPECT_EQ(events[2].after, HydraulicPhase::kFilling);
  EXPECT_NEAR(events[2].s, p.s_fill, 1e-12);
  EXPECT_LT(events[2].p, p_start);
  // 4: back on the stop.
  EXPECT_EQ(events[3].index, kHydraulicRootStop);
  EXPECT_EQ(events[3].after, HydraulicPhase::kAtStop);
  EXPECT_EQ(events[3].s, 0.0);
}

template <typename T>
std::vector<T> Flatten(const HydraulicSignals<T>& s) {
  return {s.F_n, s.p_dot, s.s_dot, s.p_cmd, s.F_net};
}

TEST(Hydraulic, AutoDiffMatchesCentralDifferencesInEveryMode) {
  HydraulicParams p;
  p.k_return = 5e4;
  for (HydraulicPhase ph :
       {HydraulicPhase::kAtStop, HydraulicPhase::kFilling, HydraulicPhase::kFilled}) {
    const std::vector<double> x = {2.5e5, 0.8e-3, 6e5};
    std::vector<AD> xa;
    for (int i = 0; i < 3; ++i) xa.push_back(AD(x[i], 3, i));
    const std::vector<AD> ya = Flatten(HydraulicDynamics(p, Phase(ph), xa[0], xa[1], xa[2]));
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-6 * std::max(1e-3, std::abs(x[i]));
      std::vector<double> xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      const std::vector<double> yp = Flatten(HydraulicDynamics(p, Phase(ph), xp[0], xp[1], xp[2]));
      const std::vector<double> ym = Flatten(HydraulicDynamics(p, Phase(ph), xm[0], xm[1], xm[2]));
      for (std::size_t k = 0; k < ya.size(); ++k) {
        const double fd = (yp[k] - ym[k]) / (2.0 * h);
        const double tol = 1e-6 * std::max(1.0, std::abs(fd)) + 1e-14 * std::abs(yp[k]) / h;
        EXPECT_NEAR(ya[k].derivatives()(i), fd, tol)
            << "phase " << static_cast<int>(ph) << " signal " << k << " input " << i;
      }
    }
  }
}

void ExpectError(const HydraulicParams& p, const std::vector<std::string>& parts) {
  test_support::ExpectInputError([&] { p.Validate("hydraulic_actuators[0].hardware"); }, parts);
}

TEST(HydraulicValidate, Defaults) { EXPECT_NO_THROW(HydraulicParams().Validate("h")); }

TEST(HydraulicValidate, PistonTooWeakForTheReturnSpring) {
  HydraulicParams p;
  p.p_max = 0.5e5;  // 275 N < 500 N
  ExpectError(p, {"hydraulic_actuators[0].hardware", "A_p_m2 * p_max_bar", "F_return_N",
                  "never fill"});
  p = HydraulicParams();
  p.k_return = 1e7;  // 500 + 15000 N at s_fill > 8800 N
  ExpectError(p, {"k_return_N_per_m * s_fill_m"});
}

TEST(HydraulicValidate, ClutchErrorsNameTheNestedSection) {
  HydraulicParams p;
  p.clutch.mu_s = 0.05;
  ExpectError(p, {"hydraulic_actuators[0].hardware.clutch", "mu_s"});
}

}  // namespace
}  // namespace wedgeshift
