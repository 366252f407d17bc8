// `wedgeshift optimise` as a user runs it, on the 1->2 Slope A shift-only scenario with a low
// evaluation cap: the optimised calibration lowers the weighted objective against the shipped
// hand calibration and meets every constraint, checked by re-simulating DIR/scenario.yaml
// through the CLI; the DCM reads back (a small reader of its own) to the numbers of
// calibration.yaml; --jobs 1 and --jobs 2 give the same result; a rerun resumes from the
// evaluation cache; an infeasible problem ends infeasible naming the violated constraint; bad
// problem files give one-line errors naming the file and the key.
#include <algorithm>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/atomic_dir.h"
#include "io/yaml_archive.h"
#include "core/shift/shift_calibration.h"
#include "tests/app/test_support/chromium.h"
#include "tests/app/test_support/cli_text.h"
#include "tests/optim/test_support/dcm_reader.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);
const std::string kCli = WEDGESHIFT_CLI;

using cli_text::Quote;
using cli_text::ReadText;

using cli_text::CliRun;

// The objective and constraints of data/optim/upshift_1_2_slope_a.yaml, recomputed here from
// a metrics.json (nested on the dots).
double MetricOf(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* n = &j;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string k = dotted.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!n->contains(k)) return NAN;
    n = &(*n)[k];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return n->get<double>();
}

double Objective(const nlohmann::json& m) {
  return MetricOf(m, "shift.shift_time_s") / 0.424 + MetricOf(m, "shift.jerk_rms_m_s3") / 27.5 +
         MetricOf(m, "shift.friction_energy.CB26_J") / 3510.0;
}

void ExpectConstraintsHold(const nlohmann::json& m) {
  EXPECT_LE(MetricOf(m, "shift.shift_time_s"), 0.6);
  EXPECT_LE(MetricOf(m, "shift.peak_current_A"), 4.0);
  EXPECT_LE(MetricOf(m, "shift.output_torque_dip_Nm"), 150.0);
  EXPECT_LE(MetricOf(m, "shift.engine_flare_rpm"), 300.0);
  EXPECT_LE(MetricOf(m, "shift.tie_up_torque_Nm"), 100.0);
  EXPECT_LE(MetricOf(m, "shift.oncoming_peak_F_n_N"), 4000.0);
  EXPECT_EQ(MetricOf(m, "shift.completed"), 1.0);
}

// The tests' own DCM reader (tests/optim/test_support/dcm_reader.h).
using dcm_reader::DcmBlock;
using dcm_reader::ReadDcm;

class OptimiseCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = cli_text::ScratchFolder("wedgeshift_optimise_test", kSource / "data"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  CliRun Run(const std::string& args) { return cli_text::RunIn(dir_, kCli, args); }
  nlohmann::json Json(const std::string& rel) { return nlohmann::json::parse(ReadText(dir_ / rel)); }
  void Write(const std::string& rel, const std::string& text) {
    std::ofstream o(dir_ / rel);
    o << text;
  }
  // A short real optimisation: BOBYQA (in AUGLAG), a low evaluation cap.
  static std::string Short(int evaluations) {
    return "optimise data/optim/upshift_1_2_slope_a.yaml --solver nlopt:LN_BOBYQA "
           "--max-evaluations " + std::to_string(evaluations);
  }
  fs::path dir_;
};

