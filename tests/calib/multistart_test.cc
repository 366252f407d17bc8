// The multistart stage (calib/multistart.h): start placement (Halton points: core/common/samplers.h), and a cheap problem
// with two local minima where one start ends in the wrong basin and multistart finds the global.
#include "calib/multistart.h"

#include <cmath>

#include <gtest/gtest.h>

namespace wedgeshift {
namespace {

TEST(Multistart, StartZeroIsTheGivenOneAndAllLieInsideTheBounds) {
  const std::vector<double> x0 = {1.0, -3.0, 7.0}, lo = {0.0, -5.0, 6.0}, hi = {2.0, 5.0, 60.0};
  const auto pts = MultistartPoints(x0, lo, hi, 16);
  ASSERT_EQ(pts.size(), 16u);
  EXPECT_EQ(pts[0], x0);
  for (std::size_t k = 1; k < pts.size(); ++k)
    for (int j = 0; j < 3; ++j) {
      EXPECT_GT(pts[k][j], lo[j]);
      EXPECT_LT(pts[k][j], hi[j]);
      for (std::size_t q = 1; q < k; ++q) EXPECT_NE(pts[k][j], pts[q][j]);  // no repeats
    }
  EXPECT_TRUE(MultistartPoints(x0, lo, hi, 0).empty());
}

// f(x, y) = (x² − 1)² + ¼ (x − 1)² + (y − ½)²: the global minimum f = 0 at (1, ½), a local one
// at x ≈ −0.854 (f ≈ 0.93, f'' > 0). Local solver: gradient descent, step 0.02, converged when
// |∇f| < 1e-9 (the LocalSolve contract: start, iteration cap, start index).
double F(const std::vector<double>& x) {
  const double a = x[0] * x[0] - 1;
  return a * a + 0.25 * (x[0] - 1) * (x[0] - 1) + (x[1] - 0.5) * (x[1] - 0.5);
}

LocalOutcome Descend(const std::vector<double>& s, int iterations, int) {
  LocalOutcome o;
  o.x = s;
  o.cost_initial = F(s);
  for (; o.iterations < iterations; ++o.iterations) {
    const double gx = 4 * o.x[0] * (o.x[0] * o.x[0] - 1) + 0.5 * (o.x[0] - 1);
    const double gy = 2 * (o.x[1] - 0.5);
    if (std::hypot(gx, gy) < 1e-9) {
      o.converged = true;
      break;
    }
    o.x[0] -= 0.02 * gx;
    o.x[1] -= 0.02 * gy;
  }
  o.cost_final = F(o.x);
  o.status = o.converged ? "CONVERGENCE" : "NO_CONVERGENCE";
  return o;
}

TEST(Multistart, FindsTheGlobalMinimumWhereTheSingleStartFails) {
  const std::vector<double> x0 = {-1.5, 0.0}, lo = {-2.0, -2.0}, hi = {2.0, 2.0};
  const MultistartResult single = RunMultistart(MultistartPoints(x0, lo, hi, 1), 5000, 5000, Descend);
  EXPECT_TRUE(single.final_outcome.converged);
  EXPECT_NEAR(single.final_outcome.x[0], -0.8536, 1e-3);  // the local minimum
  EXPECT_GT(single.final_outcome.cost_final, 0.9);

  const MultistartResult ms = RunMultistart(MultistartPoints(x0, lo, hi, 6), 5000, 5000, Descend);
  ASSERT_EQ(ms.starts.size(), 6u);
  EXPECT_NE(ms.best, 0);
  EXPECT_FALSE(ms.polished);
  EXPECT_NEAR(ms.final_outcome.x[0], 1.0, 1e-6);
  EXPECT_NEAR(ms.final_outcome.x[1], 0.5, 1e-6);
  EXPECT_LT(ms.final_outcome.cost_final, 1e-12);
  EXPECT_GT(ms.starts[0].outcome.cost_final, 0.9);  // every start's outcome is kept
  for (const StartRecord& r : ms.starts) EXPECT_GE(r.outcome.cost_final, ms.final_outcome.cost_final);
}

TEST(Multistart, ScreeningThenPolishOfTheBest) {
  const std::vector<double> x0 = {-1.5, 0.0}, lo = {-2.0, -2.0}, hi = {2.0, 2.0};
  const MultistartResult ms = RunMultistart(MultistartPoints(x0, lo, hi, 6), 20, 5000, Descend);
  for (const StartRecord& r : ms.starts) EXPECT_LE(r.outcome.iterations, 20);
  EXPECT_TRUE(ms.polished);
  EXPECT_TRUE(ms.final_outcome.converged);
  EXPECT_NEAR(ms.final_outcome.x[0], 1.0, 1e-6);
  EXPECT_GT(ms.final_outcome.iterations, 20);  // the screening's and the polish's iterations
  EXPECT_DOUBLE_EQ(ms.final_outcome.cost_initial, ms.starts[ms.best].outcome.cost_initial);
}

// A capped screening ranks starts that are still descending: here start 1 looks better after
// the screen (cost 5 against 10) but start 0, the user's own, polishes deeper (1 against 4).
// Both are polished (index −1 − k) and the lower wins: never worse than a single fit.
TEST(Multistart, TheInitialValuesArePolishedTooAndWinWhenDeeper) {
  std::vector<int> polishes;
  auto scripted = [&](const std::vector<double>& s, int it, int k) {
    LocalOutcome o;
    o.x = s;
    o.cost_initial = 20;
    o.iterations = it;
    if (k >= 0) {
      o.cost_final = k == 0 ? 10 : k == 1 ? 5 : 50;
    } else {
      polishes.push_back(k);
      o.cost_final = k == -1 ? 1 : k == -2 ? 4 : 60;
      o.converged = true;
    }
    return o;
  };
  const std::vector<double> x0 = {0.0}, lo = {-1.0}, hi = {1.0};
  const MultistartResult ms = RunMultistart(MultistartPoints(x0, lo, hi, 3), 5, 50, scripted);
  ASSERT_EQ(polishes.size(), 2u);
  EXPECT_EQ(polishes[0], -2);  // the screen's best first
  EXPECT_EQ(polishes[1], -1);  // then the initial values
  EXPECT_EQ(ms.best, 0);
  EXPECT_EQ(ms.polish_index, -1);
  EXPECT_TRUE(ms.polished);
  EXPECT_DOUBLE_EQ(ms.final_outcome.cost_final, 1.0);
  EXPECT_EQ(ms.final_outcome.iterations, 55);
  // The other way round the screen's best stays: start 0 polished to 6 loses against 4.
  auto worse0 = [&](const std::vector<double>& s, int it, int k) {
    LocalOutcome o = scripted(s, it, k);
    if (k == -1) o.cost_final = 6;
    return o;
  };
  const MultistartResult ms2 = RunMultistart(MultistartPoints(x0, lo, hi, 3), 5, 50, worse0);
  EXPECT_EQ(ms2.best, 1);
  EXPECT_EQ(ms2.polish_index, -2);
  EXPECT_DOUBLE_EQ(ms2.final_outcome.cost_final, 4.0);
}

TEST(Multistart, UnusableStartsAreSkippedAndNoneUsableThrows) {
  const std::vector<double> x0 = {-1.5, 0.0}, lo = {-2.0, -2.0}, hi = {2.0, 2.0};
  auto fails_right = [](const std::vector<double>& s, int it, int k) {
    LocalOutcome o = Descend(s, it, k);
    if (s[0] > -1.5) o.usable = false, o.status = "MODEL_FAILS";  // only start 0 runs
    return o;
  };
  const MultistartResult ms = RunMultistart(MultistartPoints(x0, lo, hi, 4), 5000, 5000, fails_right);
  EXPECT_EQ(ms.best, 0);
  auto none = [](const std::vector<double>& s, int, int) {
    LocalOutcome o;
    o.x = s;
    o.usable = false;
    return o;
  };
  EXPECT_THROW(RunMultistart(MultistartPoints(x0, lo, hi, 3), 10, 10, none), std::runtime_error);
}

}  // namespace
}  // namespace wedgeshift
