// The `wedgeshift study` command run as a user runs it: --jobs 1 and --jobs 2 and 2 MPI ranks
// give the same results bit for bit; a study killed with SIGKILL three times at random moments
// and resumed ends with the results of an uninterrupted run and no evaluation done twice; a
// changed study refuses to resume without --restart; study-report rebuilds the report from
// the store; failed points keep their reason; progress lines; one-line errors.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/app/test_support/chromium.h"
#include "tests/app/test_support/cli_text.h"

#include "studies/study_store.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);
const std::string kCli = WEDGESHIFT_CLI;
const std::string kMpiexec = WEDGESHIFT_MPIEXEC;

using cli_text::Lines;
using cli_text::Quote;
using cli_text::ReadText;
using cli_text::WriteText;

using cli_text::CliRun;

// results.csv without the columns that legitimately differ between runs (wall_time_s, rank,
// evaluations: the last three).
std::vector<std::string> Results(const fs::path& dir) {
  std::vector<std::string> rows;
  for (std::string line : Lines(ReadText(dir / "results.csv"))) {
    for (int i = 0; i < 3; ++i) line = line.substr(0, line.rfind(','));
    rows.push_back(line);
  }
  return rows;
}

// A small study on the shift-only 1->2 (≈ 10 ms per point).
std::string StudyText(int points, const std::string& extra = "", const std::string& alpha_max = "12") {
  return "name: tiny\n"
         "scenarios:\n"
         "  - label: up12\n"
         "    file: " + (kSource / "data/scenarios/a_shift_only_1_2.yaml").string() + "\n"
         "variables:\n"
         "  - name: alpha_deg\n"
         "    path: powertrain.wedge_actuators[0].hardware.alpha_deg\n"
         "    range: {min: 8, max: " + alpha_max + "}\n"
         "  - name: n\n"
         "    path: powertrain.wedge_actuators[0].hardware.n\n"
         "    range: {min: 120, max: 200, scale: log}\n"
         "sampler: {kind: lhs, points: " + std::to_string(points) + ", seed: 3}\n"
         "outputs: [shift.shift_time_s, shift.peak_current_A, sum.shift.electrical_energy,\n"
         "          statics.CB26.self_locking_margin_rel]\n"
         "statics_mu_factor: 1.2\n"
         "objectives:\n"
         "  - {output: up12.shift.shift_time_s, sense: min}\n"
         "  - {output: up12.statics.CB26.self_locking_margin_rel, sense: max}\n" + extra;
}

class StudyCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = cli_text::ScratchFolder("wedgeshift_study_test"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  CliRun Run(const std::string& args, const std::string& prefix = "") {
    return cli_text::RunIn(dir_, kCli, args, prefix);
  }
  // Starts `wedgeshift study FILE --out DIR args` and SIGKILLs it after `after`; returns true
  // if it was still running (i.e. really interrupted).
  bool RunAndKill(const fs::path& study, const fs::path& out, const std::string& jobs,
                  std::chrono::milliseconds after) {
    const pid_t pid = fork();
    if (pid == 0) {
      const int devnull = ::open("/dev/null", O_WRONLY);
      dup2(devnull, 1);
      dup2(devnull, 2);
      execl(kCli.c_str(), kCli.c_str(), "study", study.c_str(), "--out", out.c_str(), "--jobs", jobs.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(after);
    int status = 0;
    const bool running = waitpid(pid, &status, WNOHANG) == 0;
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return running;
  }
  fs::path dir_;
};

TEST_F(StudyCli, JobsOneAndTwoGiveBitIdenticalResults) {
  WriteText(dir_ / "s.yaml", StudyText(12));
  const CliRun a = Run("study s.yaml --out j1 --jobs 1");
  ASSERT_EQ(a.code, 0) << a.err;
  const CliRun b = Run("study s.yaml --out j2 --jobs 2");
  ASSERT_EQ(b.code, 0) << b.err;
  const std::vector<std::string> r1 = Results(dir_ / "j1"), r2 = Results(dir_ / "j2");
  ASSERT_EQ(r1.size(), 13u);
  EXPECT_EQ(r1, r2);
  EXPECT_NE(r1[1].find(",ok,"), std::string::npos) << r1[1];
  for (const char* f : {"results.sqlite", "results.csv", "pareto.csv", "correlations.csv", "report.html"})
    EXPECT_TRUE(fs::exists(dir_ / "j2" / f)) << f;
  // Progress and summary lines on a non-terminal stderr.
  EXPECT_NE(a.err.find("study: 12/12 points (100.0 %)"), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("12 evaluated now (0 from before), 0 failed"), std::string::npos) << a.err;
}

TEST_F(StudyCli, TwoMpiRanksGiveTheSameResultsAsOneJob) {
  if (kMpiexec.empty()) GTEST_SKIP() << "no mpiexec for this build (built without MPI, or a sanitizer build)";
  WriteText(dir_ / "s.yaml", StudyText(24));
  const CliRun a = Run("study s.yaml --out j1 --jobs 1");
  ASSERT_EQ(a.code, 0) << a.err;
  const CliRun m = Run("study s.yaml --out mpi",
                       "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + Quote(kMpiexec) +
                           " --oversubscribe -np 2 ");
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_NE(m.err.find("2 MPI ranks"), std::string::npos) << m.err;
  EXPECT_EQ(Results(dir_ / "j1"), Results(dir_ / "mpi"));
  // Both ranks evaluated points (dynamic distribution; rank 0 evaluates while it coordinates).
  StudyStore store((dir_ / "mpi" / "results.sqlite").string());
  std::set<int> ranks;
  for (const StoredRow& r : store.ReadAll()) ranks.insert(r.rank);
  EXPECT_EQ(ranks, (std::set<int>{0, 1}));
}

TEST_F(StudyCli, SigkillThreeTimesThenResumeEqualsAnUninterruptedRun) {
  const int points = 40;
  WriteText(dir_ / "s.yaml", StudyText(points));
  const auto t0 = std::chrono::steady_clock::now();
  const CliRun ref = Run("study s.yaml --out ref --jobs 2");
  ASSERT_EQ(ref.code, 0) << ref.err;
  const double t_ref = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> when(0.1, 0.6);
  int interrupted = 0;
  std::vector<std::size_t> stored_after;
  for (int k = 0; k < 3; ++k) {
    const auto after = std::chrono::milliseconds(static_cast<long>(1000 * t_ref * when(rng)));
    interrupted += RunAndKill(dir_ / "s.yaml", dir_ / "killed", "2", after) ? 1 : 0;
    if (fs::exists(dir_ / "killed" / "results.sqlite")) {
      StudyStore store((dir_ / "killed" / "results.sqlite").string());
      stored_after.push_back(store.DonePoints().size());
    }
  }
  EXPECT_GE(interrupted, 1);
  ASSERT_FALSE(stored_after.empty());
  EXPECT_LT(stored_after.front(), static_cast<std::size_t>(points)) << "the first kill came too late to test anything";
  for (std::size_t i = 1; i < stored_after.size(); ++i) EXPECT_GE(stored_after[i], stored_after[i - 1]);

  const CliRun fin = Run("study s.yaml --out killed --jobs 2");
  ASSERT_EQ(fin.code, 0) << fin.err;
  EXPECT_EQ(Results(dir_ / "ref"), Results(dir_ / "killed"));
  // No finished evaluation was done twice: every row was written once, and the store's counter
  // of written rows equals the number of points.
  StudyStore store((dir_ / "killed" / "results.sqlite").string());
  const std::vector<StoredRow> rows = store.ReadAll();
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(points));
  for (const StoredRow& r : rows) EXPECT_EQ(r.evaluations, 1) << "point " << r.point;
  EXPECT_EQ(store.Meta("evaluations_stored"), std::to_string(points));
  // The final run only evaluated what was missing.
  const std::size_t before = stored_after.back();
  EXPECT_NE(fin.err.find("(" + std::to_string(before) + " from before)"), std::string::npos) << fin.err;
}

TEST_F(StudyCli, ChangedStudyRefusesToResumeUnlessRestart) {
  WriteText(dir_ / "s.yaml", StudyText(4));
  ASSERT_EQ(Run("study s.yaml --out o --jobs 1").code, 0);
  const CliRun same = Run("study s.yaml --out o --jobs 1");
  ASSERT_EQ(same.code, 0) << same.err;
  EXPECT_NE(same.err.find("0 evaluated now (4 from before)"), std::string::npos) << same.err;

  WriteText(dir_ / "s.yaml", StudyText(5));
  const CliRun changed = Run("study s.yaml --out o --jobs 1");
  EXPECT_EQ(changed.code, 1);
  ASSERT_EQ(Lines(changed.err).size(), 1u) << changed.err;
  EXPECT_NE(changed.err.find("results.sqlite: holds results of a different study"), std::string::npos) << changed.err;
  EXPECT_NE(changed.err.find("--restart"), std::string::npos);

  const CliRun restarted = Run("study s.yaml --out o --jobs 1 --restart");
  ASSERT_EQ(restarted.code, 0) << restarted.err;
  EXPECT_NE(restarted.err.find("5 evaluated now (0 from before)"), std::string::npos) << restarted.err;
  EXPECT_EQ(Results(dir_ / "o").size(), 6u);
}

TEST_F(StudyCli, FailedPointsKeepTheirReasonAndStudyReportRebuildsTheReport) {
  // alpha_deg above 45 deg is outside the parameter's range: those points fail with a reason.
  WriteText(dir_ / "s.yaml", StudyText(6, "", "80"));
  const CliRun r = Run("study s.yaml --out o --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = ReadText(dir_ / "o" / "results.csv");
  EXPECT_NE(csv.find(",failed,\"up12: powertrain.wedge_actuators[0].hardware.alpha_deg: "), std::string::npos) << csv;
  EXPECT_NE(csv.find("out of range"), std::string::npos) << csv;
  const std::string html = ReadText(dir_ / "o" / "report.html");
  EXPECT_NE(html.find("<table id=\"failed\">"), std::string::npos);

  for (const char* f : {"report.html", "results.csv", "pareto.csv"}) fs::remove(dir_ / "o" / f);
  const CliRun rep = Run("study-report o");
  ASSERT_EQ(rep.code, 0) << rep.err;
  EXPECT_NE(rep.out.find("report.html"), std::string::npos) << rep.out;
  const std::string again = ReadText(dir_ / "o" / "report.html");
  EXPECT_EQ(again, html);  // the same report, from the store alone
  EXPECT_EQ(ReadText(dir_ / "o" / "results.csv"), csv);
  for (const char* part : {"<svg id=\"scatter-matrix\"", "class=\"pareto\"", "class=\"main-effect\"",
                           "class=\"sensitivity\"", "out of range"})
    EXPECT_NE(again.find(part), std::string::npos) << part;
  EXPECT_EQ(again.find("<script src"), std::string::npos);  // the charts' scripts are inline
  EXPECT_EQ(again.find("http://www.w3.org/2000/svg\"") == std::string::npos, false);
  EXPECT_EQ(again.find("src=\"http"), std::string::npos);
}

TEST_F(StudyCli, SaltelliStudyWritesSobolIndicesAndIntegerLevels) {
  // Friction robustness in miniature (μ_s, μ_k factors, Saltelli) plus an integer variable.
  const std::string text =
      "name: friction\n"
      "scenarios:\n"
      "  - label: up12\n"
      "    file: " + (kSource / "data/scenarios/a_shift_only_1_2.yaml").string() + "\n"
      "variables:\n"
      "  - name: mu_s_factor\n"
      "    path: powertrain.wedge_actuators[0].hardware.clutch.mu_s\n"
      "    apply: factor\n"
      "    range: {min: 0.8, max: 1.2}\n"
      "  - name: mu_k_factor\n"
      "    path: powertrain.wedge_actuators[0].hardware.clutch.mu_k\n"
      "    apply: factor\n"
      "    distribution: {kind: uniform, min: 0.8, max: 1.2}\n"
      "sampler: {kind: saltelli, points: 4, seed: 5, bootstrap: 50}\n"
      "outputs: [shift.shift_time_s, statics.CB26.self_locking_margin_rel]\n";
  WriteText(dir_ / "f.yaml", text);
  const CliRun r = Run("study f.yaml --out f --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> sens = Lines(ReadText(dir_ / "f" / "sensitivity.csv"));
  ASSERT_EQ(sens.size(), 5u);
  EXPECT_EQ(sens[0], "output,variable,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi");
  // The self-locking margin depends on mu_s only: the mu_k total index is exactly 0.
  bool found = false;
  for (const std::string& l : sens)
    if (l.rfind("up12.statics.CB26.self_locking_margin_rel,mu_k_factor,", 0) == 0) {
      found = true;
      EXPECT_NE(l.find(",0,0,0"), std::string::npos) << l;
    }
  EXPECT_TRUE(found);
  EXPECT_EQ(Results(dir_ / "f").size(), 1u + 4 * 4);

  const std::string grid =
      "name: plates\n"
      "scenarios:\n"
      "  - file: " + (kSource / "data/scenarios/a_shift_only_1_2.yaml").string() + "\n"
      "variables:\n"
      "  - name: N_interfaces\n"
      "    path: powertrain.wedge_actuators[0].hardware.clutch.N_interfaces\n"
      "    levels: [4, 8]\n"
      "    integer: true\n"
      "  - name: K_t_Nm_per_A\n"
      "    path: powertrain.wedge_actuators[0].hardware.K_t_Nm_per_A\n"
      "    range: {min: 0.02, max: 0.03}\n"
      "sampler: {kind: full_factorial, grid_levels: 2}\n"
      "outputs: [shift.shift_time_s]\n";
  WriteText(dir_ / "g.yaml", grid);
  const CliRun g = Run("study g.yaml --out g --jobs 2");
  ASSERT_EQ(g.code, 0) << g.err;
  const std::vector<std::string> rows = Results(dir_ / "g");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], "point,N_interfaces,K_t_Nm_per_A,a_shift_only_1_2.shift.shift_time_s,status,reason");
  // Four plates at low K_t lock only at 0.91 s, after the scenario's 1.2 s less the metric
  // window's 0.3 s: the point is refused, naming t_end_s (issue 20 §6); eight plates shift,
  // faster with more K_t (issue 20's stick/slip law: 0.433 → 0.432 s, 0.415 → 0.414 s).
  EXPECT_EQ(rows[1].substr(0, 9), "0,4,0.02,");
  EXPECT_NE(rows[1].find(",failed,"), std::string::npos) << rows[1];
  EXPECT_NE(rows[1].find("t_end_s = 1.2 s cuts the shift-metric window"), std::string::npos) << rows[1];
  EXPECT_EQ(rows[3].substr(0, 14), "2,8,0.02,0.432");
  EXPECT_EQ(rows[4].substr(0, 14), "3,8,0.03,0.414");
  EXPECT_NE(rows[4].find(",ok,"), std::string::npos);
}

TEST_F(StudyCli, ASecondRunOnTheSameFolderIsRefused) {
  WriteText(dir_ / "s.yaml", StudyText(60));
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl(kCli.c_str(), kCli.c_str(), "study", (dir_ / "s.yaml").c_str(), "--out", (dir_ / "o").c_str(),
          "--jobs", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the first run holds the store (its lock file exists and rows start to arrive).
  for (int i = 0; i < 400 && !fs::exists(dir_ / "o" / "results.sqlite-wal"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const CliRun second = Run("study s.yaml --out o --jobs 1");
  int status = 0;
  const bool first_still_running = waitpid(pid, &status, WNOHANG) == 0;
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  if (!first_still_running) GTEST_SKIP() << "the first run ended before the second started";
  EXPECT_EQ(second.code, 1);
  EXPECT_NE(second.err.find("results.sqlite: another `wedgeshift study` run is using this folder"), std::string::npos)
      << second.err;
  // Once the first is gone (killed), the folder is free again and the run resumes.
  const CliRun third = Run("study s.yaml --out o --jobs 2");
  EXPECT_EQ(third.code, 0) << third.err;
}

TEST_F(StudyCli, RunFoldersOnRequest) {
  WriteText(dir_ / "s.yaml", StudyText(2));
  const CliRun r = Run("study s.yaml --out o --jobs 2 --run-folders");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* p : {"0", "1"})
    for (const char* f : {"trajectory.csv", "metrics.json", "config.yaml"})
      EXPECT_TRUE(fs::exists(dir_ / "o" / "runs" / p / "up12" / f)) << p << "/" << f;
  // The run folder's config repeats the point: its alpha is the one in results.csv.
  const std::vector<std::string> rows = Results(dir_ / "o");
  const std::string alpha = rows[1].substr(2, rows[1].find(',', 2) - 2);
  EXPECT_NE(ReadText(dir_ / "o" / "runs" / "0" / "up12" / "config.yaml").find("alpha_deg: " + alpha.substr(0, 6)),
            std::string::npos) << alpha;
  EXPECT_FALSE(fs::exists(dir_ / "plain" / "runs"));
}

// Every error a user can meet: exit code 1 and one line naming the file and the key.
TEST_F(StudyCli, ErrorsAreOneLineNamingFileAndKey) {
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"sampler: {kind: lhs", "sampler: {kind: lhsx", "s.yaml: sampler.kind: 'lhsx' is not allowed (did you mean lhs?)"},
      {"outputs:", "outptus: []\noutputs:", "s.yaml: outptus: unknown key (did you mean outputs?)"},
      {"range: {min: 8, max: 12}", "range: {min: 12, max: 8}", "s.yaml: variables[0].range.max: 8 must exceed min 12"},
      {"scale: log", "scale: logg", "s.yaml: variables[1].range.scale: 'logg' is not allowed (did you mean log?)"},
      {"hardware.alpha_deg", "hardware.alpha_dg", "s.yaml: variables[0].paths[0]: scenario up12: unknown parameter"},
      {"shift.peak_current_A", "shift.peak_curent_A",
       "s.yaml: outputs[1]: 'shift.peak_curent_A' is not an output of scenario up12 (did you mean shift.peak_current_A?)"},
      {"sense: max", "sense: maximum", "s.yaml: objectives[1].sense: 'maximum' is not allowed"},
      {"output: up12.shift.shift_time_s", "output: up12.shift.shift_time",
       "s.yaml: objectives[0].output: 'up12.shift.shift_time' is not an output column (did you mean up12.shift.shift_time_s?)"},
      {"points: 9", "points: 0", "s.yaml: sampler.points: 0 is not an integer in [1, 10000000]"},
      {"statics_mu_factor: 1.2", "statics_mu_factor: 1.2\ncalibration: {problem: p.yaml}",
       "s.yaml: calibration.problem: p.yaml"},
      {"path: powertrain.wedge_actuators[0].hardware.n", "path: powertrain.wedge_actuators[0].hardware.clutch.N_interfaces",
       "(for a count give levels and integer: true)"},
  };
  for (const Case& c : cases) {
    std::string text = StudyText(9);
    const std::size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    WriteText(dir_ / "s.yaml", text);
    const CliRun r = Run("study s.yaml --out e --jobs 1");
    EXPECT_EQ(r.code, 1) << c.to;
    EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << "got: " << r.err << "expected: " << c.expect;
  }
  const CliRun none = Run("study-report nowhere");
  EXPECT_NE(none.code, 0);
  EXPECT_EQ(Lines(none.err).size(), 1u) << none.err;
  fs::create_directories(dir_ / "empty");
  const CliRun empty = Run("study-report empty");
  EXPECT_EQ(empty.code, 1);
  EXPECT_NE(empty.err.find("empty/results.sqlite: no results store here"), std::string::npos) << empty.err;
}

// The study report's main-effect panels are the same interactive charts as the simulation,
// optimiser and fit reports': in headless Chromium they load without script errors, draw, and
// zoom together; the Pareto and sensitivity SVG panels (no chart) stay visible.
TEST_F(StudyCli, ReportMainEffectChartsDrawAndZoomTogetherInHeadlessChromium) {
  ASSERT_TRUE(chromium::Available()) << chromium::Missing();
  WriteText(dir_ / "s.yaml", StudyText(12));
  const CliRun r = Run("study s.yaml --out o --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string report = (dir_ / "o" / "report.html").string();
  const std::string html = ReadText(report);
  if (html.find("id=\"report-data\"") == std::string::npos)
    GTEST_SKIP() << "built without libjs-dygraphs: the report has its SVG only";
  const std::size_t charts = chromium::CountCharts(html);
  ASSERT_GE(charts, 2u);
  const chromium::Page page = chromium::DumpDom(report, dir_.string(), "#zoom=0.2,0.8");
  chromium::ExpectChartsDrawnAndZoomed(page, charts, 0.2, 0.8);
  // Only the panels with a chart hide their SVG.
  std::size_t charted = 0;
  for (std::size_t at = page.dom.find("class=\"panel charted\""); at != std::string::npos;
       at = page.dom.find("class=\"panel charted\"", at + 1))
    ++charted;
  EXPECT_EQ(charted, charts);
  const std::size_t sens = page.dom.find("<svg class=\"sensitivity\"");
  ASSERT_NE(sens, std::string::npos);
  EXPECT_EQ(page.dom.substr(page.dom.rfind("<div", sens), 19), "<div class=\"panel\">");
}

}  // namespace
}  // namespace wedgeshift
