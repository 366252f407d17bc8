// The built `wedgeshift` tool, run as a user runs it: help texts, a simulate run folder
// (trajectory.csv, metrics.json, config.yaml that repeats the run), `gears --json`,
// `statics --json`, and every error a user can meet: non-zero exit and exactly one line on
// stderr naming the file and the key.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/app/test_support/cli_text.h"
#include <nlohmann/json.hpp>

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);
const std::string kCli = WEDGESHIFT_CLI;

using cli_text::Lines;
using cli_text::Quote;
using cli_text::ReadText;
using cli_text::WriteText;

// Replaces the first occurrence of `from` (which must exist) by `to`.
std::string Edit(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "edit target not found: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

using cli_text::CliRun;

// A per-test scratch folder holding a copy of data/ (so broken copies of shipped files keep
// their relative component references) in which the CLI is run.
class Cli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = cli_text::ScratchFolder("wedgeshift_cli_test", kSource / "data"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Runs `wedgeshift <args>` in the scratch folder; args are passed to the shell as written.
  CliRun Run(const std::string& args) { return cli_text::RunIn(dir_, kCli, args); }

  // A user error: non-zero exit, nothing half-written on stdout matters, exactly one line
  // on stderr that contains every one of `parts`.
  void ExpectOneLineError(const std::string& args, const std::vector<std::string>& parts) {
    SCOPED_TRACE("wedgeshift " + args);
    const CliRun r = Run(args);
    EXPECT_NE(r.code, 0);
    const std::vector<std::string> lines = Lines(r.err);
    EXPECT_EQ(lines.size(), 1u) << "stderr:\n" << r.err;
    for (const std::string& p : parts)
      EXPECT_NE(r.err.find(p), std::string::npos) << "stderr: " << r.err << "\nmissing: " << p;
  }

  fs::path dir_;
};

TEST_F(Cli, HelpListsTheSubcommands) {
  const CliRun r = Run("--help");
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* s : {"simulate", "gears", "statics", "params"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST_F(Cli, EachSubcommandHelpMentionsItsArguments) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"simulate", {"SCENARIO", "--set", "--out"}},
      {"gears", {"GEARBOX", "--json"}},
      {"statics", {"ACTUATOR", "--json"}},
      {"params", {"SCENARIO"}}};
  for (const auto& [sub, words] : cases) {
    const CliRun r = Run(sub + " --help");
    EXPECT_EQ(r.code, 0) << sub << ": " << r.err;
    for (const std::string& w : words)
      EXPECT_NE(r.out.find(w), std::string::npos) << sub << " --help lacks " << w << "\n" << r.out;
  }
}

// Unit suffixes of trajectory columns (CONVENTIONS.md: SI, converted only at the edges).
bool HasUnitSuffix(const std::string& c) {
  static const std::vector<std::string> suffixes = {
      "_s",   "_pct", "_rpm", "_kmh", "_Nm", "_m_s2", "_rad", "_rad_s", "_A",   "_m_s3",
      "_m",   "_m_s", "_N",   "_W",   "_J",  "_bar", "_m2_s5"};
  for (const std::string& s : suffixes)
    if (c.size() > s.size() && c.compare(c.size() - s.size(), s.size(), s) == 0) return true;
  return false;
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Dimensionless by design: the shift-phase index, a clutch's held flag (0/1) and the slope
// indicator W = ±1 (whose name ends in _W like a power column, so it is named here).
bool IsDimensionlessByDesign(const std::string& c) {
  return c == "shift_phase" || EndsWith(c, "_held") || c == "slope_sign" || EndsWith(c, "_slope_sign");
}

nlohmann::json MetricsWithoutWallTime(const fs::path& file) {
  nlohmann::json j = nlohmann::json::parse(ReadText(file));
  j.erase("wall_time_s");
  return j;
}

void ExpectRunFolder(const fs::path& run, const std::string& scenario_name, std::size_t rows) {
  ASSERT_TRUE(fs::exists(run / "trajectory.csv"));
  ASSERT_TRUE(fs::exists(run / "metrics.json"));
  ASSERT_TRUE(fs::exists(run / "config.yaml"));
  const std::vector<std::string> csv = Lines(ReadText(run / "trajectory.csv"));
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv[0].rfind("time_s,", 0), 0u) << csv[0];
  std::vector<std::string> columns;
  {
    std::stringstream s(csv[0]);
    std::string c;
    while (std::getline(s, c, ',')) columns.push_back(c);
  }
  for (const std::string& c : columns)
    EXPECT_TRUE(HasUnitSuffix(c) || IsDimensionlessByDesign(c))
        << "column '" << c << "' has no unit suffix";
  EXPECT_EQ(csv.size(), rows + 1) << "header + one row per sample";
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const std::size_t commas = std::count(csv[i].begin(), csv[i].end(), ',');
    ASSERT_EQ(commas + 1, columns.size()) << "row " << i;
  }

  nlohmann::json m;
  ASSERT_NO_THROW(m = nlohmann::json::parse(ReadText(run / "metrics.json")));
  EXPECT_EQ(m["scenario"], scenario_name);
  EXPECT_EQ(m["completed"], true);
  ASSERT_TRUE(m.contains("solver"));
  EXPECT_GT(m["solver"]["steps"].get<double>(), 0.0);
  EXPECT_GT(m["solver"]["rhs_evals"].get<double>(), 0.0);
  EXPECT_TRUE(m["events"].is_array());
  EXPECT_FALSE(m.contains("error"));
}

