// The dual wedge of a stuck (held) clutch: its interface with the first plate in the creep
// form of MODEL.md §3 (core/clutch/creep.h). At rest it carries the share λ/N; a moving block
// meets the kinetic friction μ(ω_cr − θ̇_wb) R_cp F_n, which damps the ~10 Hz spring-pack mode
// that the fixed share left ringing (issue 11 §1). Checked here without the powertrain: the
// torque law against an independent creep solve, AD against central differences, the block's
// energy balance, and a step of the reaction that must settle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/actuator/dual_wedge.h"
#include "core/common/autodiff.h"
#include "tests/core/test_support/rk4.h"

namespace wedgeshift {
namespace {

DualWedgeMode Pushing(int W) {
  DualWedgeMode m;
  m.W = W;
  m.contact = true;
  m.pushing = true;
  return m;
}

// ω_cr with N μ(ω_cr) R_cp F_n = N · share, by bisection of eq 21 on its rising branch
// (independent of the Newton in core/clutch/creep.cc).
double CreepSlipByBisection(const ClutchParams& c, double share, double F_n) {
  const double m = std::abs(share) / (c.R_cp * F_n);
  double lo = 0.0, hi = 0.25;  // the rising branch of Table 1's law ends at 0.2516 rad/s
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (FrictionCoefficient(c, mid) < m ? lo : hi) = mid;
  }
  return std::copysign(0.5 * (lo + hi), share);
}

// CB1R holding 1st in scenario (a): Slope B, −2.5 A, the reaction drags the block onto the
// slope it works (share < 0 on W = −1 reinforces), F_n ≈ 1.6 kN, share ≈ 0.107 μ R_cp F_n.
struct HeldCase {
  int W = -1;
  double I = -2.5;
  double share = -18.4;  // N·m per interface, orientation · λ / N
};

// θ_wb where the block rests (θ̇ = 0, θ̈ = 0) on `share`: n K_t I + share = W lever k S_cp.
double RestAngle(const DualWedgeParams& p, const HeldCase& h) {
  const double F = (p.n * p.K_t * h.I + h.share) / (h.W * WedgeLever(p));
  return h.W * (p.S_wb0 + F / p.k_wp) / WedgeLever(p);
}

TEST(HeldWedge, AtRestTheInterfaceCarriesTheShare) {
  const DualWedgeParams p;
  for (int W : {+1, -1}) {
    HeldCase h;
    h.W = W;
    h.I = W * 2.5;
    h.share = W * 18.4;  // reinforcing on either slope
    const double th = RestAngle(p, h);
    const CreepLimit creep = CreepLimitOf(p.clutch);
    const HeldInterface<double> held{h.share, &creep};
    const DualWedgeSignals<double> s =
        DualWedgeDynamics(p, Pushing(W), th, 0.0, h.I, 0.0, &held);
    EXPECT_NEAR(s.T_fw, h.share, 1e-12);
    EXPECT_NEAR(s.F_n, 1625.0, 5.0);
    EXPECT_NEAR(s.theta_wb_ddot, 0.0, 1e-9) << "W=" << W;
  }
}

TEST(HeldWedge, MovingBlockMeetsKineticFrictionAtTheCreepSlip) {
  const DualWedgeParams p;
  const CreepLimit creep = CreepLimitOf(p.clutch);
  const double lever = WedgeLever(p);
  for (int W : {+1, -1}) {
    for (double rate : {0.05, -0.05, 0.3, -0.3}) {
      HeldCase h;
      h.W = W;
      h.I = W * 2.5;
      h.share = W * 18.4;
      const double th = RestAngle(p, h), thd = W * rate;
      const HeldInterface<double> held{h.share, &creep};
      const DualWedgeSignals<double> s =
          DualWedgeDynamics(p, Pushing(W), th, thd, h.I, 0.0, &held);
      const double F = p.k_wp * (lever * std::abs(th) - p.S_wb0) + p.c_wp * lever * W * thd;
      const double w_cr = CreepSlipByBisection(p.clutch, h.share, F);
      const double T_fw = FrictionCoefficient(p.clutch, w_cr - thd) * p.clutch.R_cp * F;
      EXPECT_NEAR(s.F_n, F, 1e-9);
      EXPECT_NEAR(s.T_fw, T_fw, 1e-9 * std::abs(T_fw)) << "W=" << W << " rate=" << rate;
      EXPECT_NEAR(s.theta_wb_ddot,
                  (p.n * p.K_t * h.I + T_fw - W * lever * F) / ReflectedInertia(p, true),
                  1e-9 * std::abs(s.theta_wb_ddot) + 1e-9);
      // The interface opposes the block's motion beyond the static share.
      EXPECT_LT((s.T_fw - h.share) * thd, 0.0);
    }
  }
}

// AD of the held dynamics (inputs θ_wb, θ̇_wb, I, ω_plate, share) against central
// differences, below the knee of the creep law and above it (core/clutch/creep.h).
TEST(HeldWedge, AutoDiffMatchesCentralDifferences) {
  const DualWedgeParams p;
  const CreepLimit creep = CreepLimitOf(p.clutch);
  for (int W : {+1, -1}) {
    for (double share : {W * 18.4, W * 21.0, W * 26.0, -W * 5.0}) {
      for (double thd : {0.0, 0.2, -0.1}) {
        HeldCase h;
        h.W = W;
        h.I = W * 2.5;
        h.share = W * 18.4;
        const std::vector<double> x = {RestAngle(p, h), thd, h.I, 1e-4, share};
        auto eval = [&](const auto& v) {
          using T = std::decay_t<decltype(v[0])>;
          const HeldInterface<T> held{v[4], &creep};
          const DualWedgeSignals<T> s = DualWedgeDynamics(p, Pushing(W), v[0], v[1], v[2], v[3],
                                                          &held);
          return std::vector<T>{s.theta_wb_ddot, s.T_fw, s.P_friction_on_block,
                                s.P_interface_loss};
        };
        std::vector<AD> xa;
        for (int i = 0; i < 5; ++i) xa.push_back(AD(x[i], 5, i));
        const std::vector<AD> ya = eval(xa);
        const std::vector<double> y = eval(x);
        for (int i = 0; i < 5; ++i) {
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
                << "W=" << W << " share=" << share << " thd=" << thd << ": d(out " << k
                << ")/d(in " << i << ")";
          }
        }
      }
    }
  }
}

