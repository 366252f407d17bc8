// Issue 26: the shipped batch of every 6T40 shift (data/optim/all_shifts.yaml), run as a user
// runs it but on a tiny budget (BOBYQA, 2 evaluations per problem: the files, the maps and the
// report, not the optimum): one DCM 2.0 file that reads back (tests/optim/test_support/
// dcm_reader.h) holding, per shift, one KENNFELD per calibration quantity over the shift's
// throttles with the knots of each problem's calibration.yaml, the phase lengths and thresholds
// over throttle; one report row per problem linking its report; the summary naming every
// problem without a feasible calibration, with the reason. The full default-budget batch is
// AllShiftsBatch.FullBatch* (label `long`, see there).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "io/yaml_archive.h"
#include "core/shift/shift_calibration.h"
#include "optim/shift_problem.h"
#include "tests/app/test_support/cli_text.h"
#include "tests/optim/test_support/dcm_reader.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);
const std::string kCli = WEDGESHIFT_CLI;
using cli_text::CliRun;
using cli_text::ReadText;
using dcm_reader::DcmBlock;

struct Member {
  double throttle;
  std::string name;  // the problem's name: its folder under the batch's output
};

// map group -> its problems in throttle order, from the shipped batch file.
std::map<std::string, std::vector<Member>> Groups(const fs::path& data) {
  const YAML::Node b = YAML::LoadFile((data / "optim/all_shifts.yaml").string());
  std::map<std::string, std::vector<Member>> g;
  for (const YAML::Node& e : b["problems"]) {
    const ProblemFile pf = LoadProblemFile((data / "optim" / e["file"].as<std::string>()).string());
    g[e["map"].as<std::string>()].push_back({e["throttle_pct"].as<double>(), pf.name});
  }
  for (auto& [name, m] : g)
    std::sort(m.begin(), m.end(), [](const Member& a, const Member& b) { return a.throttle < b.throttle; });
  return g;
}

// The profiles of a phase with the DCM's key and the factor from SI to the key's unit.
struct Prof {
  const char* key;
  const Profile* p;
  double to_key;
};
std::vector<Prof> Profiles(const ShiftPhase& ph) {
  return {{"oncoming_current", &ph.oncoming_current, 1.0},
          {"offgoing_current", &ph.offgoing_current, 1.0},
          {"oncoming_pressure", &ph.oncoming_pressure, 1e-5},
          {"offgoing_pressure", &ph.offgoing_pressure, 1e-5},
          {"oncoming_force", &ph.oncoming_force, 1.0},
          {"offgoing_force", &ph.offgoing_force, 1.0}};
}
bool IsDefault(const Profile& p) { return p.time.size() == 1 && p.value[0] == 0.0; }

class AllShiftsBatch : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = cli_text::ScratchFolder("wedgeshift_all_shifts", kSource / "data"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  CliRun Run(const std::string& args) { return cli_text::RunIn(dir_, kCli, args); }
  nlohmann::json Json(const fs::path& rel) { return nlohmann::json::parse(ReadText(dir_ / rel)); }
  fs::path dir_;
};