TEST_F(Cli, SimulateWritesARunFolderThatRepeatsExactly) {
  // The 2-DOF scenario with both actuator kinds: the most columns, components and profiles.
  const CliRun r =
      Run("simulate data/scenarios/cb26_wedge_engage_in_1st.yaml --out run1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("cb26_wedge_engage_in_1st: done"), std::string::npos) << r.out;
  ExpectRunFolder(dir_ / "run1", "cb26_wedge_engage_in_1st", 1001);

  // config.yaml is self-contained: run it from another folder.
  fs::create_directories(dir_ / "elsewhere");
  fs::copy_file(dir_ / "run1/config.yaml", dir_ / "elsewhere/config.yaml");
  const CliRun again = Run("simulate elsewhere/config.yaml --out run2");
  ASSERT_EQ(again.code, 0) << again.err;
  ExpectRunFolder(dir_ / "run2", "cb26_wedge_engage_in_1st", 1001);
  EXPECT_EQ(MetricsWithoutWallTime(dir_ / "run2/metrics.json"),
            MetricsWithoutWallTime(dir_ / "run1/metrics.json"));
  EXPECT_EQ(ReadText(dir_ / "run2/trajectory.csv"), ReadText(dir_ / "run1/trajectory.csv"));
  EXPECT_EQ(ReadText(dir_ / "run2/config.yaml"), ReadText(dir_ / "run1/config.yaml"));
}

TEST_F(Cli, SimulateBenchAndOverrideLandInTheConfig) {
  const CliRun r = Run("simulate data/scenarios/f_bench_slope_a.yaml --out bench "
                       "--set bench.actuator.alpha_deg=9.5");
  ASSERT_EQ(r.code, 0) << r.err;
  ExpectRunFolder(dir_ / "bench", "f_bench_slope_a", 1501);
  EXPECT_NE(ReadText(dir_ / "bench/config.yaml").find("alpha_deg: 9.5"), std::string::npos);
}

// A metric of a run folder's metrics.json by its dotted key ("shift.end_phase.F_n_peak_N").
double MetricOf(const fs::path& run, const std::string& dotted) {
  const nlohmann::json j = nlohmann::json::parse(ReadText(run / "metrics.json"));
  const nlohmann::json* node = &j;
  std::stringstream s(dotted);
  std::string part;
  while (std::getline(s, part, '.')) {
    if (!node->is_object() || !node->contains(part)) {
      ADD_FAILURE() << run << ": no metric " << dotted;
      return NAN;
    }
    node = &(*node)[part];
  }
  return node->get<double>();
}

// Mean of a trajectory.csv column over the samples with t0 <= t <= t1.
double MeanOfColumn(const fs::path& run, const std::string& column, double t0, double t1) {
  const std::vector<std::string> lines = Lines(ReadText(run / "trajectory.csv"));
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    return cells;
  };
  const std::vector<std::string> header = split(lines.at(0));
  const auto c = std::find(header.begin(), header.end(), column) - header.begin();
  EXPECT_LT(c, static_cast<long>(header.size())) << column;
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> cells = split(lines[i]);
    const double t = std::stod(cells.at(0));
    if (t >= t0 && t <= t1) sum += std::stod(cells.at(c)), ++n;
  }
  EXPECT_GT(n, 10) << run << " " << column;
  return sum / n;
}