// Fixed-step RK4 of the held block, y = (θ, θ̇, ∫P_motor, ∫T_fw θ̇, ∫c Ṡ², ∫P_worm), with the
// share a function of time.
struct HeldRun {
  std::vector<double> t, rate;
  double theta_end = 0, rate_end = 0;
  double work_in = 0, stored = 0, dissipated = 0, friction_work = 0;
};

template <class Share>
HeldRun RunHeld(const DualWedgeParams& p, int W, double I, double th0, const Share& share,
                double t_end, double h) {
  const CreepLimit creep = CreepLimitOf(p.clutch);
  double t = 0.0;
  auto f = [&](const double* y, double* dy) {
    const HeldInterface<double> held{share(t), &creep};
    const DualWedgeSignals<double> s = DualWedgeDynamics(p, Pushing(W), y[0], y[1], I, 0.0, &held);
    dy[0] = y[1];
    dy[1] = s.theta_wb_ddot;
    dy[2] = s.P_motor_mech;
    dy[3] = s.P_friction_on_block;
    dy[4] = s.P_spring_damping;
    dy[5] = s.P_worm_loss;
  };
  double y[6] = {th0, 0, 0, 0, 0, 0}, next[6];
  HeldRun r;
  const int steps = static_cast<int>(std::lround(t_end / h));
  for (int n = 0; n < steps; ++n) {
    t = (n + 0.5) * h;  // the share is constant within a step (steps straddle no jump)
    test_support::Rk4Step<6>(f, y, h, next);
    std::copy(next, next + 6, y);
    r.t.push_back((n + 1) * h);
    r.rate.push_back(y[1]);
  }
  r.theta_end = y[0];
  r.rate_end = y[1];
  r.work_in = y[2] + y[3] - y[5];
  r.stored = KineticEnergy(p, Pushing(W), y[1]) + SpringEnergy(p, y[0]) - SpringEnergy(p, th0);
  r.dissipated = y[4];
  r.friction_work = y[3];
  return r;
}

double PeakRate(const HeldRun& r, double t0, double t1) {
  double m = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= t0 && r.t[i] <= t1) m = std::max(m, std::abs(r.rate[i]));
  return m;
}

// A step of the reaction (CB1R's share 14 → 18.4 N·m at t = 0) from rest: the interface's
// damping μ'(ω_cr) R_cp F_n ≈ 65 N·m·s/rad is ~5× critical for the spring pack (k_wp lever²
// ≈ 404 N·m/rad, J ≈ 0.104 kg·m²), so the block creeps to its new rest angle without ringing
// (time constant ≈ 65/404 s), below the 0.05 rad/s of issue 11 from 0.1 s on. With the fixed
// share λ/N the only damping was c_wp (ζ ≈ 0.002): it rang at ~10 Hz for seconds.
TEST(HeldWedge, AStepOfReactionSettles) {
  const DualWedgeParams p;
  HeldCase before, after;
  before.share = -14.0;
  const double th0 = RestAngle(p, before), th1 = RestAngle(p, after);
  const HeldRun r = RunHeld(p, after.W, after.I, th0, [&](double) { return after.share; },
                            1.5, 5e-5);
  EXPECT_GT(PeakRate(r, 0.0, 0.05), 0.05);  // the step does excite the block
  EXPECT_LT(PeakRate(r, 0.1, 1.5), 0.05);   // settled 0.1 s later (issue 11's bound)
  // No ringing: after the first 0.05 s the block moves one way only, towards th1.
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] > 0.05) EXPECT_GE(r.rate[i] * (th1 - th0), 0.0) << "t " << r.t[i];
  EXPECT_LT(PeakRate(r, 0.75, 1.5), 0.02 * PeakRate(r, 0.0, 0.75));
  EXPECT_NEAR(r.theta_end, th1, 1e-3 * std::abs(th1 - th0));
}

// The block's energy balance with the held interface, and what the interface does: beyond the
// static share's work (share · Δθ) it only takes energy out of the moving block.
TEST(HeldWedge, EnergyBalanceAndTheInterfaceDissipates) {
  const DualWedgeParams p;
  HeldCase h;
  for (double share0 : {-14.0, -22.0}) {
    const double th0 = RestAngle(p, HeldCase{h.W, h.I, share0});
    const HeldRun r = RunHeld(p, h.W, h.I, th0, [&](double) { return h.share; }, 0.2, 2e-5);
    EXPECT_GT(std::abs(r.work_in), 1e-3);
    EXPECT_NEAR(r.work_in, r.stored + r.dissipated,
                1e-8 * (std::abs(r.work_in) + std::abs(r.stored)));
    const double static_work = h.share * (r.theta_end - th0);
    const double interface_loss = static_work - r.friction_work;
    EXPECT_GT(interface_loss, 0.0) << share0;
    // The interface, not c_wp, takes out most of the energy the step released.
    EXPECT_GT(interface_loss, 10.0 * r.dissipated) << share0;
  }
}

}  // namespace
}  // namespace wedgeshift
