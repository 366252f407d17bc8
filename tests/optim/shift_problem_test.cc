// The shift problem's evaluation path in-process: a point whose set breaks the config (knot
// times out of order, a table axis no longer increasing) is rejected with the reason before any
// simulation, the knot-order constraints see it, every shipped scenario passes the re-check,
// and a batch evaluated on two threads equals the same batch on one.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "core/common/config_check.h"
#include "optim/shift_problem.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);

ProblemFile Problem() {
  ProblemFile pf;
  pf.name = "t";
  pf.scenario = "../scenarios/a_shift_only_1_2.yaml";
  FreeVariable t;
  t.parameter = "powertrain.shift.phases.inertia.oncoming_force.time_s[1]";
  t.lower = 0.01;
  t.upper = 0.9;
  FreeVariable l;
  l.parameter = "powertrain.converter.lambda[1]";
  l.lower = 0.0;
  l.upper = 0.999;
  pf.variables = {t, l};
  pf.objective = {ObjectiveTerm{"shift.shift_time_s", 0.4, 1.0}};
  return pf;
}

const std::string kFile = (kSource / "data/optim/test_problem.yaml").string();

TEST(ShiftProblem, KnotOrderIsAConstraintAndABrokenSetIsRejected) {
  ShiftProblem p(Problem(), kFile, 1);
  const std::vector<std::string> names = p.constraint_names();
  ASSERT_EQ(names.size(), 2u);  // time_s[0] <= time_s[1] and time_s[1] <= time_s[2]
  EXPECT_NE(names[0].find("oncoming_force.time_s[0] + 0.001 s <= "), std::string::npos) << names[0];
  const std::vector<double> x0 = p.initial();
  EXPECT_EQ(x0[0], 0.05);
  std::vector<double> bad_t = x0, bad_lambda = x0;
  bad_t[0] = 0.7;          // after time_s[2] = 0.6
  bad_lambda[1] = 0.99;    // converter.lambda[1] above lambda[2]: no longer increasing
  const std::vector<PointValue> v = p.EvaluateMany({x0, bad_t, bad_lambda});
  EXPECT_TRUE(v[0].ok) << v[0].reason;
  EXPECT_LE(v[0].MaxViolation(), 0.0);
  EXPECT_FALSE(v[1].ok);
  EXPECT_NE(v[1].reason.find("strictly increasing"), std::string::npos) << v[1].reason;
  EXPECT_GT(v[1].g[1], 0.0);  // the order constraint holds the violation too
  EXPECT_FALSE(v[2].ok);
  EXPECT_NE(v[2].reason.find("lambda"), std::string::npos) << v[2].reason;
  EXPECT_NE(v[2].reason.find("increasing"), std::string::npos) << v[2].reason;
}

// Issue 22: a start that breaks the knot order (a multi-start or space-filling point) is
// projected back: the bounds, then every pair t[k-1] + gap <= t[k]; a point in order is kept.
TEST(ShiftProblem, RepairRestoresTheBoundsAndTheKnotOrder) {
  ProblemFile pf = Problem();
  FreeVariable t2;  // inertia time_s = [0, t1, t2]: t1 and t2 free, in one chain
  t2.parameter = "powertrain.shift.phases.inertia.oncoming_force.time_s[2]";
  t2.lower = 0.01;
  t2.upper = 0.9;
  pf.variables.push_back(t2);
  ShiftProblem p(pf, kFile, 1);
  const double gap = pf.solver.min_knot_gap;
  const std::vector<double> in_order = {0.1, 0.5, 0.6};
  EXPECT_EQ(p.Repair(in_order), in_order);
  const std::vector<double> swapped = p.Repair({0.7, 2.0, 0.3});  // t1 > t2, lambda above 1
  EXPECT_DOUBLE_EQ(swapped[1], 0.999);
  EXPECT_GE(swapped[2] - swapped[0], gap - 1e-12);
  EXPECT_NEAR(swapped[0] + swapped[2], 1.0, 1e-12) << "both ends move by half the shortfall";
  const std::vector<double> at_bound = p.Repair({0.9, 0.5, 0.9});  // t2 cannot move up
  EXPECT_LE(at_bound[2], 0.9);
  EXPECT_GE(at_bound[2] - at_bound[0], gap - 1e-9);
  const PointValue v = p.EvaluateMany({swapped}).front();
  for (std::size_t j = 1; j < v.g.size(); ++j) EXPECT_LE(v.g[j], 1e-9) << p.constraint_names()[j];
}

