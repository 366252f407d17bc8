// Issue 11 §2: solver.max_steps is the step budget of the whole run (all CVode calls between
// samples, events and breakpoints together), its message names the key and the time reached,
// and a failed run still returns its counters and the state at that time.
#include <cmath>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/sim/cvode_integrator.h"

namespace wedgeshift {
namespace {

// ẋ = −x, with a breakpoint every 0.5 s (restarts) and a root at x = 0.5 (an event).
class Decay : public OdeSystem {
 public:
  int size() const override { return 1; }
  void Rhs(double, const double* x, double* f) override { f[0] = -x[0]; }
  void Jacobian(double, const double*, double* J) override { J[0] = -1.0; }
  void StateScales(double* s) const override { s[0] = 1.0; }
  int num_roots() const override { return 1; }
  void Roots(double, const double* x, double* g) override { g[0] = x[0] - 0.5; }
  bool OnRoots(double, double*, const int*) override { return false; }
};

SolverOptions Tight(int max_steps) {
  SolverOptions o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.max_step = 1e-3;  // many steps in every sample interval
  o.max_steps = max_steps;
  return o;
}

const std::vector<double> kBreakpoints = {0.5, 1.0, 1.5};

// The time in "... used up at t = <t> s ...".
double TimeInMessage(const std::string& msg) {
  const std::size_t at = msg.find("at t = ");
  EXPECT_NE(at, std::string::npos) << msg;
  return std::strtod(msg.c_str() + at + 7, nullptr);
}

TEST(RunBudget, IsTheBudgetOfTheWholeRun) {
  // Unbounded: how many steps the run takes over its 200 sample intervals and 4 restarts.
  Decay sys;
  std::vector<double> x{1.0};
  const SolverStats full = Integrate(sys, 0.0, 2.0, x, Tight(100000000), 0.01, kBreakpoints, nullptr);
  ASSERT_GT(full.steps, 1500);
  ASSERT_GE(full.restarts, 4);

  // Exactly that budget is enough...
  x = {1.0};
  EXPECT_NO_THROW(Integrate(sys, 0.0, 2.0, x, Tight(full.steps), 0.01, kBreakpoints, nullptr));
  // ... one step less is not, although every sample interval needs far fewer steps than it.
  x = {1.0};
  SolverStats st;
  try {
    Integrate(sys, 0.0, 2.0, x, Tight(full.steps - 1), 0.01, kBreakpoints, nullptr, &st);
    FAIL() << "expected the step budget to trip";
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("solver.max_steps = " + std::to_string(full.steps - 1)), std::string::npos)
        << msg;
    EXPECT_EQ(msg.find("mxstep"), std::string::npos) << msg;  // ours, not CVODE's
    EXPECT_EQ(st.steps, full.steps - 1);  // the counters of the failed run
    EXPECT_GT(st.rhs_evals, st.steps);
    EXPECT_GE(st.restarts, 4);
    // The time reached is near the end, and x is the state there: e^{−t}.
    const double t = TimeInMessage(msg);
    EXPECT_GT(t, 1.9);
    EXPECT_LT(t, 2.0);
    EXPECT_NEAR(x[0], std::exp(-t), 1e-6);
  }
}

TEST(RunBudget, TripsInsideOneLongInterval) {
  // No sampling, no breakpoints: one CVode call; 300 steps of at most 1 ms end before 0.3 s
  // (the first steps are shorter).
  Decay sys;
  std::vector<double> x{1.0};
  SolverStats st;
  try {
    Integrate(sys, 0.0, 2.0, x, Tight(300), 0.0, {}, nullptr, &st);
    FAIL() << "expected the step budget to trip";
  } catch (const SimulationError& e) {
    const double t = TimeInMessage(e.what());
    EXPECT_LE(t, 0.3 + 1e-12) << e.what();
    EXPECT_GT(t, 0.25) << e.what();
    EXPECT_NE(std::string(e.what()).find("t_end_s = 2 s"), std::string::npos) << e.what();
    EXPECT_EQ(st.steps, 300);
    EXPECT_NEAR(x[0], std::exp(-t), 1e-6);
  }
}

TEST(RunBudget, AnObserverThatThrowsStopsTheRunWithItsCounters) {
  Decay sys;
  std::vector<double> x{1.0};
  SolverStats st;
  int rows = 0;
  EXPECT_THROW(Integrate(sys, 0.0, 2.0, x, Tight(100000000), 0.01, kBreakpoints,
                         [&](double t, const double*) {
                           ++rows;
                           if (t > 1.0) throw InputError("disk full");
                         },
                         &st),
               InputError);  // unchanged: the caller knows what its observer throws
  EXPECT_EQ(rows, 102);      // 0, 0.01, ..., 1.01
  EXPECT_GT(st.steps, 0);
  EXPECT_NEAR(x[0], std::exp(-1.01), 1e-6);
}

}  // namespace
}  // namespace wedgeshift
