// solver: auto (optim/auto_solver.cc) on toy problems with known optima: the default, the
// global stage finding the basin a local method from the start misses, the stages recorded
// with their cost, Ipopt only where the problem is differentiable (and handing over where it
// is not), multi-start that only adds points (never a worse answer), repaired starts and a
// failing start recorded without ending the run.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "optim/nlp.h"
#include "optim/solver.h"
#include "tests/optim/toy_problems.h"

namespace wedgeshift {
namespace {

using toy::Disc;

// Two basins on [-2, 2]: f = (x² − 1)² + 0.3 x has a local minimum near x = +0.96
// (f ≈ +0.29) and the global one near x = −1.04 (f ≈ −0.31); a local method from x0 = 1.2
// stays in the first.
toy::OneVariable DoubleWell(double x0 = 1.2) {
  return toy::OneVariable(-2.0, 2.0, x0, [](double x) {
    return toy::Ok((x * x - 1) * (x * x - 1) + 0.3 * x);
  });
}
// The global minimum: f'(x) = 4x(x² − 1) + 0.3 = 0 near −1, by Newton.
double DoubleWellMinimum() {
  double x = -1.0;
  for (int k = 0; k < 50; ++k) x -= (4 * x * (x * x - 1) + 0.3) / (12 * x * x - 4);
  return (x * x - 1) * (x * x - 1) + 0.3 * x;
}

OptimOptions Auto() {
  OptimOptions o;  // the default solver
  o.max_evaluations = 200;
  o.tol = 1e-8;
  return o;
}

TEST(AutoSolver, IsTheDefault) {
  EXPECT_EQ(OptimOptions{}.solver, "auto");
}

TEST(AutoSolver, FindsTheGlobalBasinALocalMethodMisses) {
  toy::OneVariable local_p = DoubleWell();
  OptimOptions lo = Auto();
  lo.solver = "nlopt:LN_BOBYQA";
  const OptimResult local = Optimise(&local_p, lo);
  ASSERT_TRUE(local.feasible);
  EXPECT_GT(local.value.f, 0.2) << "the toy must trap a local method, else the test shows nothing";

  toy::OneVariable p = DoubleWell();
  const OptimResult r = Optimise(&p, Auto());
  ASSERT_TRUE(r.feasible) << r.status;
  EXPECT_NEAR(r.value.f, DoubleWellMinimum(), 1e-6) << r.status;
  EXPECT_LT(r.x[0], 0.0);
}

TEST(AutoSolver, ReachesTheConstrainedOptimumAndRecordsEveryStage) {
  Disc p(true, 1e9, 2.0, /*gradients=*/true);
  const OptimResult r = Optimise(&p, Auto());
  ASSERT_TRUE(r.feasible) << r.status;
  EXPECT_NEAR(r.x[0], 0.5, 1e-3) << r.status;
  EXPECT_NEAR(r.x[1], 1.5, 1e-3) << r.status;
  EXPECT_NEAR(r.value.f, 0.5, 1e-5);
  ASSERT_GE(r.stages.size(), 3u);
  EXPECT_EQ(r.stages[0].name, "sample");
  EXPECT_EQ(r.stages[0].evaluations, kAutoSamplesPerVariable * 2);
  EXPECT_EQ(r.stages[1].name, "local");
  EXPECT_EQ(r.stages[2].name, "restart");  // basin 0 is a finalist
  ASSERT_GE(r.stages.size(), 4u);
  EXPECT_EQ(r.stages[3].name, "ipopt");
  EXPECT_EQ(r.stages[3].status.find("skipped"), std::string::npos) << r.stages[3].status;
  EXPECT_GT(r.stages[3].exact_gradients, 0u);
  // The stages account for every evaluation but the initial point's.
  std::size_t evaluations = 0;
  for (const StageResult& s : r.stages) {
    evaluations += s.evaluations;
    EXPECT_GE(s.wall_time_s, 0.0);
    if (s.evaluations > 0) EXPECT_FALSE(s.x.empty()) << s.name << " " << s.status;
    if (s.feasible) EXPECT_GE(s.value.f, r.value.f - 1e-12) << "the answer is the best of all stages";
  }
  EXPECT_EQ(evaluations + 1, r.evaluations);
}

TEST(AutoSolver, SkipsIpoptWithoutExactGradients) {
  Disc p;  // no gradients
  const OptimResult r = Optimise(&p, Auto());
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.value.f, 0.5, 1e-3);
  bool skipped = false;
  for (const StageResult& s : r.stages)
    if (s.name == "ipopt") skipped = s.status.find("skipped: the problem has no exact gradients") == 0;
  EXPECT_TRUE(skipped) << r.status;
  EXPECT_EQ(r.exact_gradients, 0u);
}

// Gradients that are not the point's (another event path): Ipopt must not start there.
class OtherPath : public Disc {
 public:
  OtherPath() : Disc(true, 1e9, 2.0, true) {}
  std::vector<PointGradient> GradientMany(const std::vector<std::vector<double>>& xs) override {
    std::vector<PointGradient> out = Disc::GradientMany(xs);
    for (PointGradient& g : out) g.value.f += 0.5;  // the sensitivity run's f is another path's
    return out;
  }
};

TEST(AutoSolver, HandsOverWhereTheGradientIsAnotherPaths) {
  OtherPath p;
  const OptimResult r = Optimise(&p, Auto());
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.value.f, 0.5, 1e-3);  // the local stage's answer stands
  bool handed_over = false;
  for (const StageResult& s : r.stages)
    if (s.name == "ipopt")
      handed_over = s.status.find("skipped: not differentiable at the incumbent (the sensitivity "
                                  "run took another path") == 0;
  EXPECT_TRUE(handed_over) << r.status;
  EXPECT_EQ(r.fd_gradients, 0u) << "no differences in auto's Ipopt stage";
}

