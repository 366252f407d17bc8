// The study's analysis files from a store filled with a function of known indices (issue 21
// §6: a planted swap of S1 and ST in the study analysis, and Morris μ* without its absolute
// value at the report, passed every test: the analysis unit tests call ComputeSobol and
// ComputeMorris directly, never the sensitivity.csv a user reads). Here sensitivity.csv of a
// Saltelli study of the Ishigami function must hold the analytic S1 and ST in its S1 and ST
// columns, and that of a Morris study of a linear function |coefficient| as μ*. Also: a resumed
// study re-queues every point the store lacks, holes included; the design bounds of §3.
#include "studies/study_report.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "studies/design.h"
#include "studies/study_runner.h"
#include "studies/study_spec.h"
#include "studies/study_store.h"
#include "io/sqlite_store.h"
#include "tests/core/test_support/expect_input_error.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
const std::string kSource = WEDGESHIFT_SOURCE_DIR;

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) out.push_back(c);
  return out;
}

// sensitivity.csv as [variable][column name] for output `out`.
std::map<std::string, std::map<std::string, double>> Sensitivity(const fs::path& csv, const std::string& out) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = Cells(line);
  std::map<std::string, std::map<std::string, double>> t;
  while (std::getline(in, line)) {
    const std::vector<std::string> c = Cells(line);
    if (c.size() != head.size() || c[0] != out) continue;
    for (std::size_t j = 2; j < c.size(); ++j)
      t[c[1]][head[j]] = c[j].empty() ? std::nan("") : std::stod(c[j]);
  }
  return t;
}

class StudyReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("wedgeshift_study_report_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  // A study of three variables on [-π, π] with `sampler`, its store filled with f(x).
  template <class F>
  void Run(const std::string& sampler, F f) {
    const std::string pi = "3.141592653589793";
    const std::string text =
        "name: analytic\nscenarios: [{label: s, file: none.yaml}]\nvariables:\n"
        "  - {name: x1, path: a.x1, range: {min: -" + pi + ", max: " + pi + "}}\n"
        "  - {name: x2, path: a.x2, range: {min: -" + pi + ", max: " + pi + "}}\n"
        "  - {name: x3, path: a.x3, range: {min: -" + pi + ", max: " + pi + "}}\n"
        "sampler: " + sampler + "\noutputs: [y]\n";
    spec_ = ParseStudyText(text, (dir_ / "study.yaml").string());
    design_ = BuildDesign(spec_);
    StudyStore store((dir_ / "results.sqlite").string());
    store.Initialise("h", "study.yaml", text, spec_.InputColumns(), spec_.OutputColumns(), design_.size());
    std::vector<EvalResult> rows;
    for (long i = 0; i < design_.size(); ++i) {
      EvalResult r;
      r.point = i;
      const auto& v = design_.values[i];
      r.outputs = {f(v[0], v[1], v[2])};
      rows.push_back(r);
    }
    store.Write(rows, design_.values);
    PublishStudyExports(spec_, design_, store, dir_.string());
  }
  StudySpec spec_;
  StudyDesign design_;
  fs::path dir_;
};

TEST_F(StudyReportTest, SensitivityCsvHoldsTheIshigamiFirstOrderAndTotalIndicesInTheirColumns) {
  const double a = 7, b = 0.1, pi = M_PI;
  Run("{kind: saltelli, points: 4096, seed: 11, bootstrap: 200}", [&](double x1, double x2, double x3) {
    return std::sin(x1) + a * std::sin(x2) * std::sin(x2) + b * std::pow(x3, 4) * std::sin(x1);
  });
  // Ishigami & Homma (1990): S1 = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437).
  const double V1 = 0.5 * std::pow(1 + b * std::pow(pi, 4) / 5, 2), V2 = a * a / 8;
  const double V13 = b * b * std::pow(pi, 8) * (1.0 / 18 - 1.0 / 50), V = V1 + V2 + V13;
  const std::map<std::string, double> S1 = {{"x1", V1 / V}, {"x2", V2 / V}, {"x3", 0.0}};
  const std::map<std::string, double> ST = {{"x1", (V1 + V13) / V}, {"x2", V2 / V}, {"x3", V13 / V}};
  const auto t = Sensitivity(dir_ / "sensitivity.csv", "s.y");
  ASSERT_EQ(t.size(), 3u);
  for (const auto& [x, row] : t) {
    EXPECT_NEAR(row.at("S1"), S1.at(x), 0.05) << x;
    EXPECT_NEAR(row.at("ST"), ST.at(x), 0.05) << x;
    EXPECT_LE(row.at("S1_lo"), S1.at(x)) << x;
    EXPECT_GE(row.at("S1_hi"), S1.at(x)) << x;
    EXPECT_LE(row.at("ST_lo"), ST.at(x)) << x;
    EXPECT_GE(row.at("ST_hi"), ST.at(x)) << x;
  }
  // x3 acts only through its interaction with x1: no first-order share, a quarter in total.
  EXPECT_LT(t.at("x3").at("S1"), 0.05);
  EXPECT_GT(t.at("x3").at("ST"), 0.2);
}

