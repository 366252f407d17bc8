// Forward sensitivities through events against closed forms (issue 7): a ball bouncing with
// restitution (impact times and post-impact velocity vs g, e, h0) and two inertias joined by
// a clutch that locks under constant torque (lock time, final speed and friction work vs μ,
// J1, J2, T). Both use the production integrator (core/sim/sensitivity_integrator.h) and
// the same Par<T> seeding the simulator models use.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/parameter_seed.h"
#include "core/sim/autodiff_system.h"
#include "core/sim/sensitivity_integrator.h"
#include "core/sim/sensitivity_system.h"
#include "tests/core/test_support/tight_solver.h"

namespace wedgeshift {
namespace {

using test_support::Tight;

// ---- Bouncing ball: ḣ = v, v̇ = −g; at h = 0 falling, v⁺ = −e v⁻. --------------------------
struct BallParams {
  double g = 9.81, e = 0.8, h0 = 1.0;
};

class Ball : public AutoDiffOdeSystem<Ball, SensitivitySystem> {
 public:
  explicit Ball(const BallParams& p) : p_(p) {}
  int size() const override { return 2; }
  template <typename T>
  void Eval(double, const T* x, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = 0.0 * x[0] - Par<T>(p_.g);
  }
  void StateScales(double* s) const override { s[0] = s[1] = 1.0; }
  int num_roots() const override { return 1; }
  void Roots(double, const double* x, double* g) override { g[0] = x[0]; }
  bool OnRoots(double t, double* x, const int* dirs) override { return Reset(t, x, dirs); }
  void RhsAD(double t, const SensAD* x, SensAD* xdot) override { Eval<SensAD>(t, x, xdot); }
  void RootsAD(double, const SensAD* x, SensAD* g) override { g[0] = x[0]; }
  void OnRootsAD(double t, SensAD* x, const int* dirs) override { Reset(t, x, dirs); }
  std::vector<SensAD> BreakpointsAD() const override { return {}; }
  std::vector<SensAD> InitialStateAD() const override { return {Par<SensAD>(p_.h0), SensAD(0.0)}; }

