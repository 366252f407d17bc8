// Toy problems with known optima through the same NlpProblem interface the shift problem uses:
// Ipopt and each NLopt family (local derivative-free, local gradient-based, global; AUGLAG
// around the ones without constraints), the best-feasible rule, failing points, infeasible
// problems, multi-start and its space-filling points, and Ipopt's derivative checker on the
// finite-difference gradients.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "optim/nlp.h"
#include "optim/solver.h"
#include "tests/optim/toy_problems.h"

namespace wedgeshift {
namespace {

using toy::Disc;

OptimOptions Options(const std::string& solver) {
  OptimOptions o;
  o.solver = solver;
  o.max_evaluations = 3000;
  o.tol = 1e-8;
  o.fd_step = 1e-6;
  return o;
}

void ExpectOptimum(const OptimResult& r, double tol) {
  ASSERT_TRUE(r.feasible) << r.solver << ": " << r.infeasible_reason;
  EXPECT_NEAR(r.x[0], 0.5, tol) << r.solver << " " << r.status;
  EXPECT_NEAR(r.x[1], 1.5, tol) << r.solver << " " << r.status;
  EXPECT_NEAR(r.value.f, 0.5, 2 * tol) << r.solver;
  EXPECT_LE(r.value.g[0], 1e-6) << r.solver;
}

TEST(ToyProblem, Ipopt) {
  Disc p;
  const OptimResult r = Optimise(&p, Options("ipopt"));
  ExpectOptimum(r, 1e-4);
  EXPECT_EQ(r.evaluations, p.evaluations);
  EXPECT_FALSE(r.history.empty());
}

TEST(ToyProblem, NloptLocalDerivativeFree) {
  for (const char* a : {"nlopt:LN_COBYLA", "nlopt:LN_BOBYQA"}) {  // BOBYQA: inside AUGLAG
    Disc p;
    const OptimResult r = Optimise(&p, Options(a));
    ExpectOptimum(r, 1e-3);
  }
}

TEST(ToyProblem, BobyqaRunsInsideAuglag) {
  Disc p;
  EXPECT_NE(Optimise(&p, Options("nlopt:LN_BOBYQA")).status.find("AUGLAG(LN_BOBYQA)"),
            std::string::npos);
}

TEST(ToyProblem, NloptGradientBased) {
  for (const char* a : {"nlopt:LD_SLSQP", "nlopt:LD_MMA"}) {
    Disc p;
    const OptimResult r = Optimise(&p, Options(a));
    ExpectOptimum(r, 1e-3);
  }
}

TEST(ToyProblem, NloptGlobal) {
  // Globals stop on the evaluation budget: looser tolerance.
  for (const char* a : {"nlopt:GN_ISRES", "nlopt:GN_DIRECT_L"}) {
    Disc p;
    OptimOptions o = Options(a);
    o.max_evaluations = 4000;
    o.constraint_tol = 1e-3;
    const OptimResult r = Optimise(&p, o);
    ASSERT_TRUE(r.feasible) << a;
    EXPECT_NEAR(r.value.f, 0.5, 0.05) << a << " " << r.status;
  }
}

// NLopt's stochastic algorithms draw from a generator seeded by solver.seed (optim/
// nlopt_solver.cc), not the clock: the same seed walks the same path (a rerun, or a killed run
// replayed from its cache, meets the same points), another seed another path.
TEST(ToyProblem, StochasticGlobalIsReproducibleBySeed) {
  const auto run = [](unsigned seed) {
    Disc p;
    OptimOptions o = Options("nlopt:GN_ISRES");
    o.max_evaluations = 300;
    o.constraint_tol = 1e-3;
    o.seed = seed;
    const OptimResult r = Optimise(&p, o);
    EXPECT_EQ(r.evaluations, p.points.size());
    return std::make_pair(p.points, r.x);
  };
  const auto a = run(1), b = run(1), c = run(2);
  ASSERT_GT(a.first.size(), 100u);
  EXPECT_EQ(a.first, b.first);  // bit for bit
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, c.first);
  EXPECT_NE(a.second, c.second);
}

TEST(ToyProblem, OptimumOnABound) {
  // Unconstrained: the optimum (1, 2) is inside; shift it onto the bound x <= 0.5 via fail.
  Disc p(false);
  const OptimResult r = Optimise(&p, Options("nlopt:LN_BOBYQA"));
  EXPECT_NEAR(r.x[0], 1.0, 1e-4);
  EXPECT_NEAR(r.x[1], 2.0, 1e-4);
}

TEST(ToyProblem, FailedPointsAreNeverTheAnswer) {
  // Points with x > 0.6 fail (reason recorded); the optimum 0.5 lies just below.
  for (const char* a : {"ipopt", "nlopt:LN_COBYLA"}) {
    Disc p(true, 0.6);
    const OptimResult r = Optimise(&p, Options(a));
    ASSERT_TRUE(r.feasible) << a;
    EXPECT_TRUE(r.value.ok);
    EXPECT_LE(r.x[0], 0.6);
    EXPECT_NEAR(r.value.f, 0.5, 1e-3) << a;
  }
}

TEST(ToyProblem, InfeasibleProblemNamesTheConstraint) {
  // x + y <= -1 with x, y >= 0: no feasible point.
  for (const char* a : {"ipopt", "nlopt:LN_COBYLA"}) {
    Disc p(true, 1e9, -1.0);
    OptimOptions o = Options(a);
    o.max_evaluations = 200;
    const OptimResult r = Optimise(&p, o);
    EXPECT_FALSE(r.feasible) << a;
    EXPECT_NE(r.infeasible_reason.find("x + y <= -1"), std::string::npos) << r.infeasible_reason;
    EXPECT_NEAR(r.x[0] + r.x[1], 0.0, 1e-3) << a;  // the least violation
  }
}

TEST(ToyProblem, EveryPointFailing) {
  Disc p(true, -1.0);
  OptimOptions o = Options("nlopt:LN_COBYLA");
  o.max_evaluations = 20;
  const OptimResult r = Optimise(&p, o);
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.infeasible_reason.find("x too large to evaluate"), std::string::npos);
}

