// The powertrain's shift sequencer on a driveline's dual wedges (issue 25):
// data/scenarios/a_shift_only_1_2_driveline.yaml is a_shift_only_1_2.yaml (paper scenario (a)
// from the command on) assembled from the driveline's elements, with the powertrain's 1->2
// calibration file as driveline.shift.calibration. Both run at rtol 1e-10 so that what is
// compared is the models, not the two integrations' error control (their state vectors
// differ, tests/io/driveline_powertrain_test.cc): the sequencer's events (the phase starts,
// by end condition or timer) at the same times, and every shift metric the same.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/driveline/driveline_spec.h"
#include "core/sim/simulate.h"
#include "io/overrides.h"
#include "io/scenario_file.h"
#include "tests/io/test_support/shipped_run.h"

namespace wedgeshift {
namespace {

const std::string kDir = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/";

using test_support::RecordWorstRelative;
using test_support::RunShippedAt;

std::map<std::string, double> ShiftMetrics(const SimResult& r) {
  std::map<std::string, double> m;
  for (const Metric& x : r.metrics)
    if (x.key.rfind("shift.", 0) == 0) m[x.key] = x.value;
  return m;
}

std::vector<std::pair<double, std::string>> ShiftEvents(const SimResult& r) {
  std::vector<std::pair<double, std::string>> e;
  for (const ModelEvent& x : r.events)
    if (x.actuator == "shift") e.push_back({x.time_s, x.what});
  return e;
}

struct Runs {
  SimResult p, d;
};
const Runs& TightRuns() {
  static const Runs r{RunShippedAt("a_shift_only_1_2", 1e-10, 1e-12),
                      RunShippedAt("a_shift_only_1_2_driveline", 1e-10, 1e-12)};
  return r;
}

TEST(DrivelineShiftSequencer, PhaseTimesAndEventsMatchThePowertrains) {
  const Runs& r = TightRuns();
  const auto ep = ShiftEvents(r.p), ed = ShiftEvents(r.d);
  ASSERT_EQ(ep.size(), 5u);  // fill, torque, inertia, end, done
  ASSERT_EQ(ep.size(), ed.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < ep.size(); ++i) {
    EXPECT_EQ(ep[i].second, ed[i].second) << i;
    worst = std::max(worst, std::abs(ep[i].first - ed[i].first));
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", worst);
  RecordProperty("worst_phase_start_s", text);
  EXPECT_LT(worst, 1e-6);
  // The torque and inertia phases end on their conditions (the off-going torque at zero, the
  // on-coming slip below the threshold), not on their maximum durations.
  EXPECT_LT(ed[2].first, 0.01 + 0.10 + 0.15 - 1e-3);
  EXPECT_LT(ed[3].first, ed[2].first + 0.60 - 1e-3);
  // The clutch events: CB26 contacts, engages and locks, CB1R breaks away and is freed, at
  // the powertrain's times (its words differ: "sticks" / "lock", "breaks away" /
  // "break-away backward").
  const auto first = [](const SimResult& s, const std::string& who, const std::string& what) {
    for (const ModelEvent& e : s.events)
      if (e.actuator == who && e.what.rfind(what, 0) == 0) return e.time_s;
    return -1.0;
  };
  EXPECT_NEAR(first(r.d, "CB26", "contact"), first(r.p, "CB26", "contact"), 1e-6);
  EXPECT_NEAR(first(r.d, "CB26", "lock"), first(r.p, "CB26", "sticks"), 1e-6);
  EXPECT_NEAR(first(r.d, "CB1R", "break-away"), first(r.p, "CB1R", "breaks away"), 1e-6);
  EXPECT_NEAR(first(r.d, "CB1R", "force<0"), first(r.p, "CB1R", "force<0"), 1e-6);
}

// Worst relative difference of the shift metrics (every one the powertrain reports), each
// within `tol`; *which names the worst.
double CompareShiftMetrics(const SimResult& p, const SimResult& d, double tol, std::string* which) {
  const auto mp = ShiftMetrics(p), md = ShiftMetrics(d);
  EXPECT_GT(mp.size(), 25u);
  double worst = 0.0;
  for (const auto& [key, vp] : mp) {
    if (!md.count(key)) {
      ADD_FAILURE() << key << " missing on the driveline";
      continue;
    }
    // Relative to the value, with a floor for values near zero (the phases' starts: s; the
    // CB1R friction energy: 0.16 J of a 3.5 kJ shift).
    // And 1 rpm for a speed: the power-off 2->1 has no flare (1.6e-10 rpm on the powertrain,
    // 7.8e-7 on the driveline, whose lock root fires at a slip of 1e-10 max|ω|).
    const double floor = key.find("_J") != std::string::npos     ? 1e-3
                         : key.find("_rpm") != std::string::npos ? 1.0
                                                                 : 1e-9;
    const double rel = std::abs(md.at(key) - vp) / std::max(std::abs(vp), floor);
    if (rel > worst) {
      worst = rel;
      *which = key;
    }
    EXPECT_LT(rel, tol) << key << ": powertrain " << vp << ", driveline " << md.at(key);
  }
  return worst;
}

TEST(DrivelineShiftSequencer, EveryShiftMetricMatchesThePowertrains) {
  const Runs& r = TightRuns();
  std::string which;
  const double worst = CompareShiftMetrics(r.p, r.d, 1e-6, &which);
  RecordWorstRelative(worst, which);
  const auto md = ShiftMetrics(r.d);
  // It is the paper's shift: completed on Slope A, in about 0.42 s.
  EXPECT_EQ(md.at("shift.completed"), 1.0);
  EXPECT_EQ(md.at("shift.oncoming_slope_W"), 1.0);
  EXPECT_NEAR(md.at("shift.shift_time_s"), 0.4215, 1e-3);
}

// The whole of scenario (a), the launch from rest and the shift at 3.09 s, at the files' own
// tolerances (CVODE defaults): the two integrations' error control differs, so the bound is
// looser (5.8e-5 seen, the end phase's time to peak).
TEST(DrivelineShiftSequencer, PaperScenarioAFromRestAtTheShippedTolerances) {
  const SimResult p = RunShippedAt("a_upshift_1_2_slope_a", SolverOptions{}.rtol, SolverOptions{}.atol);
  const SimResult d =
      RunShippedAt("a_upshift_1_2_slope_a_driveline", SolverOptions{}.rtol, SolverOptions{}.atol);
  std::string which;
  const double worst = CompareShiftMetrics(p, d, 1e-3, &which);
  RecordWorstRelative(worst, which);
}

// The paper's power-off 2->1 (scenario (d)), a driveline derived from scenario (a)'s: a
// downshift (its phase order fill, inertia, torque, end; the flare above 1st's speed).
TEST(DrivelineShiftSequencer, DownshiftTwoOneMatchesThePowertrains) {
  const SimResult p = RunShippedAt("d_downshift_2_1_slope_a", 1e-10, 1e-12);
  const SimResult d = RunShippedAt("d_downshift_2_1_slope_a_driveline", 1e-10, 1e-12);
  std::string which;
  const double worst = CompareShiftMetrics(p, d, 1e-6, &which);
  RecordWorstRelative(worst, which);
  EXPECT_EQ(d.MetricValue("shift.completed"), 1.0);
  EXPECT_EQ(d.MetricValue("shift.oncoming_slope_W"), 1.0);
  const auto ep = ShiftEvents(p), ed = ShiftEvents(d);
  ASSERT_EQ(ep.size(), ed.size());
  for (std::size_t i = 0; i < ep.size(); ++i) {
    EXPECT_EQ(ep[i].second, ed[i].second);
    EXPECT_NEAR(ep[i].first, ed[i].first, 1e-6);
  }
}

// The paper's 5->6 (scenario (e)): the rotating clutch C35R off-going, CB26 on Slope B. Its
// C35R breaks away near its capacity, where the slip grows from the rounding as t²: the lock
// root's offset (DrivelineModel::Roots) keeps that noise from being thousands of roots.
TEST(DrivelineShiftSequencer, UpshiftFiveSixMatchesThePowertrains) {
  const SimResult p = RunShippedAt("e_upshift_5_6_slope_b", 1e-10, 1e-12);
  const SimResult d = RunShippedAt("e_upshift_5_6_slope_b_driveline", 1e-10, 1e-12);
  std::string which;
  const double worst = CompareShiftMetrics(p, d, 1e-6, &which);
  RecordWorstRelative(worst, which);
  EXPECT_EQ(d.MetricValue("shift.completed"), 1.0);
  EXPECT_EQ(d.MetricValue("shift.oncoming_slope_W"), -1.0);  // Slope B, as the paper's 5->6
  // At the file's own tolerances too (it spent its whole step budget there before).
  const SimResult s = RunShippedAt("e_upshift_5_6_slope_b_driveline", SolverOptions{}.rtol,
                            SolverOptions{}.atol);
  EXPECT_EQ(s.MetricValue("shift.completed"), 1.0);
  EXPECT_LT(s.stats.steps, 5000);
}

TEST(DrivelineShiftSequencer, EnergyBalanceClosesOnItsSources) {
  const Runs& r = TightRuns();
  const double work = std::abs(r.d.MetricValue("engine.engine.work_J")) +
                      std::abs(r.d.MetricValue("vehicle.vehicle.road_load_work_J"));
  EXPECT_NEAR(r.d.MetricValue("driveline.energy_balance_residual_J"), 0.0, 1e-5 * work);
  // The shift's heat is the clutches' friction work (on-coming CB26 takes nearly all of it).
  EXPECT_GT(r.d.MetricValue("clutch.CB26.friction_work_J"), 1000.0);
}

// Bad keys: one line naming the key and what is allowed.
std::string LoadError(const Overrides& o) {
  Scenario sc;
  try {
    LoadScenarioFile(kDir + "a_shift_only_1_2_driveline.yaml", &sc, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

Overrides Set(const std::string& key, const std::string& value) {
  Overrides o;
  o.items.push_back(Override{key, value, "test", ""});
  return o;
}

TEST(DrivelineShiftSequencer, BadCalibrationKeysAreNamed) {
  std::string e = LoadError(Set("driveline.shift.calibration.command_time_s", "0.02"));
  EXPECT_NE(e.find("driveline.shift.calibration.command_time_s = 0.02 differs from "),
            std::string::npos) << e;
  EXPECT_NE(e.find("driveline.shift.command_time_s = 0.01: the sequencer's shift is the one "
                   "the metrics measure"), std::string::npos) << e;
  e = LoadError(Set("driveline.shift.time_limit_s", "1.0"));
  EXPECT_NE(e.find("driveline.shift.calibration.time_limit_s = 1.5 differs"), std::string::npos)
      << e;
  e = LoadError(Set("driveline.shift.kind", "downshift"));
  EXPECT_NE(e.find("driveline.shift.calibration.kind = upshift differs"), std::string::npos) << e;
  e = LoadError(Set("driveline.shift.oncoming", "C1234"));
  EXPECT_NE(e.find("driveline.shift.oncoming: clutch 'C1234' is locked"), std::string::npos) << e;
  e = LoadError(Set("driveline.shift.calibration.phases[1].end_when", "never"));
  EXPECT_NE(e.find("end_when"), std::string::npos) << e;
  e = LoadError(Set("driveline.shift.calibration.phases[0].name", "torque"));
  EXPECT_NE(e.find("driveline.shift.calibration"), std::string::npos) << e;
}

TEST(DrivelineShiftSequencer, TheSequencedClutchesNeedActuators) {
  Scenario sc;
  LoadScenarioFile(kDir + "a_shift_only_1_2_driveline.yaml", &sc);
  const DrivelineShift& sh = sc.driveline.shift;
  const auto message = [&](const DrivelineShift& s, const std::string& without) {
    try {
      s.ValidateCalibration("driveline.shift",
                            [&](const std::string& c) { return c != without; });
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(sh, ""), "");
  std::string e = message(sh, "CB26");
  EXPECT_NE(e.find("driveline.shift.oncoming: clutch 'CB26' has no actuator"), std::string::npos)
      << e;
  e = message(sh, "CB1R");
  EXPECT_NE(e.find("driveline.shift.offgoing: clutch 'CB1R' has no actuator"), std::string::npos)
      << e;
  DrivelineShift no_off = sh;
  no_off.offgoing.clear();
  e = message(no_off, "");
  EXPECT_NE(e.find("driveline.shift.offgoing: missing"), std::string::npos) << e;
}

}  // namespace
}  // namespace wedgeshift
