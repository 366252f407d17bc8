// ShiftProblem's exact gradients (issue 7) against its own central differences: on the shipped
// 1->2 problem at its initial point, and (objective weight · metric / reference, constraints on
// both sides, max and min branches, scaled, and the linear knot-order constraints) on a bench
// scenario (data/scenarios/f_bench_slope_a.yaml:
// energies as metrics, a free wedge angle, current level and knot time); the value of the
// sensitivity run equals the plain run's to solver tolerance; and an optimisation with exact
// gradients ends where the one with differences does.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "optim/shift_problem.h"
#include "optim/solver.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);
const std::string kFile = (kSource / "data/optim/bench_gradient_test.yaml").string();  // messages only

Scenario Bench() {
  Scenario sc;
  LoadScenarioFile((kSource / "data/scenarios/f_bench_slope_a.yaml").string(), &sc);
  return sc;
}

ProblemFile BenchProblem() {
  ProblemFile pf;
  pf.name = "bench";
  pf.scenario = "../scenarios/f_bench_slope_a.yaml";
  pf.variables = {FreeVariable{"bench.actuator.alpha_deg", 8.0, 12.0},
                  FreeVariable{"bench.current.current_A[1]", 1.5, 3.0},
                  FreeVariable{"bench.current.time_s[1]", 0.02, 0.2}};
  pf.objective = {ObjectiveTerm{"actuator.electrical_energy_J", 7.3, 1.0}};
  MetricConstraint lo;  // min branch: (min - v) / |min|
  lo.metric = "clutch.friction_work_J";
  lo.min = 2000;
  MetricConstraint hi;  // max branch with its own scale
  hi.metric = "actuator.electrical_energy_J";
  hi.max = 12;
  hi.scale = 3;
  pf.constraints = {lo, hi};
  return pf;
}

TEST(ShiftProblemGradient, ExactAgreesWithCentralDifferencesOnEveryRow) {
  ShiftProblem p(BenchProblem(), kFile, Bench(), "bench", 2);
  ASSERT_TRUE(p.HasGradients());
  const std::vector<double> x0 = p.initial();
  const std::vector<PointGradient> g = p.GradientMany({x0});
  ASSERT_EQ(g.size(), 1u);
  ASSERT_TRUE(g[0].value.ok) << g[0].value.reason;
  ASSERT_TRUE(g[0].exact) << g[0].reason;
  const std::size_t n = x0.size(), m = p.num_constraints();
  ASSERT_EQ(m, 4u);  // 2 metric constraints + time_s[0] <= time_s[1] <= time_s[2]
  // The value is the plain run's, to the integration tolerance.
  const PointValue v0 = p.EvaluateMany({x0})[0];
  ASSERT_TRUE(v0.ok) << v0.reason;
  EXPECT_NEAR(g[0].value.f, v0.f, 1e-5 * std::abs(v0.f));
  for (std::size_t j = 0; j < m; ++j) EXPECT_NEAR(g[0].value.g[j], v0.g[j], 1e-5) << j;
  // Central differences, step 1e-4 of each range.
  const std::vector<double> lo = p.lower(), hi = p.upper();
  std::vector<std::vector<double>> pts;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> a = x0, b = x0;
    const double h = 1e-4 * (hi[i] - lo[i]);
    a[i] += h;
    b[i] -= h;
    pts.push_back(a);
    pts.push_back(b);
  }
  const std::vector<PointValue> vs = p.EvaluateMany(pts);
  for (std::size_t r = 0; r <= m; ++r) {
    std::vector<double> fd(n), ex(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double h = 1e-4 * (hi[i] - lo[i]);
      ASSERT_TRUE(vs[2 * i].ok && vs[2 * i + 1].ok);
      const double up = r == 0 ? vs[2 * i].f : vs[2 * i].g[r - 1];
      const double dn = r == 0 ? vs[2 * i + 1].f : vs[2 * i + 1].g[r - 1];
      fd[i] = (up - dn) / (2 * h);
      ex[i] = r == 0 ? g[0].df[i] : g[0].dg[(r - 1) * n + i];
    }
    // Per unit of each variable's range, so the components are comparable; 5 % of the row's
    // largest component (the differences carry the integrator's noise).
    double big = 0;
    for (std::size_t i = 0; i < n; ++i) big = std::max(big, std::abs(fd[i]) * (hi[i] - lo[i]));
    for (std::size_t i = 0; i < n; ++i)
      EXPECT_NEAR(ex[i] * (hi[i] - lo[i]), fd[i] * (hi[i] - lo[i]), 0.05 * big + 1e-12)
          << "row " << r << " (" << (r == 0 ? "objective" : p.constraint_names()[r - 1])
          << "), variable " << p.variable_names()[i];
  }
  // The knot-order rows are exactly (t_a + gap - t_b) / 10 ms.
  EXPECT_EQ(g[0].dg[2 * n + 2], -100.0);  // time_s[0] (fixed) + gap <= time_s[1]
  EXPECT_EQ(g[0].dg[3 * n + 2], 100.0);   // time_s[1] + gap <= time_s[2] (fixed)
  EXPECT_EQ(g[0].dg[2 * n + 0], 0.0);
}