TEST(AutoSolver, MoreStartsNeverWorse) {
  for (const char* solver : {"auto", "nlopt:LN_BOBYQA", "nlopt:LN_COBYLA"}) {
    toy::OneVariable p1 = DoubleWell();
    OptimOptions o = Auto();
    o.solver = solver;
    o.starts = 1;
    const OptimResult one = Optimise(&p1, o);
    ASSERT_TRUE(one.feasible);
    for (std::size_t k : {2u, 5u, 32u}) {
      toy::OneVariable p = DoubleWell();
      o.starts = k;
      const OptimResult r = Optimise(&p, o);
      ASSERT_TRUE(r.feasible) << solver << " starts " << k;
      EXPECT_LE(r.value.f, one.value.f + 1e-12) << solver << " starts " << k;
      EXPECT_EQ(r.failed_starts, 0u);
    }
  }
}

TEST(AutoSolver, StartOutsideTheBoundsIsRepaired) {
  // NLopt rejects a start outside its bounds ("nlopt invalid argument"): it is projected.
  for (const char* solver : {"nlopt:LN_BOBYQA", "nlopt:LN_COBYLA", "auto"}) {
    toy::OneVariable p = DoubleWell(5.0);
    OptimOptions o = Auto();
    o.solver = solver;
    const OptimResult r = Optimise(&p, o);
    ASSERT_TRUE(r.feasible) << solver << ": " << r.status;
    EXPECT_EQ(r.failed_starts, 0u) << r.status;
    EXPECT_LE(r.x[0], 2.0);
    EXPECT_EQ(r.x0[0], 5.0) << "'before' reports the initial point as given";
  }
}

TEST(NlpProblem, DefaultRepairClampsToTheBounds) {
  Disc p;
  EXPECT_EQ(p.Repair({-1.0, 4.0}), (std::vector<double>{0.0, 3.0}));
  EXPECT_EQ(p.Repair({1.0, 2.0}), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(p.Repair({NAN, 2.0}), (std::vector<double>{1.5, 2.0}));
}

// Evaluations throw NLopt's invalid argument in one region: the start there fails, is
// recorded with its reason, and the other starts go on.
TEST(AutoSolver, AFailingStartIsRecordedAndTheRunGoesOn) {
  toy::OneVariable p(-2.0, 2.0, 1.2, [](double x) {
    if (x < -1.5) throw std::invalid_argument("cannot evaluate below -1.5");
    return toy::Ok((x * x - 1) * (x * x - 1) + 0.3 * x);
  });
  OptimOptions o = Auto();
  o.solver = "nlopt:LN_BOBYQA";
  o.starts = 8;
  OptimResult r;
  ASSERT_NO_THROW(r = Optimise(&p, o));
  ASSERT_TRUE(r.feasible);
  EXPECT_GE(r.failed_starts, 1u) << r.status;
  EXPECT_NE(r.status.find("failed: "), std::string::npos) << r.status;
  EXPECT_EQ(r.stages.size(), 8u);
  toy::OneVariable q = DoubleWell();
  o.starts = 1;
  EXPECT_LE(r.value.f, Optimise(&q, o).value.f + 1e-12);
}

}  // namespace
}  // namespace wedgeshift