TEST_F(OptimiseCli, LowersTheObjectiveAndMeetsEveryConstraintWhenResimulated) {
  const CliRun r = Run(Short(40) + " --out opt --jobs 2");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const char* f : {"calibration.yaml", "scenario.yaml", "calibration.dcm", "history.csv",
                        "summary.json", "report.html", "evaluations.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "opt" / f)) << f;
  // The hand calibration, through the CLI.
  ASSERT_EQ(Run("simulate data/scenarios/a_shift_only_1_2.yaml --out hand").code, 0);
  const nlohmann::json hand = Json("hand/metrics.json");
  // The optimum, re-simulated from DIR/scenario.yaml.
  const CliRun s = Run("simulate opt/scenario.yaml --out again");
  ASSERT_EQ(s.code, 0) << s.err;
  const nlohmann::json again = Json("again/metrics.json");
  const double f_hand = Objective(hand), f_opt = Objective(again);
  EXPECT_LT(f_opt, f_hand - 0.05) << "hand " << f_hand << ", optimised " << f_opt;
  ExpectConstraintsHold(again);
  // summary.json holds the same numbers: the scenario reproduces the optimum exactly.
  const nlohmann::json sum = Json("opt/summary.json");
  EXPECT_TRUE(sum["feasible"].get<bool>());
  EXPECT_EQ(sum["after"]["objective"].get<double>(), f_opt);
  EXPECT_NEAR(sum["before"]["objective"].get<double>(), f_hand, 1e-12);
  EXPECT_EQ(sum["after"]["operating_points"]["base"]["metrics"]["shift.shift_time_s"].get<double>(),
            MetricOf(again, "shift.shift_time_s"));
  for (const auto& c : sum["after"]["constraints"]) EXPECT_TRUE(c["satisfied"].get<bool>()) << c;
  EXPECT_LE(sum["evaluations"].get<int>(), 41);
  // history.csv: a header and rows whose best feasible objective never rises.
  std::istringstream h(ReadText(dir_ / "opt/history.csv"));
  std::string line;
  std::getline(h, line);
  EXPECT_EQ(line, "start,iteration,evaluations,objective,max_violation,best_feasible_objective,"
                  "wall_time_s,exact_gradients,fd_fallbacks");
  double best = 1e300;
  int rows = 0;
  while (std::getline(h, line)) {
    const double b = std::stod(line.substr(line.find(',', line.find(',', line.find(',', line.find(',', line.find(',') + 1) + 1) + 1) + 1) + 1));
    EXPECT_LE(b, best);
    best = b;
    ++rows;
  }
  EXPECT_GT(rows, 2);
  EXPECT_EQ(best, f_opt);
  // The report overlays before and after and has the convergence plot.
  const std::string html = ReadText(dir_ / "opt/report.html");
  EXPECT_NE(html.find("data-run=\"before\""), std::string::npos);
  EXPECT_NE(html.find("data-run=\"after\""), std::string::npos);
  EXPECT_NE(html.find("id=\"convergence\""), std::string::npos);
  EXPECT_NE(html.find("id=\"optimisation\""), std::string::npos);
}

TEST_F(OptimiseCli, DcmReadsBackToTheCalibration) {
  ASSERT_EQ(Run(Short(5) + " --out opt").code, 0);
  ShiftCalibration c;
  LoadYamlFile((dir_ / "opt/calibration.yaml").string(), &c);
  std::string format;
  const auto dcm = ReadDcm(ReadText(dir_ / "opt/calibration.dcm"), &format);
  EXPECT_EQ(format, "2.0");
  int curves = 0;
  for (const ShiftPhase& p : c.phases) {
    const DcmBlock& d = dcm.at(c.name + "." + p.name + ".duration");
    EXPECT_EQ(d.kind, "FESTWERT");
    ASSERT_EQ(d.w.size(), 1u);
    EXPECT_EQ(d.w[0], p.duration);
    EXPECT_EQ(d.unit_w, "\"s\"");
    const DcmBlock& k = dcm.at(c.name + "." + p.name + ".oncoming_force");
    EXPECT_EQ(k.kind, "KENNLINIE");
    EXPECT_EQ(k.x, p.oncoming_force.time);
    EXPECT_EQ(k.w, p.oncoming_force.value);  // N: key unit = SI
    EXPECT_EQ(k.unit_w, "\"N\"");
    const DcmBlock& pr = dcm.at(c.name + "." + p.name + ".oncoming_pressure");
    ASSERT_EQ(pr.w.size(), p.oncoming_pressure.value.size());
    for (std::size_t i = 0; i < pr.w.size(); ++i)
      EXPECT_DOUBLE_EQ(pr.w[i] * 1e5, p.oncoming_pressure.value[i]);  // bar
    ++curves;
  }
  EXPECT_EQ(curves, 4);
  EXPECT_NEAR(dcm.at(c.name + ".slip_threshold").w.at(0), 80.0, 1e-9);
}

TEST_F(OptimiseCli, OneAndTwoJobsGiveTheSameResult) {
  ASSERT_EQ(Run(Short(25) + " --out j1 --jobs 1").code, 0);
  ASSERT_EQ(Run(Short(25) + " --out j2 --jobs 2").code, 0);
  const nlohmann::json a = Json("j1/summary.json"), b = Json("j2/summary.json");
  EXPECT_EQ(a["after"]["variables"], b["after"]["variables"]);
  EXPECT_EQ(a["after"]["objective"], b["after"]["objective"]);
  EXPECT_EQ(a["evaluations"], b["evaluations"]);
  EXPECT_EQ(ReadText(dir_ / "j1/calibration.yaml"), ReadText(dir_ / "j2/calibration.yaml"));
}

TEST_F(OptimiseCli, IpoptSolverWithParallelFiniteDifferences) {
  const CliRun r = Run("optimise data/optim/upshift_1_2_slope_a.yaml --solver ipopt "
                       "--gradients finite_difference --max-evaluations 40 --out ip --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = Json("ip/summary.json");
  EXPECT_LT(s["after"]["objective"].get<double>(), s["before"]["objective"].get<double>());
  EXPECT_EQ(s["gradients"], "finite_difference");
  EXPECT_EQ(s["exact_gradients"].get<int>(), 0);
  EXPECT_EQ(s["fd_fallbacks"].get<int>(), 0);
  EXPECT_GT(s["fd_gradients"].get<int>(), 0);
  EXPECT_GT(s["cpu_time_s"].get<double>(), 0.0);
}

// The default for Ipopt and the LD_ algorithms: exact gradients (sensitivity runs), counted
// apart from the plain evaluations; a point the gradient code cannot differentiate is
// differenced and counted with the first reason.
TEST_F(OptimiseCli, ExactGradientsByDefaultWithTheirCostInTheSummary) {
  const CliRun r = Run("optimise data/optim/upshift_1_2_slope_a.yaml --solver nlopt:LD_SLSQP "
                       "--max-evaluations 40 --out ex --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = Json("ex/summary.json");
  EXPECT_GT(s["exact_gradients"].get<int>(), 0);
  EXPECT_GE(s["fd_gradients"].get<int>(), s["fd_fallbacks"].get<int>());
  if (s["fd_fallbacks"].get<int>() > 0) EXPECT_TRUE(s.contains("fallback_reason")) << s;
  EXPECT_LE(s["evaluations"].get<int>() + s["exact_gradients"].get<int>(), 1 + 40 + 12)
      << "the budget counts both (a stencil begun under the cap is completed)";
  EXPECT_NE(r.out.find("exact gradients"), std::string::npos) << r.out;
}

// Issue 22: no --solver and no solver section is auto; summary.json has every stage with its
// best point, cost and time.
TEST_F(OptimiseCli, DefaultIsAutoWithEveryStageInTheSummary) {
  const CliRun r = Run("optimise data/optim/upshift_1_2_slope_a.yaml --samples 12 "
                       "--max-evaluations 25 --starts 2 --jobs 2 --out auto");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json s = Json("auto/summary.json");
  EXPECT_EQ(s["solver"], "auto");
  EXPECT_TRUE(s["feasible"].get<bool>());
  EXPECT_LT(s["after"]["objective"].get<double>(), s["before"]["objective"].get<double>());
  // Two basins, both finalists: each a local round, its restarts and Ipopt.
  const std::vector<std::string> expected = {"sample", "local",   "restart", "ipopt",
                                             "local",  "restart", "ipopt"};
  ASSERT_EQ(s["stages"].size(), expected.size()) << s["stages"];
  int evaluations = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const nlohmann::json& st = s["stages"][k];
    EXPECT_EQ(st["stage"], expected[k]);
    for (const char* key : {"method", "status", "evaluations", "exact_gradients", "wall_time_s",
                            "cpu_time_s", "feasible"})
      EXPECT_TRUE(st.contains(key)) << key << " " << st;
    if (st["feasible"].get<bool>()) {
      EXPECT_EQ(st["best_point"].size(), 6u);
      EXPECT_GE(st["objective"].get<double>(), s["after"]["objective"].get<double>() - 1e-12);
    }
    evaluations += st["evaluations"].get<int>();
  }
  EXPECT_EQ(s["stages"][0]["evaluations"].get<int>(), 12);
  EXPECT_EQ(evaluations + 1, s["evaluations"].get<int>());  // + the initial point
}

// Issue 22: multi-start on the 14-variable benchmark problem never errors (it died with "nlopt
// invalid argument" at 8 starts) and writes the output folder.
TEST_F(OptimiseCli, ManyStartsOnARichProblemNeverError) {
  const CliRun r = Run("optimise data/optim/benchmark/upshift_1_2_full.yaml --solver "
                       "nlopt:LN_BOBYQA --starts 8 --max-evaluations 6 --jobs 2 --out many");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json s = Json("many/summary.json");
  EXPECT_EQ(s["stages"].size(), 8u);
  EXPECT_EQ(s["failed_starts"].get<int>(), 0) << s["status"];
  EXPECT_TRUE(fs::exists(dir_ / "many/calibration.yaml"));
}

TEST_F(OptimiseCli, RerunResumesFromTheEvaluationCache) {
  ASSERT_EQ(Run(Short(20) + " --out opt").code, 0);
  const nlohmann::json first = Json("opt/summary.json");
  const CliRun again = Run(Short(20) + " --out opt");
  ASSERT_EQ(again.code, 0);
  EXPECT_NE(again.out.find("resuming from"), std::string::npos) << again.out;
  const nlohmann::json second = Json("opt/summary.json");
  EXPECT_EQ(first["after"]["variables"], second["after"]["variables"]);
  // Every evaluation came from the cache: nothing simulated twice.
  EXPECT_EQ(second["simulations_from_cache"].get<int>(), second["evaluations"].get<int>());
  // A torn last line (killed mid-write) is dropped, the rest kept.
  {
    std::ofstream o(dir_ / "opt.evaluations.csv", std::ios::app);
    o << "3fd0000000000000:3f";
  }
  const CliRun torn = Run(Short(20) + " --out opt");
  EXPECT_EQ(torn.code, 0) << torn.err;
  EXPECT_NE(torn.out.find("1 cache row in opt.evaluations.csv failed the checksum"), std::string::npos)
      << torn.out;
  EXPECT_EQ(Json("opt/summary.json")["after"]["variables"], first["after"]["variables"]);
}

// Issue 21 §1: a cached row that is torn or wrong is detected and recomputed, never trusted:
// the audit's poisoned cache (a torn objective 2.69783 -> 2.6865, then appended onto) gave a
// different calibration, "feasible", exit 0 on every later run.
TEST_F(OptimiseCli, ATornOrAlteredCacheRowIsRecomputedAndTheAnswerIsBitForBitTheSame) {
  ASSERT_EQ(Run(Short(20) + " --out ref").code, 0);
  const std::string ref_cal = ReadText(dir_ / "ref/calibration.yaml");
  const nlohmann::json ref = Json("ref/summary.json");
  ASSERT_EQ(Run(Short(20) + " --out opt").code, 0);
  // Damage the cache: shorten the objective of one row (a torn number that still parses),
  // and cut the last row in two, the way `ulimit -f` left it.
  std::vector<std::string> lines = cli_text::Lines(ReadText(dir_ / "opt.evaluations.csv"));
  ASSERT_GT(lines.size(), 8u);
  std::string& row = lines[4];
  const std::size_t c1 = row.find(',', row.find(',') + 1), c2 = row.find(',', c1 + 1);
  ASSERT_GT(c2, c1 + 4) << row;
  row.erase(c2 - 3, 3);  // 2.69783... -> 2.697...: a different number, as the audit's
  std::string text;
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) text += lines[i] + "\n";
  text += lines.back().substr(0, lines.back().size() / 2);
  cli_text::WriteText(dir_ / "opt.evaluations.csv", text);
  const CliRun again = Run(Short(20) + " --out opt");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("2 cache rows in opt.evaluations.csv failed the checksum"), std::string::npos)
      << again.out;
  EXPECT_EQ(ReadText(dir_ / "opt/calibration.yaml"), ref_cal);
  const nlohmann::json s = Json("opt/summary.json");
  EXPECT_EQ(s["after"], ref["after"]);
  EXPECT_EQ(s["evaluations"], ref["evaluations"]);
  EXPECT_EQ(s["simulations_from_cache"].get<int>(), s["evaluations"].get<int>() - 2)
      << "exactly the two damaged rows were simulated again";
  // The published copy of the cache is whole again: the cache's rows, sorted (issue 22: the
  // same file for any thread count; the cache itself is in evaluation order).
  std::vector<std::string> published = cli_text::Lines(ReadText(dir_ / "opt/evaluations.csv"));
  std::vector<std::string> cached = cli_text::Lines(ReadText(dir_ / "opt.evaluations.csv"));
  ASSERT_GT(cached.size(), 2u);
  EXPECT_TRUE(std::is_sorted(published.begin() + 2, published.end()));
  std::sort(cached.begin() + 2, cached.end());
  EXPECT_EQ(published, cached);
}

