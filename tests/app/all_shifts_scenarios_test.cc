// Issue 26: the generated shift scenarios of every 6T40 shift (data/scenarios/all_shifts/,
// written by docs/scripts/gen_all_shifts.py from data/layouts/). Every one, with the all-wedge
// layout and with the hydraulic baseline, loads through the strict reader and simulates; the
// shift locks within its time limit, under the current limit, on the slope the §4.1 rule
// picks, and the new gear holds where data/layouts/all_shifts_starts.yaml (generated) says it
// does; its start is settled (the old gear held, converter and shaft steady before the
// command); the plan, the scenarios, the problems and the batch name the same shifts.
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
#include "io/yaml_archive.h"
#include "core/actuator/dual_wedge.h"
#include "core/actuator/hydraulic.h"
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

// The layouts: every shifting clutch of the gearbox once, its hardware loading with the strict
// reader, a wedge's orientation a sign; and each generated scenario uses its layout's values.
TEST(AllShifts, LayoutsPutOneActuatorOnEveryShiftingClutch) {
  Scenario any;
  LoadScenarioFile((kDir / "upshift_1_2_30pct.yaml").string(), &any);
  std::set<std::string> clutches;
  for (const auto& c : any.powertrain.gearbox.clutches) clutches.insert(c.name);
  EXPECT_EQ(clutches.size(), 5u);
  std::map<std::string, int> orientation;
  for (const char* f : {"6t40_wedge.yaml", "6t40_hydraulic.yaml"}) {
    SCOPED_TRACE(f);
    const fs::path p = kSource / "data/layouts" / f;
    const YAML::Node y = YAML::LoadFile(p.string());
    const bool wedge = y["kind"].as<std::string>() == "wedge";
    std::set<std::string> seen;
    for (const YAML::Node& a : y["actuators"]) {
      const std::string c = a["clutch"].as<std::string>();
      EXPECT_TRUE(seen.insert(c).second) << c << " twice";
      const std::string hw = (p.parent_path() / a["hardware"].as<std::string>()).string();
      if (wedge) {
        DualWedgeParams d;
        EXPECT_NO_THROW(LoadYamlFile(hw, &d)) << hw;
        orientation[c] = a["orientation"].as<int>();
        EXPECT_EQ(std::abs(orientation[c]), 1) << c;
      } else {
        HydraulicParams h;
        EXPECT_NO_THROW(LoadYamlFile(hw, &h)) << hw;
      }
    }
    EXPECT_EQ(seen, clutches);
  }
  for (const fs::path& f : YamlFiles(kDir)) {
    Scenario sc;
    LoadScenarioFile(f.string(), &sc);
    for (const auto& w : sc.powertrain.wedge_actuators)
      EXPECT_EQ(w.orientation, orientation.at(w.clutch)) << f << " " << w.clutch;
  }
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

// data/layouts/all_shifts_starts.yaml (generated with the scenarios): per scenario whether
// its starting calibration locks and whether the new gear then holds.
std::map<std::string, std::pair<bool, bool>> Starts() {
  const YAML::Node y = YAML::LoadFile((kSource / "data/layouts/all_shifts_starts.yaml").string());
  std::map<std::string, std::pair<bool, bool>> out;
  for (const YAML::Node& e : y["starts"])
    out[e["name"].as<std::string>()] = {e["locks"].as<bool>(), e["holds"].as<bool>()};
  return out;
}

TEST(AllShifts, EveryShiftCompletesUnderTheCurrentLimitIntoTheTargetGear) {
  const std::vector<Case> cases = AllCases();
  ASSERT_GE(cases.size(), 52u);
  const auto starts = Starts();
  EXPECT_EQ(starts.size(), PlannedIds().size());
  int wedge_holds = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file.string());
    Scenario sc;
    LoadScenarioFile(c.file.string(), &sc);
    const ShiftCalibration& cal = sc.powertrain.shift;
    const SimulateOutcome r = Simulate(sc);
    ASSERT_TRUE(r.ok()) << r.error;
    // Every shift locks within its time limit, with either layout.
    EXPECT_EQ(M(r, "shift.completed"), 1.0);
    EXPECT_LE(M(r, "shift.shift_time_s"), cal.time_limit);
    const std::string on = c.hydraulic ? sc.powertrain.hydraulic_actuators[0].clutch
                                       : sc.powertrain.wedge_actuators[0].clutch;
    const bool held = M(r, "final." + on + "_held") == 1.0;
    const double ratio = M(r, "final.input_speed_rpm") / M(r, "final.output_speed_rpm");
    if (c.hydraulic) {
      // The piston holds the new gear: the final state is its ratio.
      EXPECT_TRUE(held);
      EXPECT_NEAR(ratio, GearRatio(sc, cal.to_gear), 2e-3);
      continue;
    }
    // The generated manifest says what the start does; the run must agree with it.
    const auto it = starts.find(c.file.stem().string());
    ASSERT_NE(it, starts.end());
    EXPECT_TRUE(it->second.first);
    EXPECT_EQ(held, it->second.second) << "all_shifts_starts.yaml is stale: rerun gen_all_shifts.py";
    if (held) {
      EXPECT_NEAR(ratio, GearRatio(sc, cal.to_gear), 2e-3);
      ++wedge_holds;
    }
    // Under every actuator's current limit.
    double i_max = INFINITY;
    for (const auto& w : sc.powertrain.wedge_actuators) i_max = std::min(i_max, w.hardware.I_max);
    EXPECT_LE(M(r, "shift.peak_current_A"), i_max + 1e-9);
    // The on-coming slope is the one the new gear's reaction drags the block onto
    // (gen_all_shifts.py calibration()): the §4.1 rule's (the sign of the on-coming slip in its
    // frame at the command) for every upshift and power-off downshift; the other one, through
    // wrong_slope, for the kick-downs, whose on-coming clutch slips against its later reaction
    // before sync. Checked against the run: the held clutch's final torque in its frame.
    const double slip0 = At(r, on + "_slip_rpm", cal.command_time);
    const int orientation = sc.powertrain.wedge_actuators[0].orientation;
    const double W_rule = orientation * slip0 >= 0 ? 1.0 : -1.0;
    const bool kickdown = c.file.stem().string().rfind("kickdown_", 0) == 0;
    EXPECT_EQ(cal.wrong_slope, kickdown);
    EXPECT_EQ(M(r, "shift.oncoming_slope_W"), kickdown ? -W_rule : W_rule);
    if (held)
      EXPECT_EQ(M(r, "shift.oncoming_slope_W"),
                orientation * M(r, "final." + on + "_clutch_torque_Nm") >= 0 ? 1.0 : -1.0);
  }
  // Every start holds its new gear (the 2->1 kick-downs at 30/50 % broke away on the §4.1
  // slope: data/layouts/README.md).
  EXPECT_EQ(wedge_holds, static_cast<int>(starts.size()));
}

