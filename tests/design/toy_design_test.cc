// The design search on an analytic nested problem with a known optimum (no simulator), its
// resume after SIGKILL, and the self-locking constraint binding when the friction spread grows.
//
// Toy: design d = (d1, d2) in [0, 2]², two tasks t with a_t = (1, 1.5), friction cases
// μ ∈ {1 − s, 1, 1 + s}. Inner (one calibration c per task serving every case, solved by
// optim/ through Optimise): min_c max_μ (c − μ d1)², whose solution is c* = d1 with value
// (s d1)². Task objective = (s d1)² + (d1 − a_t)² + (d2 − 1)². "Self-locking margin"
// m(d) = 1.5/(1 + s) − d2 >= 0. Outer optimum: Σ_t → d1 = 5/(4 + 4 s²), d2 = min(1, 1.5/(1+s)).
//   s = 0.2: d1 = 1.201923, d2 = 1 (margin 0.25, inactive);
//   s = 0.6: d1 = 0.919118, d2 = 0.9375 (margin 0: binds).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <gtest/gtest.h>

#include "design/design_engine.h"
#include "design/design_model.h"
#include "design/design_store.h"
#include "studies/study_store.h"
#include "tests/core/test_support/expect_input_error.h"
#include "optim/nlp.h"
#include "optim/solver.h"
#include "core/common/samplers.h"

namespace wedgeshift {
namespace {

// min_c aggregate over μ of (c − μ d1)².
class ToyInner : public NlpProblem {
 public:
  ToyInner(double d1, double s, double c0) : d1_(d1), s_(s), c0_(c0) {}
  std::size_t num_variables() const override { return 1; }
  std::vector<std::string> variable_names() const override { return {"c"}; }
  std::vector<std::string> constraint_names() const override { return {}; }
  std::vector<double> lower() const override { return {-5}; }
  std::vector<double> upper() const override { return {5}; }
  std::vector<double> initial() const override { return {c0_}; }
  std::vector<double> scale() const override { return {1}; }
  std::vector<PointValue> EvaluateMany(const std::vector<std::vector<double>>& xs) override {
    std::vector<PointValue> out;
    for (const auto& x : xs) {
      std::vector<double> f;
      for (double mu : {1 - s_, 1.0, 1 + s_}) f.push_back((x[0] - mu * d1_) * (x[0] - mu * d1_));
      PointValue v;
      v.ok = true;
      v.f = AggregateCases(f, "worst", 0);
      out.push_back(v);
    }
    return out;
  }

 private:
  double d1_, s_, c0_;
};

class ToyModel : public DesignModel {
 public:
  explicit ToyModel(double spread) : s_(spread) {}
  std::vector<DesignVariableInfo> variables() const override {
    return {{"d1", 0, 2, false}, {"d2", 0, 2, false}};
  }
  std::vector<std::string> task_names() const override { return {"t1", "t2"}; }
  std::vector<std::string> calibration_names(std::size_t) const override { return {"c"}; }
  std::vector<double> initial_calibration(std::size_t) const override { return {0.0}; }
  TaskOutcome EvaluateTask(std::size_t t, const std::vector<double>& d,
                           const std::vector<double>& warm) const override {
    ++calls;
    if (kill_after > 0 && calls >= kill_after) raise(SIGKILL);
    ToyInner inner(d[0], s_, warm.empty() ? 0.0 : warm[0]);
    OptimOptions o;
    o.solver = "nlopt:LN_COBYLA";
    o.max_evaluations = 200;
    o.tol = 1e-10;
    const OptimResult r = Optimise(&inner, o);
    const double a = t == 0 ? 1.0 : 1.5;
    TaskOutcome out;
    out.ok = r.value.ok;
    out.calibration = r.x;
    out.calibration_objective = r.value.f + (d[0] - a) * (d[0] - a) + (d[1] - 1) * (d[1] - 1);
    out.calibration_violation = 0;
    out.inner_evaluations = r.evaluations;
    out.shift_time_s = out.calibration_objective;
    out.electrical_energy_J = d[1] + 0.1 * d[0];
    out.peak_current_A = 0.5;
    out.current_limit_A = 1.0;
    out.hold_violation = -1;
    out.case_shift_time_s = {out.shift_time_s};
    return out;
  }
  DesignStaticsValue Statics(const std::vector<double>& d) const override {
    return {1.5 / (1 + s_) - d[1]};
  }
  std::vector<double> paper_design() const override { return {0.5, 0.5}; }
  mutable std::atomic<int> calls{0};
  int kill_after = 0;