// Issue 21 §1: optimise locks and stages its folder like simulate/fit/study/design: a second
// writer is refused before it does any work, and a run of another problem replaces a finished
// folder as a whole (never its calibration.yaml beside the other run's summary).
TEST_F(OptimiseCli, ASecondWriterIsRefusedAndAFolderIsReplacedAsAWhole) {
  ASSERT_EQ(Run(Short(5) + " --out opt").code, 0);
  {
    FolderLock held((dir_ / "opt").string(), (dir_ / ".opt.lock").string());  // a running writer
    const CliRun second = Run(Short(5) + " --out opt");
    EXPECT_EQ(second.code, 1);
    EXPECT_NE(second.err.find("opt: another run is writing this folder"), std::string::npos) << second.err;
    EXPECT_EQ(cli_text::Lines(second.err).size(), 1u) << second.err;
  }
  // A killed writer leaves only its staging folder beside the published one; the next run
  // removes it and publishes a whole folder.
  fs::create_directories(dir_ / ".opt.tmp-999999");
  cli_text::WriteText(dir_ / ".opt.tmp-999999/calibration.yaml", "half");
  ASSERT_EQ(Run(Short(6) + " --out opt").code, 0);
  EXPECT_FALSE(fs::exists(dir_ / ".opt.tmp-999999"));
  EXPECT_EQ(Json("opt/summary.json")["evaluations"].get<int>() <= 7, true);
  // Files a user put into the folder are never deleted: the run is refused instead.
  cli_text::WriteText(dir_ / "opt/notes.txt", "mine");
  const CliRun refused = Run(Short(5) + " --out opt");
  EXPECT_EQ(refused.code, 1);
  EXPECT_NE(refused.err.find("holds files this tool did not write (notes.txt)"), std::string::npos)
      << refused.err;
  EXPECT_EQ(ReadText(dir_ / "opt/notes.txt"), "mine");
}