// The start is settled: without the shift (kind none), over 0.3 s the off-going clutch stays
// held, the converter's speed ratio moves by less than 0.01 and the vehicle acceleration and
// the shaft torque by less than 10 % (plus a small floor) of their starting values: the state
// is the old gear's quasi-steady one at that throttle (the vehicle may be accelerating or
// coasting), where a hand-guessed state would start with a converter or shaft transient.
TEST(AllShifts, EveryStartIsASettledStateInTheOldGear) {
  for (const fs::path& f : YamlFiles(kDir)) {
    SCOPED_TRACE(f.string());
    Scenario sc;
    LoadScenarioFile(f.string(), &sc, Overrides::Parse({"t_end_s=0.3", "powertrain.shift.kind=none"}));
    const SimulateOutcome r = Simulate(sc);
    ASSERT_TRUE(r.ok()) << r.error;
    const std::string off = sc.powertrain.held.at(0);
    EXPECT_EQ(M(r, "min." + off + "_held"), 1.0);
    const auto lambda = [&](double t) {
      return At(r, "input_speed_rpm", t) / At(r, "engine_speed_rpm", t);
    };
    EXPECT_LT(std::abs(lambda(0.3) - lambda(0.0)), 0.01) << lambda(0.0) << " -> " << lambda(0.3);
    for (const char* s : {"vehicle_accel_m_s2", "output_torque_Nm"}) {
      const double a0 = At(r, s, 0.0);
      const double lo = M(r, std::string("min.") + s), hi = M(r, std::string("max.") + s);
      const double floor = std::string(s) == "output_torque_Nm" ? 2.0 : 0.02;
      EXPECT_LT(hi - lo, 0.1 * std::abs(a0) + floor) << s << " " << lo << " .. " << hi;
    }
  }
}

}  // namespace
}  // namespace wedgeshift