// Checks the batch folder `out` against the batch file; returns the problems' names.
void ExpectBatchFolder(const fs::path& dir, const std::string& out, const std::string& stdout_text) {
  const auto groups = Groups(dir / "data");
  std::size_t problems = 0;
  for (const auto& [g, m] : groups) problems += m.size();
  // Ten single-step shifts, each its own map group (26 operating points).
  EXPECT_EQ(groups.size(), 12u) << "5 upshifts, 5 power-off downshifts, 2 kick-downs";
  EXPECT_EQ(problems, 26u);

  std::string format;
  std::vector<std::string> duplicates;
  const auto dcm = dcm_reader::ReadDcm(ReadText(dir / out / "calibration.dcm"), &format, &duplicates);
  EXPECT_EQ(format, "2.0");
  EXPECT_TRUE(duplicates.empty()) << "labels written twice: " << duplicates.front();
  for (const auto& [g, members] : groups) {
    SCOPED_TRACE(g);
    std::vector<ShiftCalibration> cs;
    std::vector<double> th;
    for (const Member& m : members) {
      ShiftCalibration c;
      LoadYamlFile((dir / out / m.name / "calibration.yaml").string(), &c);
      cs.push_back(c);
      th.push_back(m.throttle);
      // Each calibration also stands alone, labelled by its problem's name.
      EXPECT_EQ(dcm.count(m.name + ".time_limit"), 1u) << m.name;
    }
    // Every KENNFELD of the group: exactly one per quantity (a non-default profile of a phase)
    // and one of its knot times.
    std::set<std::string> expected, found;
    for (const auto& [name, b] : dcm)
      if (b.kind == "KENNFELD" && name.rfind(g + ".", 0) == 0) found.insert(name);
    for (std::size_t p = 0; p < cs[0].phases.size(); ++p) {
      const std::string ph = cs[0].phases[p].name;
      const DcmBlock& d = dcm.at(g + "." + ph + ".duration");
      EXPECT_EQ(d.kind, "KENNLINIE");
      EXPECT_EQ(d.x, th);
      for (std::size_t j = 0; j < cs.size(); ++j) EXPECT_EQ(d.w.at(j), cs[j].phases[p].duration);
      const auto r0 = Profiles(cs[0].phases[p]);
      for (std::size_t k = 0; k < r0.size(); ++k) {
        if (IsDefault(*r0[k].p)) continue;
        const std::string label = g + "." + ph + "." + r0[k].key;
        expected.insert(label);
        expected.insert(label + ".time");
        const DcmBlock& v = dcm.at(label);
        const DcmBlock& t = dcm.at(label + ".time");
        for (const DcmBlock* b : {&v, &t}) {
          EXPECT_EQ(b->nx, r0[k].p->time.size()) << label;
          EXPECT_EQ(b->ny, cs.size()) << label;
          EXPECT_EQ(b->y, th) << label;
          EXPECT_EQ(b->unit_y, "\"%\"") << label;
        }
        ASSERT_EQ(v.w.size(), cs.size() * r0[k].p->time.size()) << label;
        for (std::size_t j = 0; j < cs.size(); ++j) {
          const Profile& pr = *Profiles(cs[j].phases[p])[k].p;
          for (std::size_t i = 0; i < pr.time.size(); ++i) {
            EXPECT_DOUBLE_EQ(v.w[j * pr.time.size() + i], pr.value[i] * r0[k].to_key) << label;
            EXPECT_DOUBLE_EQ(t.w[j * pr.time.size() + i], pr.time[i]) << label;
          }
        }
      }
    }
    EXPECT_EQ(found, expected);
    EXPECT_FALSE(expected.empty());
    const DcmBlock& thr = dcm.at(g + ".slip_threshold");
    EXPECT_EQ(thr.x, th);
    for (std::size_t j = 0; j < cs.size(); ++j) EXPECT_NEAR(thr.w.at(j), cs[j].slip_threshold * 30 / M_PI, 1e-6);
  }

  // One report row per problem, linking its report; the summary agrees with each problem's own.
  const std::string html = ReadText(dir / out / "report.html");
  const nlohmann::json sum = nlohmann::json::parse(ReadText(dir / out / "summary.json"));
  ASSERT_EQ(sum["problems"].size(), problems);
  std::set<std::string> infeasible;
  for (const auto& row : sum["problems"]) {
    const std::string name = row["name"].get<std::string>();
    EXPECT_NE(html.find("<a href=\"" + name + "/report.html\">"), std::string::npos) << name;
    const nlohmann::json own = nlohmann::json::parse(ReadText(dir / out / name / "summary.json"));
    EXPECT_EQ(row["status"].get<std::string>(), own["feasible"].get<bool>() ? "feasible" : "infeasible");
    EXPECT_EQ(row["objective_before"].get<double>(), own["before"]["objective"].get<double>());
    EXPECT_TRUE(row["metrics_after"].contains("shift.shift_time_s")) << name;
    if (!own["feasible"].get<bool>()) {
      infeasible.insert(name);
      EXPECT_EQ(row["infeasible_reason"], own["infeasible_reason"]);
    }
  }
  std::set<std::string> named;
  for (const auto& w : sum["infeasible"]) {
    const std::string s = w.get<std::string>();
    named.insert(s.substr(0, s.find(':')));
    EXPECT_NE(s.find("violated"), std::string::npos) << s;  // the reason: which limit, by how much
    EXPECT_NE(html.find(s.substr(0, s.find(':'))), std::string::npos);
    EXPECT_NE(stdout_text.find(s), std::string::npos) << stdout_text;
  }
  EXPECT_EQ(named, infeasible);
  EXPECT_EQ(sum["all_feasible"].get<bool>(), infeasible.empty());
  if (!infeasible.empty()) {
    EXPECT_NE(html.find("id=\"infeasible\""), std::string::npos);
    EXPECT_NE(stdout_text.find("without a feasible calibration"), std::string::npos);
  }
}