TEST_F(OptimiseCli, InfeasibleProblemEndsInfeasibleNamingTheConstraint) {
  std::string p = ReadText(dir_ / "data/optim/upshift_1_2_slope_a.yaml");
  p.replace(p.find("{metric: shift.shift_time_s, max: 0.6}"), 38,
            "{metric: shift.shift_time_s, max: 0.1}");
  Write("data/optim/impossible.yaml", p);
  const CliRun r = Run("optimise data/optim/impossible.yaml --solver nlopt:LN_COBYLA "
                       "--max-evaluations 20 --out inf");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("shift.shift_time_s <= 0.1"), std::string::npos) << r.err;
  const nlohmann::json s = Json("inf/summary.json");
  EXPECT_FALSE(s["feasible"].get<bool>());
  EXPECT_NE(s["infeasible_reason"].get<std::string>().find("shift.shift_time_s <= 0.1"),
            std::string::npos);
}

TEST_F(OptimiseCli, BadProblemFilesGiveOneLineErrors) {
  const std::string kNoSolver =
      "# No solver section: the default, solver auto (optim/README.md), with its default budget.";
  const std::string good = ReadText(dir_ / "data/optim/upshift_1_2_slope_a.yaml");
  struct Case {
    std::string from, to;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {"name: upshift_1_2_slope_a", "nmae: x", {"bad.yaml", "nmae", "unknown key"}},
      {"lower: 0.05", "lower: fast", {"bad.yaml", "variables[0].lower", "number"}},
      {"upper: 0.3", "upper: 0.01", {"bad.yaml", "variables[0].upper", "above lower"}},
      {"phases.torque.duration_s", "phases.torque.duraton_s",
       {"bad.yaml", "variables[0].parameter", "did you mean"}},
      {"lower: 300", "lower: -30000", {"bad.yaml", "variables[1].lower", "range"}},
      {"shift.jerk_rms_m_s3", "shift.jerk_rsm_m_s3",
       {"bad.yaml", "objective[1].metric", "did you mean shift.jerk_rms_m_s3"}},
      {"scenario: ../scenarios/a_shift_only_1_2.yaml", "scenario: ../scenarios/nope.yaml",
       {"bad.yaml", "scenario", "no such file"}},
      {"{metric: shift.peak_current_A, max: 4}", "{metric: shift.peak_current_A}",
       {"bad.yaml", "constraints[1]", "max, min or both"}},
      // The shipped file has no solver section (issue 22: auto by default); add a bad one.
      {kNoSolver, "solver: {name: snopt}", {"bad.yaml", "solver.name", "auto, ipopt, nlopt"}},
      {kNoSolver, "solver: {max_evaluations: 0}", {"bad.yaml", "solver.max_evaluations", "range"}},
      {kNoSolver, "solver: {gradients: exactly}",
       {"bad.yaml", "solver.gradients", "allowed: exact, finite_difference"}},
      {kNoSolver, "solver: {local: LN_BOBYQ}",
       {"bad.yaml", "solver.local", "did you mean LN_BOBYQA"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    std::string t = good;
    ASSERT_NE(t.find(c.from), std::string::npos) << c.from;
    t.replace(t.find(c.from), c.from.size(), c.to);
    Write("data/optim/bad.yaml", t);
    const CliRun r = Run("optimise data/optim/bad.yaml --out bad");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const std::string& part : c.parts)
      EXPECT_NE(r.err.find(part), std::string::npos) << r.err << "\nmissing: " << part;
  }
  const CliRun s = Run("optimise data/optim/upshift_1_2_slope_a.yaml --solver nlopt:LN_BOBYQ --out bad");
  EXPECT_EQ(s.code, 1);
  EXPECT_NE(s.err.find("did you mean LN_BOBYQA"), std::string::npos) << s.err;
  const CliRun g = Run("optimise data/optim/upshift_1_2_slope_a.yaml --gradients fd --out bad");
  EXPECT_EQ(g.code, 1);
  EXPECT_EQ(std::count(g.err.begin(), g.err.end(), '\n'), 1) << g.err;
  EXPECT_NE(g.err.find("--gradients fd: unknown"), std::string::npos) << g.err;
  EXPECT_NE(g.err.find("allowed: exact, finite_difference"), std::string::npos) << g.err;
}

// The optimiser's report uses the same interactive charts as `report` (before/after runs in
// the paper's panels): in headless Chromium it loads without script errors, every chart draws
// and zooming the first moves them all.
TEST_F(OptimiseCli, ReportChartsDrawAndZoomTogetherInHeadlessChromium) {
  ASSERT_TRUE(chromium::Available()) << chromium::Missing();
  const CliRun r = Run(Short(6) + " --out opt --jobs 2");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const std::string report = (dir_ / "opt" / "report.html").string();
  const std::string html = ReadText(report);
  if (html.find("id=\"report-data\"") == std::string::npos)
    GTEST_SKIP() << "built without libjs-dygraphs: the report has its SVG only";
  const std::size_t charts = chromium::CountCharts(html);
  ASSERT_GE(charts, 5u);
  const chromium::Page page = chromium::DumpDom(report, dir_.string(), "#zoom=0.1,0.3");
  chromium::ExpectChartsDrawnAndZoomed(page, charts, 0.1, 0.3);
  EXPECT_NE(page.dom.find("id=\"convergence\""), std::string::npos);  // its own SVG stays
}

}  // namespace
}  // namespace wedgeshift