// Every "ours" cell of the paper table (paper_comparison.csv and stdout) is the value of its
// run's metrics.json (or, for the two ratios, what the runs' trajectories give), to the 4
// digits printed: none may be empty.
void ExpectPaperValuesAreTheRunsMetrics(const fs::path& p, const CliRun& r) {
  const fs::path a = p / "a_upshift_1_2_slope_a", d = p / "d_downshift_2_1_slope_a",
                 e = p / "e_upshift_5_6_slope_b", g = p / "g_dyno_1_2_15pct";
  const double t_cmd = MetricOf(a, "shift.command_time_s");
  const double t_a = MetricOf(a, "shift.shift_time_s");
  const double torque_ratio =
      MeanOfColumn(p / "b_upshift_1_2_slope_b", "output_torque_Nm", t_cmd, t_cmd + t_a) /
      MeanOfColumn(a, "output_torque_Nm", t_cmd, t_cmd + t_a);
  const double bench_ratio = MeanOfColumn(p / "f_bench_slope_a", "F_n_N", 0.3, 1.2) /
                             MeanOfColumn(p / "f_bench_slope_b", "F_n_N", 0.3, 1.2);
  const std::vector<std::pair<std::string, double>> expected = {
      {"(a) 1-2 Slope A: shift time", t_a},
      {"(a) end phase: F_n at its start", MetricOf(a, "shift.end_phase.F_n_start_N")},
      {"(a) end phase: F_n peak", MetricOf(a, "shift.end_phase.F_n_peak_N")},
      {"(a) end phase: time to the peak", MetricOf(a, "shift.end_phase.time_to_peak_s")},
      {"(b) 1-2 Slope B: locks (1 yes, 0 no)",
       MetricOf(p / "b_upshift_1_2_slope_b", "shift.completed")},
      {"(b)/(a) mean output torque over (a)'s shift", torque_ratio},
      {"(c) hydraulic 1-2: shift time (paper: close to (a))",
       MetricOf(p / "c_upshift_1_2_hydraulic", "shift.shift_time_s")},
      {"(d) 2-1 Slope A: shift time", MetricOf(d, "shift.shift_time_s")},
      {"(d) on-coming F_n peak", MetricOf(d, "shift.oncoming_peak_F_n_N")},
      {"(d) end phase: time to the peak", MetricOf(d, "shift.end_phase.time_to_peak_s")},
      {"(d) peak current", MetricOf(d, "shift.peak_current_A")},
      {"(d') 2-1 wrong slope: locks (1 yes, 0 no)",
       MetricOf(p / "d_downshift_2_1_wrong_slope", "shift.completed")},
      {"(e) 5-6 Slope B: shift time", MetricOf(e, "shift.shift_time_s")},
      {"(e) on-coming slope W (paper: B = -1)", MetricOf(e, "shift.oncoming_slope_W")},
      {"(e) end phase: F_n at its start", MetricOf(e, "shift.end_phase.F_n_start_N")},
      {"(e) end phase: F_n peak", MetricOf(e, "shift.end_phase.F_n_peak_N")},
      {"(e) end phase: time to the peak", MetricOf(e, "shift.end_phase.time_to_peak_s")},
      {"(e) peak current", MetricOf(e, "shift.peak_current_A")},
      {"(e') 5-6 wrong slope: shift time (paper: degrades)",
       MetricOf(p / "e_upshift_5_6_wrong_slope", "shift.shift_time_s")},
      {"(f) bench: mean F_n Slope A / Slope B", bench_ratio},
      {"(g) dyno 1-2 15 %: shift time", MetricOf(g, "shift.shift_time_s")},
      {"(g) on-coming F_n peak", MetricOf(g, "shift.oncoming_peak_F_n_N")},
      {"(g) end phase: time to the peak", MetricOf(g, "shift.end_phase.time_to_peak_s")},
  };
  // paper_comparison.csv: "quantity",paper,ours,ratio,unit — the same rows, in this order.
  const std::vector<std::string> lines = Lines(ReadText(p / "paper_comparison.csv"));
  ASSERT_EQ(lines.size(), expected.size() + 1);
  int full_precision = 0;  // cells with more digits than %.10g or the table would keep
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const std::string& line = lines[i + 1];
    SCOPED_TRACE(line);
    const std::size_t close = line.find("\",");
    ASSERT_EQ(line.substr(1, close - 1), expected[i].first);
    std::stringstream rest(line.substr(close + 2));
    std::string paper, ours;
    std::getline(rest, paper, ',');
    std::getline(rest, ours, ',');
    ASSERT_NE(ours, "nan") << "empty 'ours' cell";
    const double want = expected[i].second;
    EXPECT_NEAR(std::stod(ours), want, 5.001e-4 * std::abs(want)) << expected[i].first;
    // The printed table shows the same cell on the row's line.
    const std::size_t at = r.out.find(expected[i].first);
    ASSERT_NE(at, std::string::npos);
    const std::string printed = r.out.substr(at, r.out.find('\n', at) - at);
    // The CSV keeps every digit (shortest round trip); the table shows 4 significant ones.
    std::ostringstream four;
    four << std::setprecision(4) << std::stod(ours);
    EXPECT_NE(printed.find(" " + four.str() + " "), std::string::npos) << printed;
    if (ours.size() > 10) ++full_precision;
  }
  EXPECT_GT(full_precision, 10);
}