 private:
  template <typename T>
  bool Reset(double, T* x, const int* dirs) {
    if (dirs[0] >= 0) return false;  // only the falling crossing is an impact
    x[1] = -Par<T>(p_.e) * x[1];
    return true;
  }
  const BallParams& p_;
};

struct BallRun {
  std::vector<double> x, S;
  std::vector<double> tau;
  std::vector<std::vector<double>> dtau;
};

BallRun RunBall(BallParams& p, double t_end) {
  Ball ball(p);
  BallRun r;
  r.x = {p.h0, 0.0};
  const std::vector<const double*> params{&p.g, &p.e, &p.h0};
  IntegrateSensitivities(ball, params, {p.g, p.e, p.h0}, 0.0, t_end, r.x, r.S, Tight(), 0.0,
                         nullptr, [&](double t, const int* dirs, const std::vector<double>& dt, const double*,
                             const double*) {
                           if (dirs[0] < 0) {
                             r.tau.push_back(t);
                             r.dtau.push_back(dt);
                           }
                         });
  return r;
}

TEST(SensitivityAnalytic, BouncingBallImpactTimesAndVelocity) {
  BallParams p;
  const double g = p.g, e = p.e, h0 = p.h0;
  const double t1 = std::sqrt(2 * h0 / g);       // first impact
  const double t2 = t1 * (1 + 2 * e);            // second impact
  const double t_end = 0.5 * (t2 + t1 * (1 + 2 * e + 2 * e * e));  // between 2nd and 3rd
  BallRun r = RunBall(p, t_end);
  ASSERT_EQ(r.tau.size(), 2u);
  EXPECT_NEAR(r.tau[0], t1, 1e-9);
  EXPECT_NEAR(r.tau[1], t2, 1e-9);
  // dτ1/d(g, e, h0) and dτ2/d(g, e, h0).
  const double dt1[3] = {-t1 / (2 * g), 0.0, t1 / (2 * h0)};
  const double dt2[3] = {-t2 / (2 * g), 2 * t1, t2 / (2 * h0)};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(r.dtau[0][k], dt1[k], 1e-7 * (1 + std::abs(dt1[k]))) << "dτ1, k=" << k;
    EXPECT_NEAR(r.dtau[1][k], dt2[k], 1e-7 * (1 + std::abs(dt2[k]))) << "dτ2, k=" << k;
  }
  // After the second impact: v⁺ = e² √(2 g h0), v(t) = v⁺ − g (t − τ2), h = v⁺ (t−τ2) − g/2 (t−τ2)².
  const double V = std::sqrt(2 * g * h0);
  const double vp = e * e * V;
  const double dvp[3] = {vp / (2 * g), 2 * e * V, vp / (2 * h0)};
  const double dt = t_end - t2;
  EXPECT_NEAR(r.x[1], vp - g * dt, 1e-8);
  EXPECT_NEAR(r.x[0], vp * dt - 0.5 * g * dt * dt, 1e-8);
  const double dg[3] = {1.0, 0.0, 0.0};
  for (int k = 0; k < 3; ++k) {
    const double dv = dvp[k] - dg[k] * dt + g * dt2[k];
    const double dh = dvp[k] * dt - vp * dt2[k] - 0.5 * dg[k] * dt * dt + g * dt * dt2[k];
    EXPECT_NEAR(r.S[k * 2 + 1], dv, 1e-7 * (1 + std::abs(dv))) << "dv/dp, k=" << k;
    EXPECT_NEAR(r.S[k * 2 + 0], dh, 1e-7 * (1 + std::abs(dh))) << "dh/dp, k=" << k;
  }
}

// ---- Two inertias and a clutch: J1 ω̇1 = T − μF, J2 ω̇2 = μF while slipping; lock at
// ω1 = ω2 with the momentum-conserving projection, then (J1 + J2) ω̇ = T. Quadrature: the
// friction work ∫ μF (ω1 − ω2) dt. -----------------------------------------------------------
struct ClutchPairParams {
  double mu = 0.3, F = 100.0, J1 = 0.2, J2 = 0.5, T = 5.0, w10 = 20.0;
};

class ClutchPair : public AutoDiffOdeSystem<ClutchPair, SensitivitySystem> {
 public:
  explicit ClutchPair(const ClutchPairParams& p) : p_(p) {}
  int size() const override { return 3; }
  int num_quadratures() const override { return 1; }
  template <typename T>
  void Eval(double, const T* x, T* xdot) const {
    const auto J1 = Par<T>(p_.J1), J2 = Par<T>(p_.J2), Tq = Par<T>(p_.T);
    if (locked_) {
      xdot[0] = Tq / (J1 + J2) + 0.0 * x[0];
      xdot[1] = xdot[0];
      xdot[2] = 0.0 * x[0];
    } else {
      // The parameter type (double in the Jacobian pass, SensAD with sensitivities), not auto:
      // auto would keep an AutoDiff product expression whose operands die here (ASan).
      const decltype(Par<T>(p_.mu)) Tc = Par<T>(p_.mu) * Par<T>(p_.F);
      xdot[0] = (Tq - Tc) / J1 + 0.0 * x[0];
      xdot[1] = Tc / J2 + 0.0 * x[1];
      xdot[2] = Tc * (x[0] - x[1]);
    }
  }
  void StateScales(double* s) const override { s[0] = s[1] = s[2] = 1.0; }
  int num_roots() const override { return 1; }
  void Roots(double, const double* x, double* g) override { g[0] = locked_ ? 1.0 : x[0] - x[1]; }
  bool OnRoots(double t, double* x, const int* dirs) override { return Lock(t, x, dirs); }
  void RhsAD(double t, const SensAD* x, SensAD* xdot) override { Eval<SensAD>(t, x, xdot); }
  void RootsAD(double, const SensAD* x, SensAD* g) override {
    g[0] = locked_ ? SensAD(1.0) : SensAD(x[0] - x[1]);
  }
  void OnRootsAD(double t, SensAD* x, const int* dirs) override { Lock(t, x, dirs); }
  std::vector<SensAD> BreakpointsAD() const override { return {}; }
  std::vector<SensAD> InitialStateAD() const override { return {Par<SensAD>(p_.w10), SensAD(0.0), SensAD(0.0)}; }
  bool locked() const { return locked_; }