namespace wedgeshift {
namespace {

TEST_F(OptimiseCli, BatchWritesOneDcmWithMapsOverThrottleAndOneReport) {
  // Two operating points of the 1->2 shift-only problem as a two-member map group.
  std::string p = ReadText(dir_ / "data/optim/upshift_1_2_slope_a.yaml");
  Write("data/optim/p50.yaml", p);
  std::string q = p;
  q.replace(q.find("name: upshift_1_2_slope_a"), 25, "name: upshift_1_2_40pct\n"
            "operating_points: [{name: 40pct, set: [\"powertrain.throttle=40\"]}]");
  Write("data/optim/p40.yaml", q);
  Write("data/optim/batch.yaml",
        "name: b\nproblems:\n  - {file: p40.yaml, map: up12, throttle_pct: 40}\n"
        "  - {file: p50.yaml, map: up12, throttle_pct: 50}\n");
  const CliRun r = Run("optimise data/optim/batch.yaml --out batch --max-evaluations 3 --jobs 2");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("[2/2]"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "batch/upshift_1_2_40pct/calibration.dcm"));
  EXPECT_TRUE(fs::exists(dir_ / "batch/upshift_1_2_slope_a/report.html"));
  const std::string dcm = ReadText(dir_ / "batch/calibration.dcm");
  EXPECT_NE(dcm.find("KONSERVIERUNG_FORMAT 2.0"), std::string::npos);
  EXPECT_NE(dcm.find("KENNFELD up12.inertia.oncoming_force 3 2"), std::string::npos) << dcm;
  EXPECT_NE(dcm.find("ST/Y   40"), std::string::npos);
  EXPECT_NE(dcm.find("ST/Y   50"), std::string::npos);
  EXPECT_NE(dcm.find("KENNLINIE up12.torque.duration 2"), std::string::npos);
  // Both start from one calibration file: labelled by problem name, each label once.
  EXPECT_NE(dcm.find("FESTWERT upshift_1_2_40pct.torque.duration\n"), std::string::npos);
  EXPECT_NE(dcm.find("FESTWERT upshift_1_2_slope_a.torque.duration\n"), std::string::npos);
  EXPECT_EQ(dcm.find("FESTWERT upshift_1_2_50pct."), std::string::npos);
  const std::string html = ReadText(dir_ / "batch/report.html");
  EXPECT_NE(html.find("upshift_1_2_40pct/report.html"), std::string::npos);
  EXPECT_NE(html.find("upshift_1_2_slope_a/report.html"), std::string::npos);
}

}  // namespace
}  // namespace wedgeshift

