// solver: auto with its basins polished in parallel (optim/auto_solver.cc): the same answer,
// counts, stages and history for any number of concurrent callers the problem takes (the
// sequential run's), never more callers at once than the problem allows, the global basin of
// a four-well problem found from the worst start, and the shift problem on one thread and on
// two giving the same calibration.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "optim/nlp.h"
#include "optim/shift_problem.h"
#include "optim/solver.h"

namespace wedgeshift {
namespace {

// f = Σ_i (x_i² − 1)² + c_i x_i on [−2, 2]², c = (0.3, 0.2): a well near ±1 in each variable,
// four basins; the global one near (−1.04, −1.02), the worst near (+0.96, +0.97). One
// constraint x_0 − x_1 <= 1.5 (it cuts into the (+1, −1) basin, inactive at the optimum), so
// the local method runs inside AUGLAG. EvaluateMany and GradientMany are pure functions of x
// (safe from several threads); the count of callers at once is recorded.
class FourWells : public NlpProblem {
 public:
  // offset: added to f (a problem whose objective is positive everywhere).
  explicit FourWells(std::size_t concurrency, bool gradients = true, double offset = 0.0)
      : concurrency_(concurrency), gradients_(gradients), offset_(offset) {}
  std::size_t num_variables() const override { return 2; }
  std::vector<std::string> variable_names() const override { return {"x0", "x1"}; }
  std::vector<std::string> constraint_names() const override { return {"x0 - x1 <= 1.5"}; }
  std::vector<double> lower() const override { return {-2.0, -2.0}; }
  std::vector<double> upper() const override { return {2.0, 2.0}; }
  std::vector<double> initial() const override { return {1.2, 1.2}; }
  std::vector<double> scale() const override { return {1.0, 1.0}; }
  std::size_t concurrency() const override { return concurrency_; }
  std::vector<PointValue> EvaluateMany(const std::vector<std::vector<double>>& xs) override {
    const Caller c(this);
    std::vector<PointValue> out;
    for (const auto& x : xs) out.push_back(Value(x));
    return out;
  }
  bool HasGradients() const override { return gradients_; }
  std::vector<PointGradient> GradientMany(const std::vector<std::vector<double>>& xs) override {
    const Caller c(this);
    std::vector<PointGradient> out;
    for (const auto& x : xs) {
      PointGradient g;
      g.value = Value(x);
      g.exact = true;
      g.df = {4 * x[0] * (x[0] * x[0] - 1) + kC[0], 4 * x[1] * (x[1] * x[1] - 1) + kC[1]};
      g.dg = {1.0, -1.0};
      out.push_back(g);
    }
    return out;
  }
  // The global minimum: per variable, Newton on 4x(x² − 1) + c = 0 from −1.
  static double Minimum() {
    double f = 0.0;
    for (double c : kC) {
      double x = -1.0;
      for (int k = 0; k < 50; ++k) x -= (4 * x * (x * x - 1) + c) / (12 * x * x - 4);
      f += (x * x - 1) * (x * x - 1) + c * x;
    }
    return f;
  }
  std::size_t max_callers() const { return max_callers_; }