TEST(ShiftProblemGradient, ARejectedPointIsNotEvaluatedByTheGradientEither) {
  ShiftProblem p(BenchProblem(), kFile, Bench(), "bench", 1);
  std::vector<double> x = p.initial();
  x[2] = 1.27;  // time_s[1] after time_s[2] = 1.25: the set breaks the profile
  const PointGradient g = p.GradientMany({x})[0];
  EXPECT_FALSE(g.exact);
  EXPECT_FALSE(g.value.ok);
  EXPECT_NE(g.reason.find("rejected"), std::string::npos) << g.reason;
  EXPECT_TRUE(p.HasGradients());  // one point, not the problem
}

TEST(ShiftProblemGradient, AMetricTheGradientCodeDoesNotKnowSwitchesExactGradientsOff) {
  ProblemFile pf = BenchProblem();
  pf.objective = {ObjectiveTerm{"completed", 1.0, 1.0}};  // a plain-run metric, no gradient
  ShiftProblem p(pf, kFile, Bench(), "bench", 1);
  const PointGradient g = p.GradientMany({p.initial()})[0];
  EXPECT_FALSE(g.exact);
  EXPECT_FALSE(p.HasGradients());
  EXPECT_NE(p.gradients_off_reason().find("exact gradients unavailable"), std::string::npos)
      << p.gradients_off_reason();
}

TEST(ShiftProblemGradient, OptimisingWithExactGradientsEndsWhereDifferencesEnd) {
  for (const char* solver : {"ipopt", "nlopt:LD_SLSQP"}) {
    SCOPED_TRACE(solver);
    OptimResult r[2];
    for (int k = 0; k < 2; ++k) {
      ShiftProblem p(BenchProblem(), kFile, Bench(), "bench", 2);
      OptimOptions o;
      o.solver = solver;
      o.gradients = k == 0 ? "exact" : "finite_difference";
      o.max_evaluations = 200;
      o.tol = 1e-6;
      r[k] = Optimise(&p, o);
      ASSERT_TRUE(r[k].feasible) << o.gradients << ": " << r[k].infeasible_reason;
      EXPECT_LT(r[k].value.f, r[k].value0.f) << o.gradients;
    }
    EXPECT_EQ(r[0].gradients, "exact");
    EXPECT_GT(r[0].exact_gradients, 0u);
    EXPECT_EQ(r[1].exact_gradients, 0u);
    // Measured: ipopt 13 evaluations + 12 sensitivity runs against 137 evaluations, SLSQP
    // 4 + 15 against 122 (not pinned: the counts are the solvers' business).
    EXPECT_NEAR(r[0].value.f, r[1].value.f, 0.01 * r[1].value.f)
        << "exact " << r[0].status << ", differences " << r[1].status;
  }
}

