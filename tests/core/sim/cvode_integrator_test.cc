// The CVODE adapter against closed-form solutions: accuracy, root location, state jumps at
// events, restarts at breakpoints and error reporting.
#include "core/sim/cvode_integrator.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace wedgeshift {
namespace {

// ẋ = −k x with k switching from 1 to 2 when x falls through 0.5 (a mode change at a root),
// and v̇ = b(t) with a piecewise-constant input b (a breakpoint at t = 1).
class SwitchingDecay : public OdeSystem {
 public:
  int size() const override { return 2; }
  void Rhs(double t, const double* x, double* f) override {
    f[0] = -k_ * x[0];
    f[1] = t < 1.0 ? 1.0 : -1.0;
  }
  void Jacobian(double, const double*, double* J) override {
    J[0] = -k_; J[1] = 0; J[2] = 0; J[3] = 0;
  }
  void StateScales(double* s) const override { s[0] = s[1] = 1.0; }
  int num_roots() const override { return 1; }
  void Roots(double, const double* x, double* g) override { g[0] = x[0] - 0.5; }
  bool OnRoots(double t, double* x, const int* dirs) override {
    root_time = t;
    root_dir = dirs[0];
    k_ = 2.0;
    if (jump) {  // once: x = 1 after the jump crosses 0.5 again later
      jump = false;
      x[0] *= 2.0;
      return true;
    }
    return false;
  }
  double k_ = 1.0;
  double root_time = -1;
  int root_dir = 0;
  bool jump = false;
};

TEST(CvodeIntegrator, LocatesRootAndSwitchesMode) {
  SwitchingDecay sys;
  std::vector<double> x{1.0, 0.0};
  SolverOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const SolverStats st = Integrate(sys, 0.0, 2.0, x, opt, 0.0, {1.0}, nullptr);
  const double tr = std::log(2.0);
  EXPECT_NEAR(sys.root_time, tr, 1e-8);
  EXPECT_EQ(sys.root_dir, -1);
  // After the root: x = 0.5 e^{−2(t − tr)}.
  EXPECT_NEAR(x[0], 0.5 * std::exp(-2.0 * (2.0 - tr)), 1e-8);
  // The ramp input reverses at the breakpoint t = 1: v(2) = 1 − 1 = 0.
  EXPECT_NEAR(x[1], 0.0, 1e-8);
  EXPECT_EQ(st.events, 1);
  EXPECT_EQ(st.restarts, 2);  // one event + one breakpoint
  EXPECT_GT(st.steps, 0);
  EXPECT_GT(st.jac_evals, 0);
}

TEST(CvodeIntegrator, StateJumpAtEventIsKept) {
  SwitchingDecay sys;
  sys.jump = true;
  std::vector<double> x{1.0, 0.0};
  SolverOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const SolverStats st = Integrate(sys, 0.0, 2.0, x, opt, 0.0, {}, nullptr);
  // Jump to 1 at tr = ln 2, decay with k = 2, cross 0.5 again at tr + ln2/2 (no jump).
  const double tr = std::log(2.0);
  EXPECT_NEAR(x[0], std::exp(-2.0 * (2.0 - tr)), 1e-8);
  EXPECT_EQ(st.events, 2);
}

TEST(CvodeIntegrator, SamplesOnAUniformGridIncludingTheEnd) {
  SwitchingDecay sys;
  std::vector<double> x{1.0, 0.0};
  std::vector<double> ts, xs;
  SolverOptions opt;
  opt.rtol = 1e-9;
  opt.atol = 1e-12;
  Integrate(sys, 0.0, 0.25, x, opt, 0.1, {}, [&](double t, const double* y) {
    ts.push_back(t);
    xs.push_back(y[0]);
  });
  ASSERT_EQ(ts.size(), 4u);  // 0, 0.1, 0.2 and the end 0.25
  EXPECT_NEAR(ts[1], 0.1, 1e-12);
  EXPECT_NEAR(ts[3], 0.25, 1e-12);
  for (std::size_t i = 0; i < ts.size(); ++i) EXPECT_NEAR(xs[i], std::exp(-ts[i]), 1e-7);
}

class Throwing : public SwitchingDecay {
 public:
  void Rhs(double t, const double* x, double* f) override {
    if (t > 0.5) throw InputError("table lookup failed");
    SwitchingDecay::Rhs(t, x, f);
  }
};

TEST(CvodeIntegrator, ExceptionInRhsBecomesSimulationErrorWithItsMessage) {
  Throwing sys;
  std::vector<double> x{1.0, 0.0};
  try {
    Integrate(sys, 0.0, 2.0, x, SolverOptions{}, 0.0, {}, nullptr);
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("table lookup failed"), std::string::npos) << e.what();
  }
}