TEST_F(StudyReportTest, SensitivityCsvHoldsMorrisMuStarAsTheMeanAbsoluteEffect) {
  // Linear: every elementary effect of x_k is c_k per unit coordinate (2π per unit of x).
  Run("{kind: morris, points: 12, seed: 3, morris_levels: 4}",
      [](double x1, double x2, double x3) { return 3 * x1 - 2 * x2 + 0 * x3; });
  const auto t = Sensitivity(dir_ / "sensitivity.csv", "s.y");
  const double u = 2 * M_PI;  // x per unit coordinate
  EXPECT_NEAR(t.at("x1").at("mu_star"), 3 * u, 1e-9);
  EXPECT_NEAR(t.at("x2").at("mu_star"), 2 * u, 1e-9) << "mu* is the mean of |effect|";
  EXPECT_NEAR(t.at("x2").at("mu"), -2 * u, 1e-9);
  EXPECT_NEAR(t.at("x3").at("mu_star"), 0, 1e-9);
}

TEST_F(StudyReportTest, ParetoCsvKeepsTiesAndDropsTheWeaklyDominated) {
  // Both minimised: y1 = x1, y2 = max(x2, 2) on a 3 x 3 grid. (1, 2) comes twice (x2 = 1 and
  // 2): equal points do not dominate each other, so both stay; (1, 3) ties on y1 and is worse
  // on y2, so it goes. Dominance with >= (or <=) in place of > (<) breaks one or the other.
  const std::string text =
      "name: pareto\nscenarios: [{label: s, file: none.yaml}]\nvariables:\n"
      "  - {name: x1, path: a.x1, levels: [1, 2, 3]}\n"
      "  - {name: x2, path: a.x2, levels: [1, 2, 3]}\n"
      "sampler: {kind: full_factorial}\noutputs: [y1, y2]\n"
      "objectives: [{output: s.y1, sense: min}, {output: s.y2, sense: min}]\n";
  const StudySpec spec = ParseStudyText(text, (dir_ / "study.yaml").string());
  const StudyDesign design = BuildDesign(spec);
  StudyStore store((dir_ / "results.sqlite").string());
  store.Initialise("h", "study.yaml", text, spec.InputColumns(), spec.OutputColumns(), design.size());
  std::vector<EvalResult> rows;
  for (long i = 0; i < design.size(); ++i) {
    EvalResult r;
    r.point = i;
    r.outputs = {design.values[i][0], std::max(design.values[i][1], 2.0)};
    rows.push_back(r);
  }
  store.Write(rows, design.values);
  PublishStudyExports(spec, design, store, dir_.string());
  std::ifstream in(dir_ / "pareto.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> front;
  while (std::getline(in, line)) front.push_back(line);
  ASSERT_EQ(front.size(), 2u) << "the two (1, 2) points";
  for (const std::string& f : front) {
    const std::vector<std::string> c = Cells(f);
    ASSERT_EQ(c.size(), 5u) << f;
    EXPECT_EQ(c[3], "1") << f;
    EXPECT_EQ(c[4], "2") << f;
  }
}

TEST_F(StudyReportTest, LatinHypercubeValuesFillEveryStratumOfTheirRange) {
  Run("{kind: lhs, points: 97, seed: 5, maximin_candidates: 4}", [](double, double, double) { return 0.0; });
  for (int k = 0; k < 3; ++k) {
    std::set<long> strata;
    for (const auto& v : design_.values)
      strata.insert(static_cast<long>(std::floor((v[k] + M_PI) / (2 * M_PI) * 97)));
    EXPECT_EQ(strata.size(), 97u) << "x" << k + 1;
  }
}

TEST(StudyResume, EveryPointTheStoreLacksIsRequeuedHolesIncluded) {
  // A killed run stores points out of order (in-flight ones are lost): 0, 1, 2, 5, 6 of 10.
  const fs::path out = fs::temp_directory_path() / ("wedgeshift_resume_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string study = (fs::path(out) / "study.yaml").string();
  fs::create_directories(out);
  {
    std::ifstream in(kSource + "/data/studies/alpha_n_shift_only_1_2.yaml");
    std::stringstream s;
    s << in.rdbuf();
    std::string t = s.str();
    const std::string scen = "../scenarios/", sampler = "points: 1000, seed: 7, maximin_candidates: 5";
    t.replace(t.find(scen), scen.size(), kSource + "/data/scenarios/");
    t.replace(t.find(sampler), sampler.size(), "points: 10, seed: 7");
    std::ofstream(study) << t;
  }
  StudyOptions opt;
  opt.study_file = study;
  opt.out_dir = (out / "run").string();
  {
    PreparedStudy p = PrepareStudy(opt, true);
    ASSERT_EQ(p.pending.size(), 10u);
    std::vector<EvalResult> rows;
    std::vector<std::vector<double>> inputs;
    for (long i : {0L, 1L, 2L, 5L, 6L}) {
      EvalResult r;
      r.point = i;
      r.outputs.assign(p.spec.OutputColumns().size(), 1.0);
      rows.push_back(r);
      inputs.push_back(p.design.values[i]);
    }
    p.store->Write(rows, inputs);
  }
  const PreparedStudy again = PrepareStudy(opt, true);
  EXPECT_EQ(again.pending, (std::vector<long>{3, 4, 7, 8, 9}));
  EXPECT_EQ(again.done_before, 5);
  fs::remove_all(out);
}

TEST(StudyDesignSize, GridsAndPointCountsAreBoundedBeforeTheDesignIsBuilt) {
  const std::string base =
      "name: t\nscenarios: [a.yaml]\nvariables:\n"
      "  - {name: a, path: x.a, range: {min: 0, max: 1}}\n"
      "  - {name: b, path: x.b, range: {min: 0, max: 1}}\n"
      "outputs: [y]\n";
  using test_support::ExpectInputError;
  ExpectInputError([&] { ParseStudyText(base + "sampler: {kind: full_factorial, grid_levels: 10000}\n", "s.yaml"); },
                   {"s.yaml", "sampler", "1e+08 points", "grid_levels", "limit of 1000000"});
  ExpectInputError([&] { ParseStudyText(base + "sampler: {kind: lhs, points: 10000000}\n", "s.yaml"); },
                   {"s.yaml", "sampler", "sampler.points = 10000000", "limit of 1000000"});
  ExpectInputError([&] { ParseStudyText(base + "sampler: {kind: lhs, points: 50000, maximin_candidates: 5}\n", "s.yaml"); },
                   {"s.yaml", "sampler.maximin_candidates", "at most 20000 points"});
  ExpectInputError([&] { ParseStudyText(base + "sampler: {kind: saltelli, points: 300000}\n", "s.yaml"); },
                   {"s.yaml", "sampler", "1.2e+06 points", "(2 variables + 2)"});
  EXPECT_NO_THROW(ParseStudyText(base + "sampler: {kind: full_factorial, grid_levels: 1000}\n", "s.yaml"));
}

// results.sqlite is an io/sqlite_store.h store: a file of another kind (a design run's
// designs.sqlite) or one that is not SQLite is refused in one line naming it, before the
// study's Initialise could drop its tables.
TEST_F(StudyReportTest, StoreRefusesAnotherKindOfFileNamingIt) {
  const std::string p = (dir_ / "results.sqlite").string();
  {
    SqliteStore designs(p, "design store", {"designs"});
    designs.Exec("CREATE TABLE designs(key TEXT PRIMARY KEY, seq INTEGER, record TEXT, evaluations INTEGER)");
  }
  test_support::ExpectInputError([&] { StudyStore s(p); },
                                 {p + ": not a results store (it holds the table 'designs'"});
  fs::remove(p);
  std::ofstream(p) << "point,x,y\n0,1,2\n";
  test_support::ExpectInputError([&] { StudyStore s(p); },
                                 {p + ": not a results store or a damaged one (file is not a database)"});
}

// A run killed after creating results.sqlite but before Initialise (one transaction) leaves a
// store with only its meta table: it holds no point, and resuming from it starts afresh.
TEST_F(StudyReportTest, AStoreKilledBeforeInitialiseHoldsNoPoint) {
  const std::string p = (dir_ / "results.sqlite").string();
  { StudyStore created(p); }
  StudyStore s(p);
  EXPECT_FALSE(s.initialised());
  EXPECT_TRUE(s.DonePoints().empty());
}

}  // namespace
}  // namespace wedgeshift