 private:
  double s_;
};

DesignSettings ToySettings() {
  DesignSettings s;
  DesignObjectiveTerm t;
  t.metric = "calibration_objective";
  s.objective = {t};
  s.margin_min = 0.0;
  s.global = "GN_DIRECT_L";
  s.global_evaluations = 60;
  s.local = "LN_COBYLA";
  s.local_evaluations = 60;
  s.pareto.energy_levels = 2;
  s.pareto.margin_levels = 1;
  s.pareto.polish_evaluations = 5;
  return s;
}

double Expected(double s, double* d1, double* d2) {
  *d1 = 5.0 / (4.0 + 4.0 * s * s);
  *d2 = std::min(1.0, 1.5 / (1.0 + s));
  double f = 0;
  for (double a : {1.0, 1.5}) f += s * s * *d1 * *d1 + (*d1 - a) * (*d1 - a) + (*d2 - 1) * (*d2 - 1);
  return f;
}

TEST(ToyDesign, NestedProblemReachesTheKnownOptimum) {
  ToyModel model(0.2);
  DesignEvaluator ev(&model, ToySettings(), nullptr, 2);
  const DesignResult r = SolveDesign(&ev);
  ASSERT_NE(r.best, nullptr);
  double d1, d2;
  const double f = Expected(0.2, &d1, &d2);
  EXPECT_NEAR(r.best->x[0], d1, 0.01);
  EXPECT_NEAR(r.best->x[1], d2, 0.01);
  EXPECT_NEAR(ev.Objective(*r.best), f, 1e-3);
  EXPECT_LE(ev.Objective(*r.best), ev.Objective(*r.paper));
  // The inner calibration of each task is c* = d1 (the middle of the μ d1 range).
  for (const TaskOutcome& t : r.best->tasks) EXPECT_NEAR(t.calibration[0], r.best->x[0], 1e-3);
  // The analytic value of the robust inner objective at the optimum.
  EXPECT_NEAR(r.best->tasks[0].calibration_objective,
              std::pow(0.2 * r.best->x[0], 2) + std::pow(r.best->x[0] - 1, 2) +
                  std::pow(r.best->x[1] - 1, 2), 1e-6);
  EXPECT_FALSE(r.pareto.empty());
  std::cout << "toy s=0.2: optimum (" << r.best->x[0] << ", " << r.best->x[1] << ") f "
            << ev.Objective(*r.best) << " (analytic (" << d1 << ", " << d2 << ") f " << f
            << "), " << ev.evaluated() << " designs\n";
}

TEST(ToyDesign, SelfLockingConstraintBindsWhenTheSpreadIsRaised) {
  double margin[2], d2s[2];
  const double spreads[2] = {0.2, 0.6};
  for (int k = 0; k < 2; ++k) {
    ToyModel model(spreads[k]);
    DesignEvaluator ev(&model, ToySettings(), nullptr, 1);
    const DesignResult r = SolveDesign(&ev);
    ASSERT_NE(r.best, nullptr);
    double d1, d2;
    Expected(spreads[k], &d1, &d2);
    EXPECT_NEAR(r.best->x[0], d1, 0.01) << "spread " << spreads[k];
    EXPECT_NEAR(r.best->x[1], d2, 0.01) << "spread " << spreads[k];
    margin[k] = r.best->Metric("self_locking_margin_rel");
    d2s[k] = r.best->x[1];
    std::cout << "toy spread " << spreads[k] << ": d = (" << r.best->x[0] << ", " << d2s[k]
              << "), margin " << margin[k] << "\n";
  }
  EXPECT_GT(margin[0], 0.2);             // ±20 %: the margin is slack (0.25)
  EXPECT_NEAR(margin[1], 0.0, 0.01);     // ±60 %: it binds
  EXPECT_GE(margin[1], -1e-6);           // and holds
  EXPECT_LT(d2s[1], d2s[0] - 0.05);      // the optimum moved to keep it
}

void ExpectSameRecords(const DesignEvaluator& a, const DesignEvaluator& b, const std::string& what) {
  ASSERT_EQ(a.Records().size(), b.Records().size()) << what;
  for (std::size_t i = 0; i < a.Records().size(); ++i) {
    const DesignRecord& x = *a.Records()[i];
    const DesignRecord& y = *b.Records()[i];
    EXPECT_EQ(x.x, y.x) << what << " design " << i;
    EXPECT_EQ(x.metrics, y.metrics) << what << " design " << i;
    EXPECT_EQ(x.g, y.g) << what << " design " << i;
    ASSERT_EQ(x.tasks.size(), y.tasks.size()) << what;
    for (std::size_t t = 0; t < x.tasks.size(); ++t)
      EXPECT_EQ(x.tasks[t].calibration, y.tasks[t].calibration) << what << " design " << i;
  }
}

// Kill-and-resume (the design run's restart file): the design on `settings` with `threads`,
// in a child process killed (SIGKILL, from the model) after kills[i] more task runs each, on
// one store, then resumed here. Expected: the uninterrupted run's designs in the same order and
// its optimum, bit for bit, and nothing evaluated twice. Returns how many designs the killed
// runs had stored (the resumed run evaluated the rest).
long ExpectResumeAfterKills(const std::string& tag, const DesignSettings& settings,
                            std::size_t threads, const std::vector<int>& kills,
                            std::size_t* total_out) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (tag + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string store_path = (dir / "designs.sqlite").string();
  // Uninterrupted reference.
  ToyModel ref_model(0.2);
  DesignEvaluator ref(&ref_model, settings, nullptr, 1);
  const DesignResult rr = SolveDesign(&ref);
  const std::size_t total = ref.Records().size();
  *total_out = total;
  for (int kill : kills) {
    const pid_t pid = fork();
    EXPECT_GE(pid, 0);
    if (pid < 0) return -1;
    if (pid == 0) {
      ToyModel m(0.2);
      m.kill_after = kill;
      DesignStore store(store_path, "toy", false);
      DesignEvaluator ev(&m, settings, &store, threads);
      SolveDesign(&ev);
      _exit(0);  // not reached when killed
    }
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "kill after " << kill;
  }
  ToyModel m(0.2);
  DesignStore store(store_path, "toy", false);
  const long stored_before = static_cast<long>(store.All().size());
  DesignEvaluator ev(&m, settings, &store, threads);
  const DesignResult r = SolveDesign(&ev);
  ExpectSameRecords(ev, ref, tag + " resumed");
  for (std::size_t i = 0; i < total && i < ev.Records().size(); ++i)
    EXPECT_EQ(ev.Objective(*ev.Records()[i]), ref.Objective(*ref.Records()[i])) << i;
  EXPECT_EQ(r.best->x, rr.best->x);
  // One write per stored design, and the final session evaluated exactly the ones the killed
  // sessions had not stored.
  EXPECT_EQ(store.TotalWrites(), static_cast<long>(total));
  EXPECT_EQ(static_cast<long>(ev.evaluated()), static_cast<long>(total) - stored_before);
  EXPECT_EQ(static_cast<long>(ev.from_store()), stored_before);
  std::filesystem::remove_all(dir);
  return stored_before;
}

TEST(ToyDesign, ResumesAfterSigkillWithoutLosingOrRedoingDesigns) {
  // Killed four times (after 7, 19, 33 and 100 more task runs: the last past the global stage,
  // where the local start must not see stored designs the path has not reached), resumed each time.
  std::size_t total = 0;
  const long stored_before = ExpectResumeAfterKills("wedgeshift_design_resume", ToySettings(), 1,
                                                    {7, 19, 33, 100}, &total);
  EXPECT_GT(total, 20u);
  EXPECT_GT(stored_before, 10);
}

TEST(ToyDesign, StoreRefusesAnotherProblem) {
  const std::string p = (std::filesystem::temp_directory_path() /
                         ("wedgeshift_design_hash_" + std::to_string(getpid()) + ".sqlite")).string();
  std::filesystem::remove(p);
  { DesignStore a(p, "aaaa", false); }
  try {
    DesignStore b(p, "bbbb", false);
    FAIL() << "expected a refusal";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--restart"), std::string::npos);
  }
  { DesignStore c(p, "bbbb", true); }
  std::filesystem::remove(p);
}

// designs.sqlite and results.sqlite are both io/sqlite_store.h stores: a results store given
// as the design store is refused in one line naming it, and left as it was.
TEST(ToyDesign, StoreRefusesAStudysResultsStore) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("wedgeshift_design_kind_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string p = (dir / "results.sqlite").string();
  {
    StudyStore study(p);
    study.Initialise("h", "s.yaml", "text", {"x"}, {"y"}, 1);
  }
  test_support::ExpectInputError([&] { DesignStore d(p, "toy", false); },
                                 {p + ": not a design store (it holds the table 'results'"});
  StudyStore again(p);
  EXPECT_EQ(again.Meta("study_hash"), "h");
  std::filesystem::remove_all(dir);
}

TEST(ToyDesign, RecordJsonRoundTripsExactly) {
  DesignRecord r;
  r.seq = 3;
  r.x = {0.1, 1.0 / 3.0, 7};
  r.ok = true;
  r.statics.self_locking_margin_rel = 0.123456789012345678;
  TaskOutcome t;
  t.ok = true;
  t.calibration = {M_PI, std::exp(1.0)};
  t.calibration_objective = 2.0 / 3.0;
  t.case_shift_time_s = {0.1, 0.2};
  t.hold_violation = std::nan("");
  r.tasks = {t};
  const DesignRecord b = RecordFromJson(RecordToJson(r));
  EXPECT_EQ(b.x, r.x);
  EXPECT_EQ(b.tasks[0].calibration, t.calibration);
  EXPECT_EQ(b.tasks[0].calibration_objective, t.calibration_objective);
  EXPECT_EQ(b.statics.self_locking_margin_rel, r.statics.self_locking_margin_rel);
  EXPECT_TRUE(std::isnan(b.tasks[0].hold_violation));
}

TEST(ToyDesign, SampledFrictionCasesIncludeNominalAndStayInTheSpread) {
  FrictionSection f;
  f.sampled.samples = 6;
  f.sampled.spread = 0.2;
  f.sampled.seed = 7;
  const std::vector<FrictionCase> c = f.Cases();
  ASSERT_EQ(c.size(), 7u);
  EXPECT_EQ(c[0].s(), 1.0);
  for (const FrictionCase& x : c) {
    EXPECT_GE(x.s(), 0.8);
    EXPECT_LE(x.s(), 1.2);
    EXPECT_EQ(x.s(), x.k());
  }
  const std::vector<FrictionCase> again = f.Cases();
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(again[i].s(), c[i].s());  // seeded
  FrictionSection d;  // default: 0.8, 1, 1.2
  ASSERT_EQ(d.Cases().size(), 3u);
  EXPECT_EQ(d.Cases()[0].s(), 0.8);
  EXPECT_EQ(d.Cases()[2].k(), 1.2);
}

TEST(ToyDesign, AggregationAndNonDominatedFilter) {
  EXPECT_DOUBLE_EQ(AggregateCases({1, 3, 2}, "worst", 0), 3);
  EXPECT_DOUBLE_EQ(AggregateCases({1, 3, 2}, "mean_sd", 0), 2);
  EXPECT_DOUBLE_EQ(AggregateCases({1, 3, 2}, "mean_sd", 1.5), 2 + 1.5 * std::sqrt(2.0 / 3.0));
  // Three records: b dominates c (faster, less energy, more margin); a and b trade off.
  DesignRecord a, b, c;
  a.metrics = {1, 5, 0, -0.1, 0.1};
  b.metrics = {2, 3, 0, -0.2, 0.2};
  c.metrics = {3, 4, 0, -0.1, 0.1};
  std::vector<ParetoPoint> pts(3);
  pts[0].record = &a;
  pts[1].record = &b;
  pts[2].record = &c;
  MarkNonDominated(&pts);
  EXPECT_TRUE(pts[0].non_dominated);
  EXPECT_TRUE(pts[1].non_dominated);
  EXPECT_FALSE(pts[2].non_dominated);
}


// --- The sampled global stage: one batch of designs evaluated in parallel (threads here; the
// MPI ranks in design_batch_cli_test.cc), every design warm-started from the designs before
// the batch only, so neither the thread count nor the order results arrive in changes a bit.

DesignSettings SampledToySettings() {
  DesignSettings s = ToySettings();
  s.global = "sampled";
  s.sampler = "sobol";
  s.sampler_seed = 7;
  s.global_evaluations = 16;
  return s;
}

TEST(ToyDesign, SampledBatchOnThreadsMatchesSequentialBitForBit) {
  ToyModel m1(0.2), m4(0.2), mr(0.2);
  DesignEvaluator seq(&m1, SampledToySettings(), nullptr, 1);
  DesignEvaluator thr(&m4, SampledToySettings(), nullptr, 4);
  DesignEvaluator rev(&mr, SampledToySettings(), nullptr, 1);
  // Results arriving in reverse order (as MPI ranks may deliver them).
  rev.set_batch_runner([](const DesignModel& model, const std::vector<DesignJob>& jobs,
                          const std::function<void(std::size_t, DesignRecord)>& done) {
    for (std::size_t i = jobs.size(); i-- > 0;) done(i, RunDesignJob(model, jobs[i], 1));
  });
  const DesignResult a = SolveDesign(&seq), b = SolveDesign(&thr), c = SolveDesign(&rev);
  EXPECT_EQ(a.global_status, "SAMPLED sobol");
  EXPECT_EQ(a.global_evaluations, 16u);
  ExpectSameRecords(seq, thr, "4 threads");
  ExpectSameRecords(seq, rev, "reversed arrival");
  ASSERT_NE(a.best, nullptr);
  EXPECT_EQ(a.best->x, b.best->x);
  EXPECT_EQ(a.best->x, c.best->x);
  // The 16 batch designs are the scrambled Sobol' points over the bounds [0, 2]², in order
  // after the paper design.
  const UnitPoints u = SobolPoints(2, 16, true, 7);
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_EQ(seq.Records()[1 + i]->x[0], 0 + u[i][0] * 2) << i;
    EXPECT_EQ(seq.Records()[1 + i]->x[1], 0 + u[i][1] * 2) << i;
  }
}

TEST(ToyDesign, SampledGlobalThenPolishReachesTheKnownOptimum) {
  ToyModel model(0.2);
  DesignSettings s = SampledToySettings();
  s.global_evaluations = 32;
  DesignEvaluator ev(&model, s, nullptr, 2);
  const DesignResult r = SolveDesign(&ev);
  ASSERT_NE(r.best, nullptr);
  double d1, d2;
  const double f = Expected(0.2, &d1, &d2);
  EXPECT_NEAR(r.best->x[0], d1, 0.01);
  EXPECT_NEAR(r.best->x[1], d2, 0.01);
  EXPECT_NEAR(ev.Objective(*r.best), f, 1e-3);
  // LHS as the sampler: the same optimum.
  ToyModel m2(0.2);
  s.sampler = "lhs";
  DesignEvaluator ev2(&m2, s, nullptr, 2);
  const DesignResult r2 = SolveDesign(&ev2);
  ASSERT_NE(r2.best, nullptr);
  EXPECT_NEAR(r2.best->x[0], d1, 0.01);
  EXPECT_NEAR(r2.best->x[1], d2, 0.01);
}

TEST(ToyDesign, SampledBatchResumesMidBatchAfterSigkill) {
  // The paper design is 2 task runs and the batch 32: killed inside the batch (on 2 threads),
  // again inside it, then in the local polish.
  std::size_t total = 0;
  const long stored_before = ExpectResumeAfterKills("wedgeshift_design_batch_resume",
                                                    SampledToySettings(), 2, {9, 11, 30}, &total);
  EXPECT_GT(stored_before, 4);
  EXPECT_LT(stored_before, static_cast<long>(total));
}

// A batch on several threads finishes out of order: a run killed inside it can have stored a
// later design of the batch and not an earlier one. Resumed from such a store (built here from
// an uninterrupted run's store, without the batch's third design and everything after its
// fifth), the run must give the missing design its own place, not renumber the stored ones.
TEST(ToyDesign, ResumesFromABatchStoredOutOfOrder) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("wedgeshift_design_gap_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ToyModel ref_model(0.2);
  DesignStore full((dir / "full.sqlite").string(), "toy", false);
  DesignEvaluator ref(&ref_model, SampledToySettings(), &full, 2);
  const DesignResult rr = SolveDesign(&ref);
  DesignStore gap((dir / "gap.sqlite").string(), "toy", false);
  std::size_t copied = 0;
  for (const auto& [key, rec] : full.All())
    if (rec.seq <= 5 && rec.seq != 3) {
      gap.Put(key, rec);
      ++copied;
    }
  ASSERT_EQ(copied, 5u);
  ToyModel m(0.2);
  DesignEvaluator ev(&m, SampledToySettings(), &gap, 2);
  const DesignResult r = SolveDesign(&ev);
  ExpectSameRecords(ev, ref, "resumed over a gap");
  for (std::size_t i = 0; i < ev.Records().size(); ++i) EXPECT_EQ(ev.Records()[i]->seq, i);
  EXPECT_EQ(r.best->x, rr.best->x);
  EXPECT_EQ(static_cast<long>(ev.from_store()), 5);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wedgeshift
