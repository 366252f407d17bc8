// The exact-gradient path of optim/ (issue 7) on toy problems with analytic gradients: Ipopt,
// LD_SLSQP and LD_MMA reach the known optimum with fewer evaluations than with central
// differences; the scaled coordinates (df/dy = df/dx * scale) pass Ipopt's derivative checker
// and a wrong gradient fails it; a point the problem cannot differentiate falls back to
// differences and is counted, and so is a gradient run whose value is not the plain
// evaluation's; finite_difference gives the same run as a problem without
// gradients; the budget counts exact gradients; the option's values and errors.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "optim/nlp.h"
#include "optim/solver.h"
#include "tests/optim/toy_problems.h"

namespace wedgeshift {
namespace {

// min sum_i w_i (x_i - c_i)^2  s.t.  sum_i x_i <= S,  -2 <= x_i <= 3. With sum c > S the
// constraint is active: x_i = c_i - lambda / (2 w_i), lambda = 2 (sum c - S) / sum (1 / w_i).
// The variables' scales differ (1 .. 6), so the solvers' y = x / scale is exercised.
// `gradients`: answers GradientMany; `df_factor`: a deliberately wrong gradient; points with
// x_0 above `not_differentiable_above` come back not exact (like a metric at a kink); above
// `other_path_above` the gradient run's value is 1 % off (a run that took another event path).
class Ellipsoid : public NlpProblem {
 public:
  static constexpr std::size_t kN = 6;
  explicit Ellipsoid(bool gradients = true) : gradients_(gradients) {}
  std::size_t num_variables() const override { return kN; }
  std::vector<std::string> variable_names() const override {
    std::vector<std::string> n;
    for (std::size_t i = 0; i < kN; ++i) n.push_back("x" + std::to_string(i));
    return n;
  }
  std::vector<std::string> constraint_names() const override { return {"sum x <= 1"}; }
  std::vector<double> lower() const override { return std::vector<double>(kN, -2.0); }
  std::vector<double> upper() const override { return std::vector<double>(kN, 3.0); }
  std::vector<double> initial() const override { return std::vector<double>(kN, 0.0); }
  std::vector<double> scale() const override { return {1, 2, 3, 4, 5, 6}; }
  std::vector<PointValue> EvaluateMany(const std::vector<std::vector<double>>& xs) override {
    std::vector<PointValue> out;
    for (const auto& x : xs) {
      ++plain;
      out.push_back(Value(x));
    }
    return out;
  }
  bool HasGradients() const override { return gradients_; }
  std::vector<PointGradient> GradientMany(const std::vector<std::vector<double>>& xs) override {
    std::vector<PointGradient> out;
    for (const auto& x : xs) {
      ++gradient_points;
      PointGradient pg;
      pg.value = Value(x);
      if (x[0] > other_path_above) pg.value.f *= 1.01;
      if (x[0] > not_differentiable_above) {
        pg.reason = "x0 not differentiable here";
        out.push_back(pg);
        continue;
      }
      pg.exact = true;
      for (std::size_t i = 0; i < kN; ++i) {
        pg.df.push_back(df_factor * 2 * w_[i] * (x[i] - c_[i]));
        pg.dg.push_back(1.0);
      }
      out.push_back(pg);
    }
    return out;
  }
  std::vector<double> Optimum() const {
    double sc = 0, sw = 0;
    for (std::size_t i = 0; i < kN; ++i) {
      sc += c_[i];
      sw += 1 / w_[i];
    }
    const double lambda = 2 * (sc - 1.0) / sw;
    std::vector<double> x;
    for (std::size_t i = 0; i < kN; ++i) x.push_back(c_[i] - lambda / (2 * w_[i]));
    return x;
  }
  double F(const std::vector<double>& x) const { return Value(x).f; }

  std::size_t plain = 0, gradient_points = 0;
  double df_factor = 1.0;
  double not_differentiable_above = 1e9;
  double other_path_above = 1e9;