// The shipped 1->2 problem (data/optim/upshift_1_2_slope_a.yaml, scenario a_shift_only_1_2) at
// its initial point: every row (objective, 6 metric constraints, 2 knot-order rows) agrees with
// central differences of step 1e-4 of each range (5 % of the row's largest component per unit
// range; the differences carry the integrator's noise). Measured: the objective row within
// 0.3 %, the constraints within 0.5 % of their largest component. (The optimiser's default
// fd_step 1e-3 is too coarse here: it gets d objective / d inertia F_n_N[1] as +8.2 per range
// against -35.6 exact and -35.7 at step 1e-4, event noise.)
TEST(ShiftProblemGradient, Upshift1to2AgreesWithCentralDifferences) {
  const std::string file = (kSource / "data/optim/upshift_1_2_slope_a.yaml").string();
  ShiftProblem p(LoadProblemFile(file), file, 2);
  ASSERT_TRUE(p.HasGradients());
  const std::vector<double> x0 = p.initial();
  const PointGradient g = p.GradientMany({x0})[0];
  ASSERT_TRUE(g.value.ok) << g.value.reason;
  ASSERT_TRUE(g.exact) << g.reason << p.gradients_off_reason();
  const std::size_t n = x0.size(), m = p.num_constraints();
  ASSERT_EQ(m, 8u);
  ASSERT_EQ(g.rows_exact, std::vector<bool>(1 + m, true));
  // The sensitivity run follows the plain run's path: the same value to its tolerance.
  const PointValue v0 = p.EvaluateMany({x0})[0];
  ASSERT_TRUE(v0.ok) << v0.reason;
  EXPECT_NEAR(g.value.f, v0.f, 1e-4 * v0.f);
  const std::vector<double> lo = p.lower(), hi = p.upper();
  std::vector<std::vector<double>> pts;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> a = x0, b = x0;
    a[i] += 1e-4 * (hi[i] - lo[i]);
    b[i] -= 1e-4 * (hi[i] - lo[i]);
    pts.push_back(a);
    pts.push_back(b);
  }
  // The differences at rtol 1e-9: at the problem's own tolerance they carry the integrator's
  // noise, and a metric located between samples (the worst tie-up at the crossing of the two
  // clutch torques) amplifies it to ~2 % at this step; the exact rows keep the problem's.
  ProblemFile tight_file = LoadProblemFile(file);
  if (tight_file.operating_points.empty()) tight_file.operating_points.push_back({"base", {}});
  for (OperatingPoint& op : tight_file.operating_points) {
    op.set.push_back("solver.rtol=1e-9");
    op.set.push_back("solver.atol=1e-11");
  }
  ShiftProblem tight(tight_file, file, 2);
  const std::vector<PointValue> vs = tight.EvaluateMany(pts);
  for (std::size_t r = 0; r <= m; ++r) {
    std::vector<double> fd(n), ex(n);
    double big = 0;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(vs[2 * i].ok && vs[2 * i + 1].ok);
      const double range = hi[i] - lo[i];
      const double up = r == 0 ? vs[2 * i].f : vs[2 * i].g[r - 1];
      const double dn = r == 0 ? vs[2 * i + 1].f : vs[2 * i + 1].g[r - 1];
      fd[i] = (up - dn) / (2e-4 * range) * range;  // per unit range
      ex[i] = (r == 0 ? g.df[i] : g.dg[(r - 1) * n + i]) * range;
      big = std::max(big, std::abs(fd[i]));
    }
    for (std::size_t i = 0; i < n; ++i)
      EXPECT_NEAR(ex[i], fd[i], 0.05 * big + 1e-12)
          << "row " << r << " (" << (r == 0 ? "objective" : p.constraint_names()[r - 1])
          << "), variable " << p.variable_names()[i];
  }
}

}  // namespace
}  // namespace wedgeshift