 private:
  static constexpr double kC[2] = {0.3, 0.2};
  struct Caller {
    explicit Caller(FourWells* p) : p_(p) {
      const std::size_t now = ++p_->callers_;
      std::size_t seen = p_->max_callers_.load();
      while (now > seen && !p_->max_callers_.compare_exchange_weak(seen, now)) {
      }
    }
    ~Caller() { --p_->callers_; }
    FourWells* p_;
  };
  PointValue Value(const std::vector<double>& x) const {
    PointValue v;
    v.ok = true;
    v.f = offset_;
    for (int i = 0; i < 2; ++i) v.f += (x[i] * x[i] - 1) * (x[i] * x[i] - 1) + kC[i] * x[i];
    v.g = {x[0] - x[1] - 1.5};
    return v;
  }
  std::size_t concurrency_;
  bool gradients_;
  double offset_;
  std::atomic<std::size_t> callers_{0}, max_callers_{0};
};

OptimOptions Auto(std::size_t starts) {
  OptimOptions o;  // the default solver
  o.starts = starts;
  o.max_evaluations = 150;
  o.tol = 1e-8;
  return o;
}

bool SameNumber(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

TEST(AutoParallel, TheSameRunForAnyNumberOfConcurrentCallers) {
  for (bool gradients : {true, false})
    for (std::size_t starts : {0u, 1u, 4u, 6u}) {
      FourWells seq(1, gradients);
      const OptimResult a = Optimise(&seq, Auto(starts));
      EXPECT_EQ(seq.max_callers(), 1u) << "concurrency 1: calls never overlap";
      for (std::size_t lanes : {2u, 3u, 8u}) {
        FourWells par(lanes, gradients);
        const OptimResult b = Optimise(&par, Auto(starts));
        EXPECT_LE(par.max_callers(), lanes);
        const std::string at = "starts " + std::to_string(starts) + ", " +
                               std::to_string(lanes) + " callers, gradients " +
                               std::to_string(gradients);
        ASSERT_TRUE(a.feasible && b.feasible) << at;
        EXPECT_EQ(a.x, b.x) << at;
        EXPECT_EQ(a.value.f, b.value.f) << at;
        EXPECT_EQ(a.evaluations, b.evaluations) << at;
        EXPECT_EQ(a.exact_gradients, b.exact_gradients) << at;
        EXPECT_EQ(a.iterations, b.iterations) << at;
        EXPECT_EQ(a.status, b.status) << at;
        ASSERT_EQ(a.stages.size(), b.stages.size()) << at;
        for (std::size_t k = 0; k < a.stages.size(); ++k) {
          EXPECT_EQ(a.stages[k].name, b.stages[k].name) << at;
          EXPECT_EQ(a.stages[k].start, b.stages[k].start) << at;
          EXPECT_EQ(a.stages[k].evaluations, b.stages[k].evaluations) << at << " stage " << k;
          EXPECT_EQ(a.stages[k].exact_gradients, b.stages[k].exact_gradients) << at;
          EXPECT_EQ(a.stages[k].x, b.stages[k].x) << at << " stage " << k;
        }
        // history.csv: the sequential run's rows (the golden check compares them).
        ASSERT_EQ(a.history.size(), b.history.size()) << at;
        for (std::size_t k = 0; k < a.history.size(); ++k) {
          EXPECT_EQ(a.history[k].evaluations, b.history[k].evaluations) << at << " row " << k;
          EXPECT_EQ(a.history[k].exact_gradients, b.history[k].exact_gradients) << at;
          EXPECT_EQ(a.history[k].start, b.history[k].start) << at;
          EXPECT_TRUE(SameNumber(a.history[k].objective, b.history[k].objective)) << at;
          EXPECT_TRUE(SameNumber(a.history[k].best_feasible, b.history[k].best_feasible)) << at;
        }
        // The history's running counts only grow, and end at the run's.
        for (std::size_t k = 1; k < b.history.size(); ++k)
          EXPECT_GE(b.history[k].evaluations, b.history[k - 1].evaluations) << at << " row " << k;
        if (!b.history.empty()) EXPECT_LE(b.history.back().evaluations, b.evaluations);
      }
    }
}

TEST(AutoParallel, FindsTheGlobalWellFromTheWorstStart) {
  FourWells local_p(1);
  OptimOptions lo = Auto(1);
  lo.solver = "nlopt:LN_BOBYQA";
  const OptimResult local = Optimise(&local_p, lo);
  ASSERT_TRUE(local.feasible);
  EXPECT_GT(local.value.f, FourWells::Minimum() + 0.5)
      << "a local method from (1.2, 1.2) must stay in its well, else the test shows nothing";
  FourWells p(2);
  const OptimResult r = Optimise(&p, Auto(0));
  ASSERT_TRUE(r.feasible) << r.status;
  EXPECT_NEAR(r.value.f, FourWells::Minimum(), 1e-6) << r.status;
  EXPECT_LT(r.x[0], 0.0);
  EXPECT_LT(r.x[1], 0.0);
  // The stages: the sample, a local round per basin, restart and ipopt for the finalists.
  std::size_t locals = 0, restarts = 0, ipopts = 0;
  for (const StageResult& s : r.stages) {
    locals += s.name == "local";
    restarts += s.name == "restart";
    ipopts += s.name == "ipopt";
  }
  EXPECT_EQ(locals, kAutoBasins);
  EXPECT_EQ(restarts, kAutoFinalists);
  EXPECT_EQ(ipopts, kAutoFinalists);
}

// The finalists (restart and ipopt stages) are basin 0 and the best others by their local
// round's answer (feasible first), kAutoFinalists in all, a third only within 1 % of the
// round's best.
TEST(AutoParallel, TheFinalistsAreBasinZeroAndTheBestOfTheLocalRound) {
  FourWells p(2, true, 2.0);
  const OptimResult r = Optimise(&p, Auto(0));
  ASSERT_TRUE(r.feasible) << r.status;
  std::vector<std::pair<double, std::size_t>> round;  // (local answer, basin), basins >= 1
  std::vector<std::size_t> finalists;
  for (const StageResult& s : r.stages) {
    if (s.name == "local" && s.start > 0)
      round.push_back({s.feasible ? s.value.f : std::numeric_limits<double>::infinity(), s.start});
    if (s.name == "restart") finalists.push_back(s.start);
  }
  ASSERT_GE(round.size() + 1, kAutoFinalists) << "the test needs more basins than finalists";
  std::stable_sort(round.begin(), round.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  // After the first other, a finalist only within 1 % of the local round's best (basin 0's
  // included).
  double round_best = round.front().first;
  for (const StageResult& s : r.stages)
    if (s.name == "local" && s.start == 0 && s.feasible) round_best = std::min(round_best, s.value.f);
  std::vector<std::size_t> expected = {0};
  for (std::size_t k = 0; k + 1 < kAutoFinalists; ++k)
    if (k == 0 || round[k].first <= round_best + 0.01 * std::max(1.0, std::abs(round_best)))
      expected.push_back(round[k].second);
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(finalists, expected);
}

// Ipopt runs on basin 0 (the `starts` 1 run) and on the other finalist whose restarts ended
// best, only where that beats basin 0's; the other finalists' Ipopt stages say why they were
// skipped.
TEST(AutoParallel, IpoptPolishesBasinZeroAndTheBestFinalistOnly) {
  for (std::size_t starts : {0u, 3u, 4u}) {
    FourWells p(2, true, 2.0);
    const OptimResult r = Optimise(&p, Auto(starts));
    ASSERT_TRUE(r.feasible) << r.status;
    std::map<std::size_t, double> best;  // finalist -> best of its local and restart stages
    std::map<std::size_t, std::string> ipopt;
    std::vector<std::size_t> restarts;
    for (const StageResult& s : r.stages) {
      if ((s.name == "local" || s.name == "restart") && s.feasible) {
        auto it = best.find(s.start);
        if (it == best.end()) it = best.emplace(s.start, s.value.f).first;
        it->second = std::min(it->second, s.value.f);
      }
      if (s.name == "ipopt") ipopt[s.start] = s.status;
      if (s.name == "restart") restarts.push_back(s.start);
    }
    const std::string at = "starts " + std::to_string(starts);
    ASSERT_EQ(ipopt.size(), restarts.size()) << at << ": an ipopt stage per finalist";
    ASSERT_TRUE(ipopt.count(0)) << at;
    EXPECT_EQ(ipopt[0].rfind("skipped: basin", 0), std::string::npos) << at << ": " << ipopt[0];
    std::size_t polish = 0;
    for (const auto& [b, status] : ipopt)
      if (b != 0 && best.count(b) && best[b] < (polish == 0 ? best[0] : best[polish])) polish = b;
    for (const auto& [b, status] : ipopt) {
      if (b == 0) continue;
      if (b == polish)
        EXPECT_EQ(status.rfind("skipped: basin", 0), std::string::npos) << at << " basin " << b;
      else
        EXPECT_EQ(status, "skipped: basin " + std::to_string(polish) + "'s restarts ended better")
            << at << " basin " << b;
    }
  }
}

// The race's local round stops at half of a basin's local share for the first four basins and
// at a quarter for the later ones (the worse samples): with 20 evaluations per basin (Ipopt
// possible: a local share of 16) the first four may spend 8 each, the others 4.
TEST(AutoParallel, TheLaterBasinsStopTheirLocalRoundEarlier) {
  FourWells p(2);
  OptimOptions o = Auto(8);
  o.max_evaluations = 20;
  const OptimResult r = Optimise(&p, o);
  std::size_t later = 0, first_max = 0;
  for (const StageResult& s : r.stages) {
    if (s.name != "local") continue;
    if (s.start < 4) {
      EXPECT_LE(s.evaluations, 8u) << "basin " << s.start;
      first_max = std::max(first_max, s.evaluations);
    } else {
      EXPECT_LE(s.evaluations, 4u) << "basin " << s.start;
      ++later;
    }
  }
  EXPECT_GT(first_max, 4u) << "the first basins' runs must reach past the later cap, else the test shows nothing";
  EXPECT_GT(later, 0u) << "the test needs more than four basins";
}

// `starts` k runs the `starts` 1 run inside it: basin 0 (the best sample or the start) with
// its local round, restarts and Ipopt stage at the same points and the same cost, so the
// answer is never worse (issue 22: --starts 1..32 never worse than --starts 1).
void ExpectBasinZeroOfOneStart(const OptimResult& one, const OptimResult& r, const std::string& at) {
  std::vector<const StageResult*> a, b;
  for (const StageResult& s : one.stages)
    if (s.name != "sample") a.push_back(&s);
  for (const StageResult& s : r.stages)
    if (s.name != "sample" && s.start == 0) b.push_back(&s);
  ASSERT_EQ(a.size(), 3u) << at << ": one basin: local, restart, ipopt";
  ASSERT_EQ(a.size(), b.size()) << at;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k]->name, b[k]->name) << at;
    EXPECT_EQ(a[k]->status, b[k]->status) << at << " " << a[k]->name;
    EXPECT_EQ(a[k]->x, b[k]->x) << at << " " << a[k]->name;
    EXPECT_EQ(a[k]->evaluations, b[k]->evaluations) << at << " " << a[k]->name;
    EXPECT_EQ(a[k]->exact_gradients, b[k]->exact_gradients) << at << " " << a[k]->name;
  }
  EXPECT_LE(r.value.f, one.value.f) << at;
  EXPECT_EQ(r.failed_starts, 0u) << at;
}

TEST(AutoParallel, MoreBasinsRunTheOneBasinRunAndAreNeverWorse) {
  for (bool gradients : {true, false}) {
    FourWells p1(2, gradients, 2.0);
    const OptimResult one = Optimise(&p1, Auto(1));
    ASSERT_TRUE(one.feasible);
    for (std::size_t k : {2u, 3u, 8u, 32u}) {
      FourWells p(2, gradients, 2.0);
      const OptimResult r = Optimise(&p, Auto(k));
      ASSERT_TRUE(r.feasible) << k;
      ExpectBasinZeroOfOneStart(one, r, "starts " + std::to_string(k) + ", gradients " +
                                            std::to_string(gradients));
    }
  }
}

// The progress line (the optimise command's) during the parallel rounds: the running counts
// of every basin together, never past the run's, and the best feasible objective so far,
// never below the answer and never rising.
TEST(AutoParallel, TheProgressLineCountsEveryBasin) {
  for (std::size_t lanes : {1u, 2u}) {
    FourWells p(lanes, true, 2.0);  // f > 1.4 everywhere: a spurious 0 would show
    std::mutex m;
    std::vector<HistoryRow> rows;
    const OptimResult r = Optimise(&p, Auto(4), [&](const HistoryRow& h) {
      std::lock_guard<std::mutex> lock(m);
      rows.push_back(h);
    });
    ASSERT_TRUE(r.feasible);
    ASSERT_FALSE(rows.empty());
    double best = std::numeric_limits<double>::infinity();
    std::size_t spent = 0;
    for (const HistoryRow& h : rows) {
      EXPECT_LE(h.evaluations + h.exact_gradients, r.evaluations + r.exact_gradients);
      EXPECT_GE(h.evaluations + h.exact_gradients, spent) << "the counts only grow";
      spent = h.evaluations + h.exact_gradients;
      if (std::isnan(h.best_feasible)) continue;
      EXPECT_GE(h.best_feasible, r.value.f - 1e-12) << lanes << " lanes";
      EXPECT_LE(h.best_feasible, best) << lanes << " lanes";
      best = h.best_feasible;
    }
  }
}

// The shipped 1->2 problem file (data/optim/upshift_1_2_slope_a.yaml).
std::string ShippedOneTwoProblem() {
  return (std::filesystem::path(WEDGESHIFT_SOURCE_DIR) / "data/optim/upshift_1_2_slope_a.yaml")
      .string();
}

// The shift problem on two threads (two basins at once, each on its own leased slot) gives
// the one-thread run: same calibration, objective, counts.
TEST(AutoParallel, ShiftProblemTwoThreadsEqualOne) {
  const std::string file = ShippedOneTwoProblem();
  const ProblemFile pf = LoadProblemFile(file);
  OptimOptions o;
  o.samples = 12;
  o.starts = 2;
  o.max_evaluations = 40;
  ShiftProblem one(pf, file, 1), two(pf, file, 2);
  ASSERT_EQ(one.concurrency(), 1u);
  ASSERT_EQ(two.concurrency(), 2u);
  const OptimResult a = Optimise(&one, o), b = Optimise(&two, o);
  ASSERT_TRUE(a.feasible) << a.status;
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.value.f, b.value.f);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.exact_gradients, b.exact_gradients);
  EXPECT_EQ(a.status, b.status);
  EXPECT_LT(a.value.f, a.value0.f) << "auto improves on the hand calibration";
}

// The same on the shipped 1->2 problem (a small budget): `starts` 4 runs the `starts` 1 run's
// basin inside it and ends no worse.
TEST(AutoParallel, ShiftProblemMoreStartsRunTheOneStartRun) {
  const std::string file = ShippedOneTwoProblem();
  const ProblemFile pf = LoadProblemFile(file);
  OptimOptions o;
  o.samples = 12;
  o.max_evaluations = 30;
  o.starts = 1;
  ShiftProblem p1(pf, file, 2), p4(pf, file, 2);
  const OptimResult one = Optimise(&p1, o);
  o.starts = 4;
  const OptimResult four = Optimise(&p4, o);
  ASSERT_TRUE(one.feasible) << one.status;
  ExpectBasinZeroOfOneStart(one, four, "shift problem, starts 4");
}

}  // namespace
}  // namespace wedgeshift
