// `wedgeshift design` on a tiny real problem (tests/data/design/tiny_design.yaml): the outputs,
// the optimum against the paper design, a rerun resumed from the store, and the optimum
// re-simulated from DIR/design.yaml + DIR/calibrations/ in every friction case meeting every
// constraint. Bad problem files give one-line errors naming the file and the key.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "app/io/scenario_file.h"
#include "app/io/yaml_archive.h"
#include "core/actuator/wedge_statics.h"
#include "core/sim/simulate.h"
#include "optim/design/design_model.h"
#include "optim/design/design_problem.h"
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

  // The same command again resumes: every design from the store, the same optimum.
  ASSERT_EQ(RunCli("design " + Quote(problem) + " --out " + Quote(dir) + " --jobs 1", &log), 0) << log;
  EXPECT_NE(log.find("resuming with " + std::to_string(designs) + " designs"), std::string::npos) << log;
  const nlohmann::json s2 = nlohmann::json::parse(ReadText(fs::path(dir) / "summary.json"));
  EXPECT_EQ(s2["designs_evaluated_this_run"].get<int>(), 0);
  EXPECT_EQ(s2["optimum"]["objective"].get<double>(), f_opt);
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
