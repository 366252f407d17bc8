// Issue 26: the generated shift scenarios of every 6T40 shift (data/scenarios/all_shifts/,
// written by docs/scripts/gen_all_shifts.py from data/layouts/). Every one, with the all-wedge
// layout and with the hydraulic baseline, loads through the strict reader and simulates; the
// shift completes within its time limit, under the current limit, on the slope the §4.1 rule
// picks, and ends in the target gear; its start is settled (the old gear held, the speeds and
// the shaft torque steady before the command); the problems and the batch name them all.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "core/powertrain/gearbox.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);
const fs::path kDir = kSource / "data/scenarios/all_shifts";

std::vector<fs::path> YamlFiles(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

double M(const SimulateOutcome& r, const std::string& key) { return r.result.MetricValue(key); }

// The signal at the first sample at or after t.
double At(const SimulateOutcome& r, const std::string& column, double t) {
  const Trajectory& tr = r.result.trajectory;
  const int c = tr.Column(column);
  for (const auto& row : tr.rows)
    if (row[0] >= t - 1e-12) return row[c];
  return tr.rows.back()[c];
}

// The gear's input/output ratio from the shipped gearbox (data, not a number of this test).
double GearRatio(const Scenario& sc, const std::string& gear) {
  for (const GearAnalysis& g : AnalyzeAllGears(sc.powertrain.gearbox))
    if (g.gear == gear) return g.ratio;
  ADD_FAILURE() << "no gear " << gear;
  return NAN;
}

// The shift plan: every (shift, throttle) it lists.
std::set<std::string> PlannedIds() {
  const YAML::Node plan = YAML::LoadFile((kSource / "data/layouts/all_shifts_plan.yaml").string());
  std::set<std::string> ids;
  for (const YAML::Node& s : plan["shifts"]) {
    const std::string kind = s["kind"].as<std::string>();
    const std::string gears = s["from_gear"].as<std::string>() + "_" + s["to_gear"].as<std::string>();
    for (const YAML::Node& t : s["throttle_pct"]) {
      if (kind == "power_off")
        ids.insert("downshift_" + gears + "_power_off");
      else
        ids.insert(kind + "_" + gears + "_" + t.as<std::string>() + "pct");
    }
  }
  return ids;
}

TEST(AllShifts, EveryPlannedShiftHasAScenarioAHydraulicBaselineAndAProblem) {
  const std::set<std::string> ids = PlannedIds();
  // Ten single-step shifts: five up, five power-off down, two kick-downs; 26 operating points.
  EXPECT_EQ(ids.size(), 26u);
  std::set<std::string> scen, hyd, prob;
  for (const fs::path& p : YamlFiles(kDir)) scen.insert(p.stem().string());
  for (const fs::path& p : YamlFiles(kDir / "hydraulic")) hyd.insert(p.stem().string());
  for (const fs::path& p : YamlFiles(kSource / "data/optim/all_shifts")) prob.insert(p.stem().string());
  EXPECT_EQ(scen, ids);
  EXPECT_EQ(hyd, ids);
  EXPECT_EQ(prob, ids);
  // The batch names each problem once, grouped by shift, with its throttle.
  const YAML::Node batch = YAML::LoadFile((kSource / "data/optim/all_shifts.yaml").string());
  std::set<std::string> in_batch;
  for (const YAML::Node& e : batch["problems"]) {
    const std::string stem = fs::path(e["file"].as<std::string>()).stem().string();
    EXPECT_TRUE(in_batch.insert(stem).second) << stem << " twice";
    EXPECT_EQ(stem.rfind(e["map"].as<std::string>(), 0), 0u) << stem;
    if (stem.find("power_off") == std::string::npos)
      EXPECT_NE(stem.find("_" + e["throttle_pct"].as<std::string>() + "pct"), std::string::npos) << stem;
    else
      EXPECT_EQ(e["throttle_pct"].as<double>(), 0.0) << stem;
  }
  EXPECT_EQ(in_batch, ids);
}

struct Case {
  fs::path file;
  bool hydraulic;
};

std::vector<Case> AllCases() {
  std::vector<Case> out;
  for (const fs::path& p : YamlFiles(kDir)) out.push_back({p, false});
  for (const fs::path& p : YamlFiles(kDir / "hydraulic")) out.push_back({p, true});
  return out;
}

TEST(AllShifts, EveryShiftCompletesUnderTheCurrentLimitIntoTheTargetGear) {
  const std::vector<Case> cases = AllCases();
  ASSERT_GE(cases.size(), 52u);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file.string());
    Scenario sc;
    LoadScenarioFile(c.file.string(), &sc);
    const ShiftCalibration& cal = sc.powertrain.shift;
    const SimulateOutcome r = Simulate(sc);
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(M(r, "shift.completed"), 1.0);
    EXPECT_LE(M(r, "shift.shift_time_s"), cal.time_limit);
    // The final state is the new gear: input / output speed is its ratio.
    EXPECT_NEAR(M(r, "final.input_speed_rpm") / M(r, "final.output_speed_rpm"),
                GearRatio(sc, cal.to_gear), 2e-3);
    if (c.hydraulic) continue;
    // Under every actuator's current limit.
    double i_max = INFINITY;
    for (const auto& w : sc.powertrain.wedge_actuators) i_max = std::min(i_max, w.hardware.I_max);
    EXPECT_LE(M(r, "shift.peak_current_A"), i_max + 1e-9);
    // The §4.1 slope: the sign of the on-coming clutch's slip in its frame at the command.
    const std::string on = sc.powertrain.wedge_actuators[0].clutch;
    const double slip0 = At(r, on + "_slip_rpm", cal.command_time);
    const int orientation = sc.powertrain.wedge_actuators[0].orientation;
    EXPECT_EQ(M(r, "shift.oncoming_slope_W"), orientation * slip0 >= 0 ? 1.0 : -1.0);
    EXPECT_EQ(M(r, "final." + on + "_held"), 1.0);  // the on-coming clutch is locked
  }
}

// The start is settled: without the command (moved past the end), over 0.3 s the off-going
// clutch stays held, the engine and input speeds move by less than 2 % and the shaft torque by
// less than 10 % (a hand-guessed state would start with a converter or shaft transient).
TEST(AllShifts, EveryStartIsASettledStateInTheOldGear) {
  for (const fs::path& f : YamlFiles(kDir)) {
    SCOPED_TRACE(f.string());
    Scenario sc;
    LoadScenarioFile(f.string(), &sc,
                     Overrides::Parse({"t_end_s=0.3", "powertrain.shift.command_time_s=10"}));
    const SimulateOutcome r = Simulate(sc);
    ASSERT_TRUE(r.ok()) << r.error;
    const std::string off = sc.powertrain.held.at(0);
    EXPECT_EQ(M(r, "min." + off + "_held"), 1.0);
    for (const char* s : {"engine_speed_rpm", "input_speed_rpm"}) {
      const double a = At(r, s, 0.0), b = At(r, s, 0.3);
      EXPECT_LT(std::abs(b - a), 0.02 * std::abs(a)) << s << " " << a << " -> " << b;
    }
    const double t0 = At(r, "output_torque_Nm", 0.0);
    const double lo = M(r, "min.output_torque_Nm"), hi = M(r, "max.output_torque_Nm");
    EXPECT_LT(hi - lo, 0.1 * std::abs(t0) + 2.0) << "output torque " << lo << " .. " << hi;
  }
}

}  // namespace
}  // namespace wedgeshift