 private:
  PointValue Value(const std::vector<double>& x) const {
    PointValue v;
    v.ok = true;
    double s = 0;
    for (std::size_t i = 0; i < kN; ++i) {
      v.f += w_[i] * (x[i] - c_[i]) * (x[i] - c_[i]);
      s += x[i];
    }
    v.g = {s - 1.0};
    return v;
  }
  bool gradients_;
  std::vector<double> w_ = {1, 2, 0.5, 3, 1.5, 1};
  std::vector<double> c_ = {1, 0.5, -0.5, 1.5, 0.8, 0.2};
};

OptimOptions Options(const std::string& solver, const std::string& gradients) {
  OptimOptions o;
  o.solver = solver;
  o.gradients = gradients;
  o.max_evaluations = 5000;
  o.max_iterations = 200;
  o.tol = 1e-8;
  o.fd_step = 1e-6;
  return o;
}

void ExpectOptimum(const Ellipsoid& p, const OptimResult& r, double tol) {
  ASSERT_TRUE(r.feasible) << r.solver << ": " << r.infeasible_reason;
  const std::vector<double> x = p.Optimum();
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(r.x[i], x[i], tol) << r.solver << " x" << i;
  EXPECT_NEAR(r.value.f, p.F(x), tol) << r.solver << " " << r.status;
}

TEST(ExactGradients, ReachTheOptimumWithFewerEvaluationsThanDifferences) {
  for (const char* solver : {"ipopt", "nlopt:LD_SLSQP", "nlopt:LD_MMA"}) {
    SCOPED_TRACE(solver);
    Ellipsoid pe, pf;
    const OptimResult e = Optimise(&pe, Options(solver, "exact"));
    const OptimResult f = Optimise(&pf, Options(solver, "finite_difference"));
    ExpectOptimum(pe, e, 1e-4);
    ExpectOptimum(pf, f, 1e-3);
    EXPECT_EQ(e.gradients, "exact");
    EXPECT_GT(e.exact_gradients, 0u);
    EXPECT_EQ(e.fd_gradients, 0u);
    EXPECT_EQ(e.fd_fallbacks, 0u);
    EXPECT_EQ(f.gradients, "finite_difference");
    EXPECT_EQ(f.exact_gradients, 0u);
    EXPECT_EQ(pf.gradient_points, 0u);  // never asked
    EXPECT_GT(f.fd_gradients, 0u);
    // The counters are the problem's own counts: plain evaluations and gradient points.
    EXPECT_EQ(e.evaluations, pe.plain);
    EXPECT_EQ(e.exact_gradients, pe.gradient_points);
    EXPECT_EQ(f.evaluations, pf.plain);
    // 2n = 12 points per difference gradient against one gradient point.
    EXPECT_LT(e.evaluations + e.exact_gradients, f.evaluations / 2)
        << "exact " << e.evaluations << " + " << e.exact_gradients << ", fd " << f.evaluations;
  }
}

TEST(ExactGradients, ThePointsValueIsItsPlainEvaluationAndAnotherPathFallsBack) {
  // The gradient run's value is off by 1 % from x0 > 0.3 on (a sensitivity run that took
  // another event path than the plain run): those points are differenced; the values the
  // solvers and the answer see are the plain evaluations', so the answer is the true optimum.
  for (const char* solver : {"ipopt", "nlopt:LD_SLSQP"}) {
    SCOPED_TRACE(solver);
    Ellipsoid p;
    p.other_path_above = 0.3;
    const OptimResult r = Optimise(&p, Options(solver, "exact"));
    ExpectOptimum(p, r, 1e-3);
    EXPECT_EQ(r.value.f, p.F(r.x));  // the plain value, bit for bit
    EXPECT_GT(r.fd_fallbacks, 0u);
    EXPECT_NE(r.fallback_reason.find("another path"), std::string::npos) << r.fallback_reason;
    // Every gradient point was evaluated plainly too.
    EXPECT_GE(r.evaluations, r.exact_gradients);
  }
}

TEST(ExactGradients, FiniteDifferenceIsTheRunOfAProblemWithoutGradients) {
  for (const char* solver : {"ipopt", "nlopt:LD_SLSQP"}) {
    SCOPED_TRACE(solver);
    Ellipsoid with(true), without(false);
    const OptimResult a = Optimise(&with, Options(solver, "finite_difference"));
    const OptimResult b = Optimise(&without, Options(solver, "exact"));  // falls back silently
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.evaluations, b.evaluations);
    EXPECT_EQ(a.history.size(), b.history.size());
    EXPECT_EQ(b.gradients, "finite_difference");
    EXPECT_EQ(b.fd_fallbacks, 0u);  // no gradients is not a fallback
    EXPECT_TRUE(b.fallback_reason.empty());
  }
}

TEST(ExactGradients, DerivativeFreeAlgorithmsAskForNone) {
  Ellipsoid p;
  const OptimResult r = Optimise(&p, Options("nlopt:LN_COBYLA", "exact"));
  EXPECT_EQ(p.gradient_points, 0u);
  EXPECT_EQ(r.gradients, "none");
}

TEST(ExactGradients, ScaledGradientsPassIpoptsDerivativeChecker) {
  Ellipsoid p;
  OptimOptions o = Options("ipopt", "exact");
  o.derivative_test = true;
  const OptimResult r = Optimise(&p, o);
  EXPECT_NE(r.derivative_test_output.find("No errors detected by derivative checker"),
            std::string::npos)
      << r.derivative_test_output;
  EXPECT_GT(r.exact_gradients, 0u);
}

TEST(ExactGradients, AWrongGradientFailsIpoptsDerivativeChecker) {
  Ellipsoid p;
  p.df_factor = 1.5;  // 50 % off in every component
  OptimOptions o = Options("ipopt", "exact");
  o.derivative_test = true;
  const OptimResult r = Optimise(&p, o);
  EXPECT_NE(r.derivative_test_output.find("Derivative checker detected"), std::string::npos)
      << r.derivative_test_output;
}

TEST(ExactGradients, APointNotDifferentiableFallsBackToDifferencesAndIsCounted) {
  // x0 goes from 0 at the start to 0.545 at the optimum: points with x0 > 0.3 are differenced.
  for (const char* solver : {"ipopt", "nlopt:LD_SLSQP"}) {
    SCOPED_TRACE(solver);
    Ellipsoid p;
    p.not_differentiable_above = 0.3;
    const OptimResult r = Optimise(&p, Options(solver, "exact"));
    ExpectOptimum(p, r, 1e-3);
    EXPECT_EQ(r.gradients, "exact");
    EXPECT_GT(r.fd_fallbacks, 0u);
    EXPECT_EQ(r.fd_gradients, r.fd_fallbacks);
    EXPECT_LT(r.fd_fallbacks, r.exact_gradients);  // each fallback was an exact attempt
    EXPECT_NE(r.fallback_reason.find("x0 not differentiable here"), std::string::npos)
        << r.fallback_reason;
    ASSERT_FALSE(r.history.empty());
    EXPECT_LE(r.history.back().fd_fallbacks, r.fd_fallbacks);  // a row per iteration: may lag
    EXPECT_GT(r.history.back().fd_fallbacks, 0u);
    for (std::size_t k = 1; k < r.history.size(); ++k) {
      EXPECT_LE(r.history[k - 1].exact_gradients, r.history[k].exact_gradients);
      EXPECT_LE(r.history[k - 1].fd_fallbacks, r.history[k].fd_fallbacks);
    }
  }
}

TEST(ExactGradients, ExactGradientsCountAgainstTheBudget) {
  for (const char* solver : {"ipopt", "nlopt:LD_SLSQP", "nlopt:LD_MMA"}) {
    SCOPED_TRACE(solver);
    Ellipsoid p;
    OptimOptions o = Options(solver, "exact");
    o.max_evaluations = 6;
    const OptimResult r = Optimise(&p, o);
    // The initial point comes on top of the solver's budget (Optimise evaluates it first); a
    // point begun under the cap gets its gradient (NLopt: value and gradient in one call, as a
    // difference stencil begun under the cap is completed); Ipopt's restoration phase (only g)
    // respects the cap too.
    EXPECT_LE(r.evaluations + r.exact_gradients, 1u + 6u + 1u) << r.status;
    EXPECT_GT(r.exact_gradients, 0u);
  }
}

// The toy Disc (tests/optim/toy_problems.h) with exact gradients; points with x > 0.6 fail.
toy::Disc FailingDisc() { return toy::Disc(true, 0.6, 2.0, true); }

TEST(ExactGradients, FailedPointsAreNeverTheAnswer) {
  for (const char* solver : {"ipopt", "nlopt:LD_SLSQP"}) {
    SCOPED_TRACE(solver);
    toy::Disc p = FailingDisc();
    const OptimResult r = Optimise(&p, Options(solver, "exact"));
    ASSERT_TRUE(r.feasible);
    EXPECT_TRUE(r.value.ok);
    EXPECT_LE(r.x[0], 0.6);
    EXPECT_NEAR(r.value.f, 0.5, 1e-3);
    EXPECT_EQ(r.gradients, "exact");
  }
}

TEST(ExactGradients, TheDefaultInterfaceHasNone) {
  // A problem that does not override the gradient interface: not exact, with the reason.
  toy::OneVariable p(0.0, 1.0, 0.5, [](double) { return PointValue(); });
  EXPECT_FALSE(p.HasGradients());
  const std::vector<PointGradient> g = p.GradientMany({{0.5}, {0.2}});
  ASSERT_EQ(g.size(), 2u);
  EXPECT_FALSE(g[0].exact);
  EXPECT_FALSE(g[0].reason.empty());
}

TEST(ExactGradients, UnknownModeIsAOneLineErrorNamingTheAllowedOnes) {
  EXPECT_NO_THROW(CheckGradientMode("exact"));
  EXPECT_NO_THROW(CheckGradientMode("finite_difference"));
  Ellipsoid p;
  try {
    Optimise(&p, Options("ipopt", "finite_differences"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("--gradients finite_differences"), std::string::npos) << w;
    EXPECT_NE(w.find("did you mean finite_difference"), std::string::npos) << w;
    EXPECT_NE(w.find("allowed: exact, finite_difference"), std::string::npos) << w;
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;
  }
  EXPECT_EQ(p.plain, 0u);  // checked before anything runs
}

}  // namespace
}  // namespace wedgeshift
