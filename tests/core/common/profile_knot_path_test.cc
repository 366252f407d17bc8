// Issue 6 / issue 11 §4: every knot of every profile is a parameter (value and time), shift
// phases are addressable by name, and a config changed through ParameterRef is re-checked like
// a loaded file (CheckConfig) before the next run.
#include <algorithm>

#include <gtest/gtest.h>

#include "core/common/config_check.h"
#include "core/common/parameter_path.h"
#include "core/shift/shift_calibration.h"
#include "core/sim/scenario.h"
#include "tests/core/test_support/expect_input_error.h"

namespace wedgeshift {
namespace {

using test_support::ExpectInputError;

ShiftCalibration Calibration() {
  ShiftCalibration c;
  c.name = "c";
  c.kind = "upshift";
  c.from_gear = "1";
  c.to_gear = "2";
  for (const char* n : {"fill", "torque", "inertia", "end"}) {
    ShiftPhase p;
    p.name = n;
    c.phases.push_back(p);
  }
  c.phases[2].oncoming_force = Profile{{0.0, 0.05, 0.6}, {700.0, 1200.0, 1500.0}};
  return c;
}

TEST(ProfileKnotPath, ValueAndTimeOfAKnotByPhaseName) {
  ShiftCalibration c = Calibration();
  ParameterRef v = ResolveParameter(&c, "phases.inertia.oncoming_force.F_n_N[1]");
  ParameterRef t = ResolveParameter(&c, "phases.inertia.oncoming_force.time_s[1]");
  EXPECT_EQ(v.GetInKeyUnits(), 1200.0);
  EXPECT_EQ(v.unit, "N");
  EXPECT_EQ(v.min, -20000.0);
  EXPECT_EQ(t.GetInKeyUnits(), 0.05);
  EXPECT_TRUE(t.knot_time);
  EXPECT_EQ(t.knot_index, 1u);
  v.SetInKeyUnits(900.0);
  t.SetInKeyUnits(0.07);
  EXPECT_EQ(c.phases[2].oncoming_force.value[1], 900.0);
  EXPECT_EQ(c.phases[2].oncoming_force.time[1], 0.07);
  // By index too.
  EXPECT_EQ(ResolveParameter(&c, "phases[2].oncoming_force.F_n_N[2]").GetInKeyUnits(), 1500.0);
  // And the pressure knots in bar (SI inside).
  c.phases[2].oncoming_pressure = Profile{{0.0}, {3e5}};
  EXPECT_EQ(ResolveParameter(&c, "phases.inertia.oncoming_pressure.pressure_bar[0]").GetInKeyUnits(),
            3.0);
}

TEST(ProfileKnotPath, Errors) {
  ShiftCalibration c = Calibration();
  ExpectInputError([&] { ResolveParameter(&c, "phases.inertia.oncoming_force"); },
                   {"oncoming_force", "time profile", "F_n_N[0]", "time_s[0]"});
  ExpectInputError([&] { ResolveParameter(&c, "phases.inertia.oncoming_force.F_n_N[3]"); },
                   {"knot 3 is out of range", "3 knots"});
  ExpectInputError([&] { ResolveParameter(&c, "phases.inertia.oncoming_force.current_A[0]"); },
                   {"time profile"});
  ExpectInputError([&] { ResolveParameter(&c, "phases.coast.duration_s"); },
                   {"unknown parameter"});
}

TEST(ProfileKnotPath, ListedByNameWithEveryKnot) {
  ShiftCalibration c = Calibration();
  const std::vector<std::string> all = ListAllParameters(&c);
  const auto has = [&](const std::string& p) {
    return std::find(all.begin(), all.end(), p) != all.end();
  };
  EXPECT_TRUE(has("phases.inertia.oncoming_force.F_n_N[1]"));
  EXPECT_TRUE(has("phases.inertia.oncoming_force.time_s[2]"));
  EXPECT_TRUE(has("phases.fill.duration_s"));
  EXPECT_FALSE(has("phases[0].duration_s"));  // named elements by name only
  // Every listed path resolves.
  for (const std::string& p : all) EXPECT_NO_THROW(ResolveParameter(&c, p)) << p;
}

TEST(ProfileKnotPath, CountsAreListedWithTheirValues) {
  Scenario sc;
  sc.kind = "bench";
  sc.bench.orientation = -1;
  std::vector<std::pair<std::string, int>> counts;
  const std::vector<std::string> all = ListAllParameters(&sc, &counts);
  EXPECT_NE(std::find(all.begin(), all.end(), "bench.plate_speed.plate_speed_rpm[0]"), all.end());
  EXPECT_NE(std::find(all.begin(), all.end(), "bench.current.current_A[0]"), all.end());
  bool orientation = false;
  for (const auto& [k, v] : counts)
    if (k == "bench.orientation") orientation = v == -1;
  EXPECT_TRUE(orientation);
}

TEST(CheckConfig, KnotTimesMustStayIncreasing) {
  ShiftCalibration c = Calibration();
  EXPECT_NO_THROW(CheckConfig(&c, "--set"));
  ResolveParameter(&c, "phases.inertia.oncoming_force.time_s[1]").SetInKeyUnits(0.7);
  ExpectInputError([&] { CheckConfig(&c, "--set"); },
                   {"--set: phases[2].oncoming_force.time_s[2]", "0.6 goes back from 0.7",
                    "strictly increasing"});
}

TEST(CheckConfig, BrokenTableAxisIsCaughtBeforeTheRun) {
  // issue 11 §4: converter.lambda[1]=0.99 passes the range check, breaks the increasing axis.
  TorqueConverterParams tc;
  tc.lambda = {0.0, 0.5, 0.9};
  tc.K_factor = {15.0, 16.0, 20.0};
  tc.torque_ratio = {2.0, 1.5, 1.0};
  EXPECT_NO_THROW(CheckConfig(&tc, "--set"));
  ResolveParameter(&tc, "lambda[1]").SetInKeyUnits(0.99);
  ExpectInputError([&] { CheckConfig(&tc, "--set"); }, {"--set", "lambda", "increasing"});
}

TEST(CheckConfig, RangeOfAValueWrittenBehindTheRefsBack) {
  ShiftCalibration c = Calibration();
  c.phases[1].duration = 11.0;  // written directly, past the range check of SetInKeyUnits
  ExpectInputError([&] { CheckConfig(&c, "point"); },
                   {"point: phases[1].duration_s", "11 is out of range [0, 10]"});
}

TEST(CheckConfigAlong, ChecksThePathsStructsAndSkipsTheRest) {
  Scenario sc;
  sc.kind = "powertrain";
  sc.name = "s";
  sc.powertrain.shift = Calibration();
  sc.powertrain.converter.lambda = {0.0, 0.99, 0.9};  // broken, but off the focus paths
  sc.powertrain.converter.K_factor = {15.0, 16.0, 20.0};
  sc.powertrain.converter.torque_ratio = {2.0, 1.5, 1.0};
  const std::string knot = "powertrain.shift.phases.inertia.oncoming_force.time_s[1]";
  const std::vector<std::vector<std::string>> shift_only = {SplitParameterPath(knot)};
  EXPECT_NO_THROW(CheckConfigAlong(&sc, "point", shift_only));
  // On the path: the knot order of the phase named in it, by name or by index.
  ResolveParameter(&sc, knot).SetInKeyUnits(0.7);
  ExpectInputError([&] { CheckConfigAlong(&sc, "point", shift_only); },
                   {"point: powertrain.shift.phases[2].oncoming_force.time_s[2]", "increasing"});
  ExpectInputError(
      [&] {
        CheckConfigAlong(&sc, "point",
                         {SplitParameterPath("powertrain.shift.phases[2].duration_s")});
      },
      {"time_s[2]"});
  // Another phase's path does not enter the inertia phase.
  EXPECT_NO_THROW(CheckConfigAlong(&sc, "point",
                                   {SplitParameterPath("powertrain.shift.phases.fill.duration_s")}));
  // The converter's path reaches its Validate().
  ExpectInputError(
      [&] {
        CheckConfigAlong(&sc, "point", {SplitParameterPath("powertrain.converter.lambda[1]")});
      },
      {"point: powertrain.converter", "lambda", "increasing"});
}

}  // namespace
}  // namespace wedgeshift