TEST(ShiftProblem, TwoThreadsEqualOne) {
  ShiftProblem one(Problem(), kFile, 1), two(Problem(), kFile, 2);
  std::vector<std::vector<double>> xs;
  for (double t : {0.03, 0.05, 0.08, 0.12}) xs.push_back({t, one.initial()[1]});
  const std::vector<PointValue> a = one.EvaluateMany(xs), b = two.EvaluateMany(xs);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    ASSERT_TRUE(a[i].ok) << a[i].reason;
    EXPECT_EQ(a[i].f, b[i].f);
    EXPECT_EQ(a[i].g, b[i].g);
  }
}

TEST(CheckConfig, EveryShippedScenarioPasses) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kSource / "data/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    Scenario sc;
    LoadScenarioFile(e.path().string(), &sc);
    EXPECT_NO_THROW(CheckConfig(&sc, e.path().filename().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 10);
}

}  // namespace
}  // namespace wedgeshift

namespace wedgeshift {
namespace {

TEST(ProblemFiles, EveryShippedProblemLoads) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kSource / "data/optim")) {
    if (e.path().extension() != ".yaml" || e.path().stem() == "all_shifts") continue;
    EXPECT_NO_THROW(LoadProblemFile(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 1);
  // The calibration benchmark (issue 22): at least two problems of >= 12 variables.
  int rich = 0;
  for (const auto& e : fs::directory_iterator(kSource / "data/optim/benchmark")) {
    if (e.path().extension() != ".yaml") continue;
    ProblemFile pf;
    EXPECT_NO_THROW(pf = LoadProblemFile(e.path().string())) << e.path();
    rich += pf.variables.size() >= 12;
  }
  EXPECT_GE(rich, 2);
}

}  // namespace
}  // namespace wedgeshift

namespace wedgeshift {
namespace {

// The one copy of a problem file's solver: section into the optimiser's options: every key
// arrives (the design's copy once dropped gradients and seed, issue 19).
TEST(ProblemFiles, OptimOptionsOfCopiesEverySolverKey) {
  SolverSection s;
  s.name = "nlopt:LN_COBYLA";
  s.max_evaluations = 77;
  s.samples = 33;
  s.local = "LN_SBPLX";
  s.max_iterations = 9;
  s.tol = 2e-5;
  s.constraint_tol = 3e-7;
  s.fd_step = 4e-4;
  s.starts = 5;
  s.seed = 6;
  s.gradients = "finite_difference";
  const OptimOptions o = OptimOptionsOf(s);
  EXPECT_EQ(o.solver, "nlopt:LN_COBYLA");
  EXPECT_EQ(o.max_evaluations, 77u);
  EXPECT_EQ(o.samples, 33u);
  EXPECT_EQ(o.auto_local, "LN_SBPLX");
  EXPECT_EQ(o.max_iterations, 9u);
  EXPECT_EQ(o.tol, 2e-5);
  EXPECT_EQ(o.constraint_tol, 3e-7);
  EXPECT_EQ(o.fd_step, 4e-4);
  EXPECT_EQ(o.starts, 5u);
  EXPECT_EQ(o.seed, 6u);
  EXPECT_EQ(o.gradients, "finite_difference");
}

}  // namespace
}  // namespace wedgeshift