TEST_F(Cli, PaperRunsEveryScenarioAndWritesTheComparisonAndReports) {
  const CliRun r = Run("paper --out paper");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* row : {"(a) 1-2 Slope A: shift time", "(b) 1-2 Slope B: locks",
                          "(d) 2-1 Slope A: shift time", "(e) on-coming slope W",
                          "(f) bench: mean F_n Slope A / Slope B", "(g) dyno 1-2 15 %"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
  const std::string csv = ReadText(dir_ / "paper/paper_comparison.csv");
  EXPECT_EQ(csv.rfind("quantity,paper,ours,ratio,unit\n", 0), 0u);
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 20);
  for (const char* f : {"report.html", "fig11_upshift_1_2.html", "fig12_downshift_2_1.html",
                        "fig13_upshift_5_6.html", "fig15_bench.html", "fig16_dyno.html",
                        "a_upshift_1_2_slope_a/metrics.json", "g_dyno_1_2_15pct/trajectory.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "paper" / f)) << f;
  ExpectPaperValuesAreTheRunsMetrics(dir_ / "paper", r);
}

TEST_F(Cli, GearsJsonHasTheSevenRatios) {
  const CliRun r = Run("gears data/gearbox/6t40.yaml --json");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out;
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 7u);
  const std::vector<std::pair<std::string, double>> expected = {
      {"1", 4.584}, {"2", 2.965}, {"3", 1.912}, {"4", 1.446},
      {"5", 1.000}, {"6", 0.746}, {"R", -2.937}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(j[i]["gear"], expected[i].first);
    EXPECT_NEAR(j[i]["ratio"].get<double>(), expected[i].second, 1e-3) << expected[i].first;
    EXPECT_EQ(j[i]["slip_per_input_speed"].size(), 5u);
    EXPECT_EQ(j[i]["locked_torque_per_input_torque"].size(), 2u);
  }
  // The table form prints the same gears.
  const CliRun table = Run("gears data/gearbox/6t40.yaml");
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_NE(table.out.find("4.584"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("-2.937"), std::string::npos) << table.out;
}

TEST_F(Cli, StaticsJsonHasTheSelfLockingMarginAndRatio) {
  const CliRun r = Run("statics data/actuators/dual_wedge_consistent.yaml --json");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out;
  // MODEL.md §1: R_wb tan α = 0.01763 vs μ_s R_cp = 0.0147, about 20 %; ratio ≈ 6.0 at μ_k.
  EXPECT_NEAR(j["lever_m"].get<double>(), 0.1 * std::tan(10.0 * M_PI / 180.0), 1e-12);
  EXPECT_NEAR(j["friction_lever_m"].get<double>(), 0.0147, 1e-12);
  EXPECT_NEAR(j["self_locking_margin_m"].get<double>(), 0.017633 - 0.0147, 1e-5);
  EXPECT_NEAR(j["self_locking_margin_rel"].get<double>(), 0.20, 0.01);
  EXPECT_EQ(j["self_locking"], false);
  EXPECT_NEAR(j["kinetic"]["ratio_reinforced_to_weakened"].get<double>(), 6.0, 0.05);
  EXPECT_NEAR(j["kinetic"]["mu"].get<double>(), 0.12, 1e-12);
}

// ---- Errors a user can meet -------------------------------------------------------------

const char* kGear1 = "data/scenarios/gear1_throttle_steps.yaml";

TEST_F(Cli, UnknownKeyInTheScenario) {
  const std::string text = ReadText(dir_ / kGear1);
  WriteText(dir_ / "data/scenarios/typo.yaml",
            Edit(text, "J_out_kgm2: 0.05", "J_out_kgm2: 0.05\n  J_out_kg_m2: 0.05"));
  ExpectOneLineError("simulate data/scenarios/typo.yaml --out run",
                     {"data/scenarios/typo.yaml", "powertrain.J_out_kg_m2", "unknown key",
                      "J_out_kgm2"});
}

TEST_F(Cli, OutOfRangeSet) {
  ExpectOneLineError(std::string("simulate ") + kGear1 + " --out run --set powertrain.J_out_kgm2=1000",
                     {"--set", "powertrain.J_out_kgm2", "1000", "out of range", "[0, 100]"});
}

TEST_F(Cli, UnknownSetKey) {
  ExpectOneLineError(std::string("simulate ") + kGear1 + " --out run --set powertrain.J_outx=1",
                     {kGear1, "--set", "'powertrain.J_outx'", "did you mean powertrain.J_out_kgm2"});
}

TEST_F(Cli, SetWithoutEquals) {
  ExpectOneLineError(std::string("simulate ") + kGear1 + " --out run --set powertrain.J_out_kgm2",
                     {"--set", "'powertrain.J_out_kgm2'", "expected key=value"});
}

TEST_F(Cli, SetOfTheWrongType) {
  ExpectOneLineError(std::string("simulate ") + kGear1 + " --out run --set powertrain.J_out_kgm2=abc",
                     {"--set", "powertrain.J_out_kgm2", "expected a number", "'abc'"});
}

TEST_F(Cli, MissingScenarioFileExitsNonZeroNamingIt) {
  const CliRun r = Run("simulate data/scenarios/no_such_scenario.yaml --out run");
  EXPECT_NE(r.code, 0);
  const std::vector<std::string> lines = Lines(r.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines[0].find("data/scenarios/no_such_scenario.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

// Command-line syntax errors (missing file, no subcommand, unknown option) are one line too:
// without CLI11's second line "Run with --help for more information.".
TEST_F(Cli, ParseErrorsAreOneLine) {
  ExpectOneLineError("simulate data/scenarios/no_such_scenario.yaml --out run",
                     {"data/scenarios/no_such_scenario.yaml"});
  ExpectOneLineError("gears data/gearbox/no_such.yaml", {"data/gearbox/no_such.yaml"});
  ExpectOneLineError("", {"subcommand"});
  ExpectOneLineError("simulate data/scenarios/gear1_throttle_steps.yaml --outdir run",
                     {"--outdir"});
}

TEST_F(Cli, ScenarioWithAMissingComponentFile) {
  const std::string text = ReadText(dir_ / kGear1);
  WriteText(dir_ / "data/scenarios/no_engine.yaml",
            Edit(text, "../engine/gasoline_2p4l.yaml", "../engine/missing_engine.yaml"));
  ExpectOneLineError("simulate data/scenarios/no_engine.yaml --out run",
                     {"data/scenarios/no_engine.yaml", "powertrain.engine", "missing_engine.yaml",
                      "cannot open"});
}

TEST_F(Cli, WrongTypeInTheScenario) {
  const std::string text = ReadText(dir_ / kGear1);
  WriteText(dir_ / "data/scenarios/wrong_type.yaml",
            Edit(text, "J_out_kgm2: 0.05", "J_out_kgm2: \"0.05\""));
  ExpectOneLineError("simulate data/scenarios/wrong_type.yaml --out run",
                     {"data/scenarios/wrong_type.yaml", "powertrain.J_out_kgm2",
                      "expected a number", "got the text"});
  WriteText(dir_ / "data/scenarios/wrong_type2.yaml",
            Edit(text, "locked: [C1234, CB1R]", "locked: C1234"));
  ExpectOneLineError("simulate data/scenarios/wrong_type2.yaml --out run",
                     {"data/scenarios/wrong_type2.yaml", "powertrain.locked"});
}

TEST_F(Cli, ActuatorFileGivenToTheWrongCommand) {
  ExpectOneLineError("statics data/gearbox/6t40.yaml",
                     {"data/gearbox/6t40.yaml", "members", "unknown key", "alpha_deg"});
}

// A copy of the 6T40 with fixed link C3–R2 pointing at a member that does not exist.
void WriteBadGearbox(const fs::path& dir) {
  const std::string text = ReadText(dir / "data/gearbox/6t40.yaml");
  WriteText(dir / "data/gearbox/bad_6t40.yaml", Edit(text, "{a: C3, b: R2}", "{a: C3, b: R9}"));
  const std::string sc = ReadText(dir / kGear1);
  WriteText(dir / "data/scenarios/bad_gearbox.yaml",
            Edit(sc, "../gearbox/6t40.yaml", "../gearbox/bad_6t40.yaml"));
}

TEST_F(Cli, GearboxWithAnUnknownMember) {
  WriteBadGearbox(dir_);
  const std::vector<std::string> parts = {"data/gearbox/bad_6t40.yaml", "fixed_links[1].b",
                                          "unknown member 'R9'", "S1, R1, C1, S2, R2, C2"};
  ExpectOneLineError("gears data/gearbox/bad_6t40.yaml", parts);
  ExpectOneLineError("simulate data/scenarios/bad_gearbox.yaml --out run", parts);
}

// An error at the root of a gearbox file has the loader's "<file>: <key.path>: ..." form, not
// "<file>.fixed_links[1].b".
TEST_F(Cli, GearboxErrorSeparatesFileAndKey) {
  WriteBadGearbox(dir_);
  ExpectOneLineError("gears data/gearbox/bad_6t40.yaml",
                     {"data/gearbox/bad_6t40.yaml: fixed_links[1].b: unknown member 'R9'"});
}

// A scenario whose model cannot be assembled (actuator on a rigidly locked clutch): the
// message names the key.
TEST_F(Cli, ActuatorOnALockedClutch) {
  const std::string text = ReadText(dir_ / "data/scenarios/cb26_wedge_engage_in_1st.yaml");
  WriteText(dir_ / "data/scenarios/on_locked.yaml",
            Edit(text, "clutch: CB26", "clutch: C1234"));
  ExpectOneLineError("simulate data/scenarios/on_locked.yaml --out run",
                     {"powertrain.wedge_actuators[0].clutch", "'C1234'", "powertrain.locked"});
}

// Model-assembly errors thrown by Simulate() name the scenario file and the key, locked-set
// errors included (powertrain.locked).
TEST_F(Cli, ModelAssemblyErrorsNameTheFileAndKey) {
  const std::string text = ReadText(dir_ / "data/scenarios/cb26_wedge_engage_in_1st.yaml");
  WriteText(dir_ / "data/scenarios/on_locked.yaml",
            Edit(text, "clutch: CB26", "clutch: C1234"));
  ExpectOneLineError("simulate data/scenarios/on_locked.yaml --out run",
                     {"data/scenarios/on_locked.yaml", "powertrain.wedge_actuators[0].clutch"});
  const std::string g1 = ReadText(dir_ / kGear1);
  WriteText(dir_ / "data/scenarios/over.yaml",
            Edit(g1, "locked: [C1234, CB1R]", "locked: [C1234, CB1R, CB26]"));
  ExpectOneLineError("simulate data/scenarios/over.yaml --out run",
                     {"data/scenarios/over.yaml", "powertrain.locked", "over-constrained"});
}

TEST_F(Cli, OverConstrainedLockedSetExitsWithOneLine) {
  const std::string g1 = ReadText(dir_ / kGear1);
  WriteText(dir_ / "data/scenarios/over.yaml",
            Edit(g1, "locked: [C1234, CB1R]", "locked: [C1234, CB1R, CB26]"));
  ExpectOneLineError("simulate data/scenarios/over.yaml --out run",
                     {"{C1234, CB1R, CB26}", "over-constrained", "lock fewer clutches"});
}

}  // namespace
}  // namespace wedgeshift
