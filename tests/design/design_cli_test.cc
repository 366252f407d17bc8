// `wedgeshift design` on a tiny real problem (tests/data/design/tiny_design.yaml): the outputs,
// the optimum against the paper design, a rerun resumed from the store, and the optimum
// re-simulated from DIR/design.yaml + DIR/calibrations/ in every friction case meeting every
// constraint. Bad problem files give one-line errors naming the file and the key.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "io/scenario_file.h"
#include "io/yaml_archive.h"
#include "core/actuator/wedge_statics.h"
#include "core/sim/simulate.h"
#include "design/design_engine.h"
#include "design/design_model.h"
#include "design/design_problem.h"
#include "optim/problem_file.h"
#include "optim/shift_problem.h"
#include "tests/app/test_support/cli_text.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
using cli_text::Quote;
using cli_text::ReadText;
using cli_text::WriteText;

const std::string kSrc = WEDGESHIFT_SOURCE_DIR;

int RunCli(const std::string& args, std::string* output) {
  const std::string log = (fs::temp_directory_path() / ("design_cli_" + std::to_string(getpid()) + ".log")).string();
  const int rc = std::system((std::string(WEDGESHIFT_CLI) + " " + args + " > " + Quote(log) + " 2>&1").c_str());
  *output = ReadText(log);
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

double MetricOf(const SimulateOutcome& o, const std::string& key) {
  for (const Metric& m : o.result.metrics)
    if (m.key == key) return m.value;
  return std::nan("");
}

TEST(DesignCli, TinyProblemOutputsResumeAndResimulation) {
  const fs::path tmp = fs::temp_directory_path() / ("wedgeshift_design_cli_" + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const std::string problem = kSrc + "/tests/data/design/tiny_design.yaml";
  const std::string dir = (tmp / "out").string();
  std::string log;
  ASSERT_EQ(RunCli("design " + Quote(problem) + " --out " + Quote(dir) + " --jobs 2", &log), 0) << log;
  for (const char* f : {"design.yaml", "calibrations/up12/calibration.yaml",
                        "calibrations/up12/scenario.yaml", "calibrations/calibrations.dcm",
                        "pareto.csv", "evaluations.csv", "summary.json", "report.html",
                        "shifts/up12.html"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(dir) / f)) << f;
  EXPECT_TRUE(fs::is_regular_file(dir + ".designs.sqlite"));
  const nlohmann::json s = nlohmann::json::parse(ReadText(fs::path(dir) / "summary.json"));
  ASSERT_TRUE(s["feasible_optimum_found"].get<bool>()) << s.dump(1);
  const double f_opt = s["optimum"]["objective"].get<double>();
  const double f_paper = s["paper"]["objective"].get<double>();
  EXPECT_LE(f_opt, f_paper);  // the paper design is one of the evaluated designs
  EXPECT_DOUBLE_EQ(s["paper"]["design"]["alpha_deg"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(s["paper"]["design"]["n"].get<double>(), 164.0);
  const std::size_t designs = s["designs"].get<std::size_t>();
  EXPECT_GE(designs, 3u);
  EXPECT_NE(ReadText(fs::path(dir) / "report.html").find("id=\"pareto\""), std::string::npos);
  EXPECT_NE(ReadText(fs::path(dir) / "report.html").find("id=\"alpha_n\""), std::string::npos);
  EXPECT_NE(ReadText(fs::path(dir) / "calibrations/calibrations.dcm").find("KONSERVIERUNG_FORMAT 2.0"),
            std::string::npos);

  // Re-simulate: the shift's scenario with the design of design.yaml, the calibration of
  // calibrations/up12/calibration.yaml, in every friction case.
  const YAML::Node overlay = YAML::LoadFile(dir + "/design.yaml");
  const double alpha = overlay["set"]["alpha_deg"].as<double>();
  const double n = overlay["set"]["n"].as<double>();
  EXPECT_DOUBLE_EQ(alpha, s["optimum"]["design"]["alpha_deg"].get<double>());
  Scenario base;
  LoadScenarioFile(kSrc + "/data/scenarios/a_shift_only_1_2.yaml", &base);
  ShiftCalibration cal;
  LoadYamlFile(dir + "/calibrations/up12/calibration.yaml", &cal);
  base.powertrain.shift = cal;
  for (WedgeActuatorSlot& slot : base.powertrain.wedge_actuators) {
    slot.hardware.alpha = alpha * M_PI / 180.0;
    slot.hardware.n = n;
  }
  // The same scenario as calibrations/up12/scenario.yaml says.
  Scenario written;
  LoadScenarioFile(dir + "/calibrations/up12/scenario.yaml", &written);
  // α goes rad → alpha_deg text → rad on the way: equal to the last bit or two, not bitwise
  // (shortest round-trip digits of the degree value), so compare it apart from the rest.
  ASSERT_EQ(written.powertrain.wedge_actuators.size(), base.powertrain.wedge_actuators.size());
  for (size_t i = 0; i < base.powertrain.wedge_actuators.size(); ++i) {
    double& a_w = written.powertrain.wedge_actuators[i].hardware.alpha;
    EXPECT_NEAR(a_w, base.powertrain.wedge_actuators[i].hardware.alpha, 1e-15);
    a_w = base.powertrain.wedge_actuators[i].hardware.alpha;
  }
  EXPECT_EQ(ToYaml(written), ToYaml(base));
  const ProblemFile inner = LoadProblemFile(kSrc + "/tests/data/design/tiny_upshift.yaml");
  for (double f : {0.9, 1.1}) {
    Scenario c = base;
    for (WedgeActuatorSlot& slot : c.powertrain.wedge_actuators) {
      slot.hardware.clutch.mu_s *= f;
      slot.hardware.clutch.mu_k *= f;
    }
    const SimulateOutcome o = Simulate(c);
    ASSERT_TRUE(o.ok()) << o.error;
    EXPECT_EQ(MetricOf(o, "shift.completed"), 1.0) << "mu x" << f;
    for (const MetricConstraint& k : inner.constraints)
      EXPECT_LE(MetricOf(o, k.metric), k.max * (1 + 1e-6)) << k.metric << " at mu x" << f;
    EXPECT_LE(MetricOf(o, "shift.peak_current_A"), c.powertrain.wedge_actuators[0].hardware.I_max + 1e-9);
    EXPECT_EQ(MetricOf(o, "final.CB26_held"), 1.0) << "the new gear holds, mu x" << f;
  }
  // Not self-locking at μ_s · 1.1 (the problem's constraint).
  DualWedgeParams hw = base.powertrain.wedge_actuators[0].hardware;
  hw.clutch.mu_s *= 1.1;
  EXPECT_GE(ComputeWedgeStatics(hw).self_locking_margin_rel, 0.0);

  // --jobs 1 in a fresh folder: the same designs, calibrations and numbers bit for bit (each
  // shift is a pure function of the design and its warm start, which only earlier designs set).
  const std::string dir1 = (tmp / "jobs1").string();
  ASSERT_EQ(RunCli("design " + Quote(problem) + " --out " + Quote(dir1) + " --jobs 1", &log), 0) << log;
  EXPECT_EQ(ReadText(fs::path(dir1) / "evaluations.csv"), ReadText(fs::path(dir) / "evaluations.csv"));
  EXPECT_EQ(ReadText(fs::path(dir1) / "pareto.csv"), ReadText(fs::path(dir) / "pareto.csv"));
  EXPECT_EQ(ReadText(fs::path(dir1) / "design.yaml"), ReadText(fs::path(dir) / "design.yaml"));

  // The same command again resumes: every design from the store, the same optimum.
  ASSERT_EQ(RunCli("design " + Quote(problem) + " --out " + Quote(dir) + " --jobs 1", &log), 0) << log;
  EXPECT_NE(log.find("resuming with " + std::to_string(designs) + " designs"), std::string::npos) << log;
  const nlohmann::json s2 = nlohmann::json::parse(ReadText(fs::path(dir) / "summary.json"));
  EXPECT_EQ(s2["designs_evaluated_this_run"].get<int>(), 0);
  EXPECT_EQ(s2["optimum"]["objective"].get<double>(), f_opt);
  fs::remove_all(tmp);
}

// The real model (tiny problem, α in [9.5, 13]): with the friction cases and the self-locking
// check at μ_s + 10 % the margin is slack at the optimum; raised to μ_s + 40 % (critical
// α = atan(1.4 μ_s R_cp / R_wb) = 11.68°) it binds and the optimum's α moves up to it.
TEST(DesignModel, SelfLockingBindsWhenTheFrictionSpreadIsRaised) {
  const std::string file = kSrc + "/tests/data/design/tiny_design.yaml";
  double margin[2], alpha[2], objective[2];
  const double factor[2] = {1.1, 1.4};
  for (int k = 0; k < 2; ++k) {
    DesignProblemFile pf = LoadDesignProblemFile(file);
    pf.variables[0].upper = 13;
    pf.constraints.self_locking_mu_factor = factor[k];
    pf.friction.cases.clear();
    for (double f : {0.9, factor[k]}) {  // the upper end of the cases follows
      FrictionCase c;
      c.mu_factor = f;
      pf.friction.cases.push_back(c);
    }
    pf.solver.global_evaluations = 12;
    pf.solver.local_evaluations = 10;
    pf.pareto.energy_levels = 0;
    ActuatorDesignModel model(pf, file);
    DesignEvaluator ev(&model, DesignSettings::From(pf), nullptr, 2);
    const DesignResult r = SolveDesign(&ev);
    ASSERT_NE(r.best, nullptr) << "factor " << factor[k];
    margin[k] = r.best->Metric("self_locking_margin_rel");
    alpha[k] = r.best->x[0];
    objective[k] = ev.Objective(*r.best);
    std::cout << "mu_s x" << factor[k] << ": optimum alpha " << alpha[k] << " deg, n "
              << r.best->x[1] << ", margin " << margin[k] << ", objective "
              << ev.Objective(*r.best) << ", " << ev.evaluated() << " designs\n";
  }
  const double critical = std::atan(1.4 * 0.14 * 0.105 / 0.1) * 180 / M_PI;
  EXPECT_GT(margin[0], 0.02);         // slack at +10 % (the optimum sits at α's lower bound)
  // At +40 % the optimum is pushed onto the constraint: α from the lower bound up past the
  // critical angle, at a worse objective. (The inner calibrations' small budget makes the outer
  // objective noisy at the 0.05 level, so the polish stops a little inside: margin < 0.08.)
  EXPECT_GE(margin[1], -1e-6);
  EXPECT_LT(margin[1], 0.08);
  EXPECT_GE(alpha[1], critical - 1e-6);
  EXPECT_GT(alpha[1], alpha[0] + 1.5);
  EXPECT_GT(objective[1], objective[0]);
}

// The shipped problem loads and checks against its shifts (every design variable on every wedge
// actuator, each calibration problem on its scenario); its paper design is α = 10°, n = 164.
TEST(DesignModel, ShippedProblemLoads) {
  const std::string file = kSrc + "/data/design/actuator_alpha_n.yaml";
  const DesignProblemFile pf = LoadDesignProblemFile(file);
  ActuatorDesignModel model(pf, file);
  EXPECT_EQ(model.task_names().size(), 4u);
  EXPECT_EQ(model.cases().size(), 3u);
  const std::vector<double> paper = model.paper_design();
  ASSERT_EQ(paper.size(), 3u);
  EXPECT_EQ(paper[0], 10.0);
  EXPECT_EQ(paper[1], 164.0);
  EXPECT_EQ(paper[2], 8.0);
  // Table 1's margin is ~20 % at μ_s (MODEL.md §1), so at μ_s + 20 % it is ~0: the paper design
  // sits on the edge of self-locking there (−0.04 %).
  EXPECT_NEAR(model.Statics(paper).self_locking_margin_rel, -0.000414, 1e-5);
  // A larger α moves away from it.
  EXPECT_GT(model.Statics({11, 164, 8}).self_locking_margin_rel, 0.09);
}

// data/scenarios/g_shift_only_1_2_15pct.yaml (the 1->2 at 15 % of the design problem) starts
// from the state of scenario (g) at the command and reproduces its shift.
TEST(DesignModel, ShiftOnly15pctScenarioReproducesTheDynoShift) {
  Scenario g, so;
  LoadScenarioFile(kSrc + "/data/scenarios/g_dyno_1_2_15pct.yaml", &g);
  LoadScenarioFile(kSrc + "/data/scenarios/g_shift_only_1_2_15pct.yaml", &so);
  const SimulateOutcome a = Simulate(g, SimulateOptions{false, nullptr});
  const SimulateOutcome b = Simulate(so, SimulateOptions{false, nullptr});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NEAR(MetricOf(b, "shift.shift_time_s"), MetricOf(a, "shift.shift_time_s"), 1e-3);
  EXPECT_NEAR(MetricOf(b, "shift.friction_energy.CB26_J"), MetricOf(a, "shift.friction_energy.CB26_J"),
              0.01 * MetricOf(a, "shift.friction_energy.CB26_J"));
  EXPECT_NEAR(MetricOf(b, "shift.peak_current_A"), MetricOf(a, "shift.peak_current_A"), 1e-3);
  EXPECT_NEAR(MetricOf(b, "shift.jerk_rms_m_s3"), MetricOf(a, "shift.jerk_rms_m_s3"),
              0.02 * MetricOf(a, "shift.jerk_rms_m_s3"));
}

// `wedgeshift design` killed with SIGKILL mid-run, twice, then rerun: the store keeps every
// finished design and none is evaluated twice (each key written once).
TEST(DesignCli, KilledRunResumesWithoutRedoingDesigns) {
  const fs::path tmp = fs::temp_directory_path() / ("wedgeshift_design_kill_" + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const std::string problem = kSrc + "/tests/data/design/tiny_design.yaml";
  const std::string dir = (tmp / "out").string();
  const std::string store = dir + ".designs.sqlite";
  // "(rows, Σ evaluations)" of the store, read-only (the run may be writing it).
  auto rows = [&]() {
    sqlite3* db = nullptr;
    std::string out = "(none)";
    if (sqlite3_open_v2(store.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
      sqlite3_busy_timeout(db, 2000);
      sqlite3_stmt* st = nullptr;
      if (sqlite3_prepare_v2(db, "SELECT count(*), coalesce(sum(evaluations), 0) FROM designs", -1,
                             &st, nullptr) == SQLITE_OK &&
          sqlite3_step(st) == SQLITE_ROW)
        out = "(" + std::to_string(sqlite3_column_int(st, 0)) + ", " +
              std::to_string(sqlite3_column_int(st, 1)) + ")";
      sqlite3_finalize(st);
    }
    sqlite3_close(db);
    return out;
  };
  for (int round = 0; round < 2; ++round) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      execl(WEDGESHIFT_CLI, WEDGESHIFT_CLI, "design", problem.c_str(), "--out", dir.c_str(),
            "--jobs", "1", static_cast<char*>(nullptr));
      _exit(127);
    }
    // Kill once the store has grown by at least two designs (or after 20 s).
    for (int i = 0; i < 400; ++i) {
      usleep(50000);
      const std::string now = rows();
      int a = 0, b = 0;
      if (std::sscanf(now.c_str(), "(%d, %d)", &a, &b) == 2 &&
          a >= 2 * (round + 1))
        break;
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
  }
  int stored = 0, writes = 0;
  ASSERT_EQ(std::sscanf(rows().c_str(), "(%d, %d)", &stored, &writes), 2) << rows();
  EXPECT_GE(stored, 2);
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));  // nothing published by a killed run
  std::string log;
  ASSERT_EQ(RunCli("design " + Quote(problem) + " --out " + Quote(dir) + " --jobs 1", &log), 0) << log;
  EXPECT_NE(log.find("resuming with " + std::to_string(stored) + " designs"), std::string::npos) << log;
  int total = 0;
  ASSERT_EQ(std::sscanf(rows().c_str(), "(%d, %d)", &total, &writes), 2);
  EXPECT_EQ(writes, total);  // no design written (evaluated) twice
  const nlohmann::json s = nlohmann::json::parse(ReadText(fs::path(dir) / "summary.json"));
  EXPECT_EQ(s["designs_from_store"].get<int>(), stored);
  EXPECT_EQ(s["designs_evaluated_this_run"].get<int>(), total - stored);
  fs::remove_all(tmp);
}

std::string ErrorOf(const std::string& text) {
  const fs::path p = fs::path(kSrc) / "tests/data/design" / (".bad_" + std::to_string(getpid()) + ".yaml");
  WriteText(p, text);
  std::string what;
  try {
    const DesignProblemFile pf = LoadDesignProblemFile(p.string());
    ActuatorDesignModel m(pf, p.string());
  } catch (const std::exception& e) {
    what = e.what();
  }
  fs::remove(p);
  return what;
}

TEST(DesignCli, BadProblemFilesNameTheFileAndKey) {
  const std::string good = ReadText(kSrc + "/tests/data/design/tiny_design.yaml");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  struct Case {
    std::string text, key, says;
  };
  const std::vector<Case> cases = {
      {with("lower: 9.5, upper: 12", "lower: 12, upper: 9.5"), "variables[0].lower", "below upper"},
      {with("parameter: alpha_deg", "parameter: alpha_degs"), "variables[0].parameter", "alpha_degs"},
      {with("parameter: alpha_deg", "parameter: \"powertrain.wedge_actuators[0].hardware.alpha_deg\""),
       "variables[0].parameter", "hardware"},
      {with("metric: calibration_objective", "metric: shift_time"), "objective[0].metric", "allowed"},
      {with("problem: tiny_upshift.yaml", "problem: nowhere.yaml"), "shifts[0].problem", "no such file"},
      {with("aggregation: worst", "aggregation: best"), "aggregation", "worst"},
      {with("lower: 140, upper: 200", "lower: 140, upper: 20000"), "variables[1].upper", "range"},
      {with("global: GN_DIRECT_L", "global: GN_FOO"), "solver.global", "GN_DIRECT_L"},
      {with("{name: up12,", "{name: up12, colour: red,"), "colour", "unknown key"},
      {with("paper: {alpha_deg: 10, n: 164}", "paper: {alpha_deg: 8, n: 164}"), "variables[0]",
       "paper design"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf(c.text);
    EXPECT_NE(e.find(".bad_"), std::string::npos) << e;
    EXPECT_NE(e.find(c.key), std::string::npos) << "key " << c.key << " in: " << e;
    EXPECT_NE(e.find(c.says), std::string::npos) << "'" << c.says << "' in: " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace wedgeshift