namespace wedgeshift {
namespace {

TEST_F(OptimiseCli, SetTakesProfileKnotsByPhaseNameAndChecksThem) {
  const std::string knot = "powertrain.shift.phases.inertia.oncoming_force";
  const CliRun ok = Run("simulate data/scenarios/a_shift_only_1_2.yaml --set '" + knot +
                        ".F_n_N[1]=900' --set '" + knot + ".time_s[1]=0.07' --out s");
  ASSERT_EQ(ok.code, 0) << ok.err;
  const std::string cfg = ReadText(dir_ / "s/config.yaml");
  EXPECT_NE(cfg.find("time_s: [0, 0.07, 0.6]"), std::string::npos);
  EXPECT_NE(cfg.find("F_n_N: [700, 900, 1500]"), std::string::npos);
  // `params` lists them (by phase name), with the counts.
  const CliRun p = Run("params data/scenarios/a_shift_only_1_2.yaml");
  EXPECT_NE(p.out.find(knot + ".F_n_N[1] = 1200\n"), std::string::npos);
  EXPECT_NE(p.out.find(knot + ".time_s[1] = 0.05\n"), std::string::npos);
  EXPECT_NE(p.out.find("powertrain.wedge_actuators[0].orientation = -1  (integer)"),
            std::string::npos);
  struct Case {
    std::string set;
    std::vector<std::string> parts;
  };
  for (const Case& c : std::vector<Case>{
           {knot + ".time_s[1]=0.7",
            {"--set", "powertrain.shift.phases[2].oncoming_force.time_s[2]", "strictly increasing"}},
           {knot + ".time_s[5]=0.1", {"--set", "index 5 is out of range", "3 knots"}},
           {knot + ".F_n_N[1]=1e6", {"--set", "F_n_N[1]", "out of range [-20000, 20000] N"}}}) {
    const CliRun r = Run("simulate data/scenarios/a_shift_only_1_2.yaml --set '" + c.set + "' --out bad");
    EXPECT_EQ(r.code, 1) << c.set;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const std::string& part : c.parts)
      EXPECT_NE(r.err.find(part), std::string::npos) << r.err << "\nmissing: " << part;
  }
}

}  // namespace
}  // namespace wedgeshift