TEST(CvodeIntegrator, StepBudgetIsReported) {
  SwitchingDecay sys;
  std::vector<double> x{1.0, 0.0};
  SolverOptions opt;
  opt.max_steps = 10;
  opt.rtol = 1e-12;
  opt.atol = 1e-14;
  EXPECT_THROW(Integrate(sys, 0.0, 100.0, x, opt, 0.0, {}, nullptr), SimulationError);
}

// v̇ = u(t) with u piecewise linear (0 → 1 on [0, 1], then 1 − (t − 1)): a kink at t = 1, and
// a root function of t alone, t − t_r (a timer whose OnRoots changes nothing, or, with
// `switches`, halves the input: a jump of the right-hand side).
class KinkedRamp : public OdeSystem {
 public:
  int size() const override { return 1; }
  double u(double t) const { return gain_ * (t < 1.0 ? t : 1.0 - (t - 1.0)); }
  void Rhs(double t, const double*, double* f) override { f[0] = u(t); }
  void Jacobian(double, const double*, double* J) override { J[0] = 0.0; }
  void StateScales(double* s) const override { s[0] = 1.0; }
  int num_roots() const override { return 1; }
  void Roots(double t, const double*, double* g) override { g[0] = t - t_root; }
  bool OnRoots(double t, double*, const int*) override {
    roots_at.push_back(t);
    if (switches) gain_ = 0.5;
    return false;
  }
  bool InputsContinuousInTime() const override { return continuous; }
  // v(t) for the default input (no switch): t²/2 up to 1, then 1/2 + (t − 1) − (t − 1)²/2.
  static double Exact(double t) {
    return t < 1.0 ? 0.5 * t * t : 0.5 + (t - 1.0) - 0.5 * (t - 1.0) * (t - 1.0);
  }
  double t_root = 0.5;
  bool switches = false, continuous = true;
  std::vector<double> roots_at;
  double gain_ = 1.0;
};

TEST(CvodeIntegrator, AKinkAndANoOpRootAreStopsThatKeepTheHistory) {
  SolverOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.restart_at_kinks = false;  // the continuation under test (the default restarts)
  KinkedRamp sys;
  std::vector<double> x{0.0};
  const SolverStats st = Integrate(sys, 0.0, 2.0, x, opt, 0.0, {1.0}, nullptr);
  EXPECT_NEAR(x[0], KinkedRamp::Exact(2.0), 1e-8);
  EXPECT_EQ(st.events, 1);
  EXPECT_EQ(st.restarts, 0);
  EXPECT_EQ(st.continued, 2);  // the root at 0.5 and the kink at 1
  // The same run with the old behaviour: the same answer, a restart at each.
  opt.restart_at_kinks = true;
  KinkedRamp again;
  std::vector<double> y{0.0};
  const SolverStats st2 = Integrate(again, 0.0, 2.0, y, opt, 0.0, {1.0}, nullptr);
  EXPECT_NEAR(y[0], KinkedRamp::Exact(2.0), 1e-8);
  EXPECT_EQ(st2.restarts, 2);
  EXPECT_EQ(st2.continued, 0);
  // A model that does not declare its inputs continuous restarts everywhere.
  KinkedRamp opaque;
  opaque.continuous = false;
  opt.restart_at_kinks = false;
  std::vector<double> z{0.0};
  EXPECT_EQ(Integrate(opaque, 0.0, 2.0, z, opt, 0.0, {1.0}, nullptr).restarts, 2);
}

TEST(CvodeIntegrator, ASwitchThatMakesTheRightHandSideJumpRestarts) {
  SolverOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  KinkedRamp sys;
  sys.switches = true;  // u halves at the root t = 0.5
  std::vector<double> x{0.0};
  const SolverStats st = Integrate(sys, 0.0, 0.8, x, opt, 0.0, {}, nullptr);
  EXPECT_EQ(st.restarts, 1);
  EXPECT_EQ(st.continued, 0);
  EXPECT_NEAR(x[0], 0.125 + 0.25 * (0.8 * 0.8 - 0.25), 1e-8);
}

// Issue 20 §5: a root, a breakpoint and the end at one instant within rounding (0.01 + 0.1
// against 0.11 and 0.1 + 0.01): the run completes, with the root handled once.
TEST(CvodeIntegrator, ARootOnAStopWithinRoundingIsThatStop) {
  for (double t_end : {0.11, 0.1 + 0.01, 0.01 + 0.1, 0.2}) {
    for (bool restart : {false, true}) {
      KinkedRamp sys;
      sys.t_root = 0.01 + 0.1;
      SolverOptions opt;
      opt.restart_at_kinks = restart;
      std::vector<double> x{0.0};
      EXPECT_NO_THROW(Integrate(sys, 0.0, t_end, x, opt, 1e-3, {0.1 + 0.01, 0.11}, nullptr))
          << "t_end " << t_end;
      EXPECT_LE(sys.roots_at.size(), 1u);
      EXPECT_NEAR(x[0], KinkedRamp::Exact(t_end), 1e-6);
    }
  }
}

}  // namespace
}  // namespace wedgeshift