TEST_F(AllShiftsBatch, OneDcmWithAMapPerQuantityPerShiftAReportRowPerShiftAndTheInfeasibleNamed) {
  const CliRun r = Run("optimise data/optim/all_shifts.yaml --out batch --jobs 2 "
                       "--solver nlopt:LN_BOBYQA --max-evaluations 2");
  // Exit code 0 when every problem is feasible, 2 when one is not (then the summary names it).
  ASSERT_TRUE(r.code == 0 || r.code == 2) << r.out << r.err;
  EXPECT_EQ(r.code, Json("batch/summary.json")["all_feasible"].get<bool>() ? 0 : 2);
  EXPECT_NE(r.out.find("[26/26]"), std::string::npos) << r.out;
  ExpectBatchFolder(dir_, "batch", r.out);
}

TEST_F(AllShiftsBatch, TwoProblemsOfOneMapAtOneThrottleOrAMapNamedLikeAProblemAreErrors) {
  // The batch file `name`.yaml with `problems`: one line on stderr naming each of `parts`.
  const auto expect_error = [&](const std::string& name, const std::string& problems,
                                std::initializer_list<const char*> parts) {
    cli_text::WriteText(dir_ / ("data/optim/" + name + ".yaml"),
                        "name: " + name + "\nproblems:\n" + problems);
    const CliRun r = Run("optimise data/optim/" + name + ".yaml --out " + name);
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const char* part : parts)
      EXPECT_NE(r.err.find(part), std::string::npos) << r.err << "\nmissing: " << part;
  };
  expect_error("dup",
               "  - {file: all_shifts/upshift_2_3_30pct.yaml, map: up23, throttle_pct: 30}\n"
               "  - {file: all_shifts/upshift_2_3_50pct.yaml, map: up23, throttle_pct: 30}\n",
               {"data/optim/dup.yaml", "problems[1].throttle_pct", "already problems[0]"});
  // A map named like a problem would write its DCM labels twice.
  expect_error("same",
               "  - {file: all_shifts/downshift_6_5_power_off.yaml, map: downshift_6_5_power_off}\n",
               {"data/optim/same.yaml", "problems[0].map", "name of problems[0]"});
}

// The whole batch with the default solver and budget (about a minute on 2 cores): every
// optimised calibration, re-simulated from its DIR/<problem>/scenario.yaml, locks in time under
// the current limit; every problem ends feasible and no worse than its start; the shift map
// (docs/scripts/shift_map.py) with these calibrations runs all ten shifts. Skipped unless
// WEDGESHIFT_LONG_TESTS=1: the ctest entry optim.all_shifts_full_batch (label `long`, built with
// -DWEDGESHIFT_LONG_TESTS=ON) sets it; `ctest -L long` runs it.
TEST_F(AllShiftsBatch, FullBatchEveryOptimisedShiftCompletesAndNoFeasibleStartGetsWorse) {
  const char* on = std::getenv("WEDGESHIFT_LONG_TESTS");
  if (!on || std::string(on) != "1") GTEST_SKIP() << "long: set WEDGESHIFT_LONG_TESTS=1 (ctest -L long)";
  const CliRun r = Run("optimise data/optim/all_shifts.yaml --out batch --jobs 2");
  ASSERT_TRUE(r.code == 0 || r.code == 2) << r.out << r.err;
  ExpectBatchFolder(dir_, "batch", r.out);
  const nlohmann::json sum = Json("batch/summary.json");
  // Since session 8 every problem is feasible (the kick-downs on their reaction's slope with the
  // derived limit family, data/layouts/README.md) and none ends worse than its start.
  EXPECT_TRUE(sum["all_feasible"].get<bool>());
  for (const auto& row : sum["problems"]) {
    const std::string name = row["name"].get<std::string>();
    SCOPED_TRACE(name);
    const nlohmann::json own = Json(fs::path("batch") / name / "summary.json");
    EXPECT_TRUE(own["feasible"].get<bool>());
    EXPECT_LE(own["after"]["objective"].get<double>(), own["before"]["objective"].get<double>());
    const CliRun s = Run("simulate batch/" + name + "/scenario.yaml --out again_" + name);
    ASSERT_EQ(s.code, 0) << s.err;
    const nlohmann::json m = Json("again_" + name + "/metrics.json");
    EXPECT_EQ(m["shift"]["completed"].get<double>(), 1.0);
    EXPECT_LE(m["shift"]["peak_current_A"].get<double>(), 4.0 + 1e-9);
  }
  // The shift map with the optimised calibrations: all ten shifts lock and hold.
  const std::string map = "python3 " + (kSource / "docs/scripts/shift_map.py").string() + " --tool " +
                          kCli + " --calibrations " + (dir_ / "batch").string() + " --out " +
                          (dir_ / "map").string() + " --check > " + (dir_ / "map.log").string() + " 2>&1";
  EXPECT_EQ(std::system(map.c_str()), 0) << ReadText(dir_ / "map.log");
}

}  // namespace
}  // namespace wedgeshift