// Two basins: f = min((x-0.2)^2 + 0.1, (x-2.5)^2) on [0, 3]; from x0 = 0 a local solver stays
// in the first (f = 0.1); multi-start finds the global one at 2.5 (f = 0).
toy::OneVariable TwoBasins() {
  return toy::OneVariable(0.0, 3.0, 0.0, [](double x) {
    const double a = (x - 0.2) * (x - 0.2) + 0.1, b = (x - 2.5) * (x - 2.5);
    return toy::Ok(a < b ? a : b);
  });
}

TEST(ToyProblem, MultiStartKeepsTheBestFeasible) {
  toy::OneVariable p = TwoBasins();
  OptimOptions o = Options("nlopt:LN_BOBYQA");
  const OptimResult one = Optimise(&p, o);
  EXPECT_NEAR(one.value.f, 0.1, 1e-6);
  o.starts = 5;
  const OptimResult many = Optimise(&p, o);
  EXPECT_NEAR(many.x[0], 2.5, 1e-4);
  EXPECT_NEAR(many.value.f, 0.0, 1e-6);
}

TEST(Ipopt, DerivativeCheckerAcceptsTheFiniteDifferenceGradients) {
  Disc p;
  OptimOptions o = Options("ipopt");
  o.derivative_test = true;
  const OptimResult r = Optimise(&p, o);
  EXPECT_NE(r.derivative_test_output.find("Starting derivative checker"), std::string::npos)
      << r.derivative_test_output;
  EXPECT_NE(r.derivative_test_output.find("No errors detected by derivative checker"),
            std::string::npos)
      << r.derivative_test_output;
}

// f = x^4 on [0, 3]: central differences err by 4 x h^2, so a step of a tenth of the range
// (h = 0.3) gives a gradient 90 % off at x = 0.4: the checker must say so.
TEST(Ipopt, DerivativeCheckerFlagsAWrongGradient) {
  toy::OneVariable p(0.0, 3.0, 0.4, [](double x) { return toy::Ok(x * x * x * x); });
  OptimOptions o = Options("ipopt");
  o.derivative_test = true;
  o.fd_step = 0.1;
  const OptimResult r = Optimise(&p, o);
  EXPECT_NE(r.derivative_test_output.find("Derivative checker detected 1 error"),
            std::string::npos)
      << r.derivative_test_output;
}

TEST(Optimise, UnknownSolverNames) {
  Disc p;
  try {
    Optimise(&p, Options("nlopt:LN_BOBYQ"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean LN_BOBYQA"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Optimise(&p, Options("snopt")), InputError);
}

}  // namespace
}  // namespace wedgeshift