 private:
  // Momentum-conserving projection onto ω1 = ω2 (identity in value at the lock, not in R_x).
  template <typename T>
  bool Lock(double, T* x, const int* dirs) {
    if (locked_ || dirs[0] >= 0) return false;
    const auto J1 = Par<T>(p_.J1), J2 = Par<T>(p_.J2);
    const T w = (J1 * x[0] + J2 * x[1]) / (J1 + J2);
    x[0] = w;
    x[1] = w;
    locked_ = true;
    return true;
  }
  const ClutchPairParams& p_;
  bool locked_ = false;
};

TEST(SensitivityAnalytic, ClutchLockTimeFinalSpeedAndWorkVsMuInertiasTorque) {
  ClutchPairParams p;
  ClutchPair model(p);
  std::vector<double> x{p.w10, 0.0, 0.0}, S;
  const std::vector<const double*> params{&p.mu, &p.J1, &p.J2, &p.T};
  double tau = -1;
  std::vector<double> dtau;
  const double t_f = 1.0;
  IntegrateSensitivities(model, params, {p.mu, p.J1, p.J2, p.T}, 0.0, t_f, x, S, Tight(), 0.0,
                         nullptr, [&](double t, const int*, const std::vector<double>& d, const double*,
                             const double*) {
                           tau = t;
                           dtau = d;
                         });
  ASSERT_TRUE(model.locked());
  const double Tc = p.mu * p.F, s0 = p.w10;
  const double a = Tc * (1 / p.J1 + 1 / p.J2) - p.T / p.J1;  // slip deceleration
  const double tau_x = s0 / a;
  const double wl = Tc * tau_x / p.J2, Js = p.J1 + p.J2;
  const double wf = wl + p.T * (t_f - tau_x) / Js;
  const double W = Tc * s0 * s0 / (2 * a);
  EXPECT_NEAR(tau, tau_x, 1e-9);
  EXPECT_NEAR(x[0], wf, 1e-8);
  EXPECT_NEAR(x[1], wf, 1e-8);
  EXPECT_NEAR(x[2], W, 1e-7);
  // Closed-form derivatives, parameters (μ, J1, J2, T).
  const double dTc[4] = {p.F, 0, 0, 0};
  const double dJ1[4] = {0, 1, 0, 0}, dJ2[4] = {0, 0, 1, 0}, dT[4] = {0, 0, 0, 1};
  for (int k = 0; k < 4; ++k) {
    const double da = dTc[k] * (1 / p.J1 + 1 / p.J2) - Tc * dJ1[k] / (p.J1 * p.J1) -
                      Tc * dJ2[k] / (p.J2 * p.J2) - dT[k] / p.J1 + p.T * dJ1[k] / (p.J1 * p.J1);
    const double dtau_x = -s0 / (a * a) * da;
    const double dwl = (dTc[k] * tau_x + Tc * dtau_x) / p.J2 - Tc * tau_x * dJ2[k] / (p.J2 * p.J2);
    const double dwf = dwl + (dT[k] * (t_f - tau_x) - p.T * dtau_x) / Js -
                       p.T * (t_f - tau_x) * (dJ1[k] + dJ2[k]) / (Js * Js);
    const double dW = dTc[k] * s0 * s0 / (2 * a) - Tc * s0 * s0 / (2 * a * a) * da;
    EXPECT_NEAR(dtau[k], dtau_x, 1e-7 * (1 + std::abs(dtau_x))) << "dτ/dp, k=" << k;
    EXPECT_NEAR(S[k * 3 + 0], dwf, 1e-7 * (1 + std::abs(dwf))) << "dω1/dp, k=" << k;
    EXPECT_NEAR(S[k * 3 + 1], dwf, 1e-7 * (1 + std::abs(dwf))) << "dω2/dp, k=" << k;
    EXPECT_NEAR(S[k * 3 + 2], dW, 1e-6 * (1 + std::abs(dW))) << "dW/dp, k=" << k;
  }
}

// Without the (R_x f⁻ − f⁺) dτ/dp term the lock-time dependence would be lost: the identity
// in value is not the identity for the sensitivities. Guard: the jump matters here.
TEST(SensitivityAnalytic, ClutchLockJumpTermIsNotNegligible) {
  ClutchPairParams p;
  const double Tc = p.mu * p.F;
  const double a = Tc * (1 / p.J1 + 1 / p.J2) - p.T / p.J1;
  const double f1 = (p.T - Tc) / p.J1, fp = p.T / (p.J1 + p.J2);
  // dτ/dμ ≠ 0 and f⁻ ≠ f⁺ for ω1: the term is a visible part of dω1/dμ.
  EXPECT_GT(std::abs((f1 - fp) * (-p.w10 / (a * a)) * p.F * (1 / p.J1 + 1 / p.J2)), 1.0);
}

// ---- A step input at a knot time that is a parameter: ẋ = u(t), u = a before τ and b after
// (a command that steps at a breakpoint), x(0) = 0. x(T) = a τ + b (T − τ), so
// ∂x/∂a = τ, ∂x/∂b = T − τ, ∂x/∂τ = a − b. The RHS does not read τ: the whole ∂x/∂τ is the
// breakpoint's jump term (f⁻ − f⁺) dτ/dp, which must use the knot's derivative for ITS
// parameter (issue 21 §6: dτ/dp_k taken for parameter 0 went unnoticed). τ is the last of
// three parameters, so a derivative read for any other index is 0 and the test fails.
struct StepParams {
  double a = 2.0, b = -3.0, tau = 0.4;
};

class StepAtKnot : public AutoDiffOdeSystem<StepAtKnot, SensitivitySystem> {
 public:
  explicit StepAtKnot(const StepParams& p) : p_(p) {}
  int size() const override { return 1; }
  template <typename T>
  void Eval(double, const T* x, T* xdot) const {
    xdot[0] = (after_ ? Par<T>(p_.b) : Par<T>(p_.a)) + 0.0 * x[0];
  }
  void StateScales(double* s) const override { s[0] = 1.0; }
  int num_roots() const override { return 0; }
  void Roots(double, const double*, double*) override {}
  bool OnRoots(double, double*, const int*) override { return false; }
  void OnBreakpoint(double, const double*) override { after_ = true; }
  void RhsAD(double t, const SensAD* x, SensAD* xdot) override { Eval<SensAD>(t, x, xdot); }
  void RootsAD(double, const SensAD*, SensAD*) override {}
  void OnRootsAD(double, SensAD*, const int*) override {}
  std::vector<SensAD> BreakpointsAD() const override { return {Par<SensAD>(p_.tau)}; }
  std::vector<SensAD> InitialStateAD() const override { return {SensAD(0.0)}; }

 private:
  const StepParams& p_;
  bool after_ = false;
};

TEST(SensitivityAnalytic, StepAtAMovingKnotTimeGivesItsOwnDerivative) {
  StepParams p;
  StepAtKnot model(p);
  std::vector<double> x{0.0}, S;
  const std::vector<const double*> params{&p.a, &p.b, &p.tau};
  const double t_f = 1.0;
  IntegrateSensitivities(model, params, {p.a, p.b, p.tau}, 0.0, t_f, x, S, Tight(), 0.0, nullptr, nullptr);
  EXPECT_NEAR(x[0], p.a * p.tau + p.b * (t_f - p.tau), 1e-10);
  ASSERT_EQ(S.size(), 3u);
  EXPECT_NEAR(S[0], p.tau, 1e-9) << "dx/da";
  EXPECT_NEAR(S[1], t_f - p.tau, 1e-9) << "dx/db";
  EXPECT_NEAR(S[2], p.a - p.b, 1e-9) << "dx/dtau: the breakpoint's jump term";
}

}  // namespace
}  // namespace wedgeshift
