// The `driveline` scenario kind read from YAML (issue 25): the shipped CoupledClutches file
// loads to MSL's parameters (tests/core/driveline/coupled_clutches_test.cc checks the physics
// of that same driveline), round-trips through the writer, runs, and the errors a user can
// meet writing one name the file and the key.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/sim/simulate.h"
#include "io/scenario_file.h"
#include "io/yaml_archive.h"

namespace wedgeshift {
namespace {

const std::string kFile = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/coupled_clutches.yaml";

TEST(DrivelineScenario, CoupledClutchesFileHoldsMslParameters) {
  Scenario sc;
  LoadScenarioFile(kFile, &sc);
  ASSERT_EQ(sc.kind, "driveline");
  EXPECT_EQ(sc.t_end, 1.5);
  const DrivelineConfig& d = sc.driveline;
  ASSERT_EQ(d.members.size(), 4u);
  for (const DrivelineMember& m : d.members) EXPECT_EQ(m.J, 1.0);
  EXPECT_EQ(d.members[0].w0, 10.0);
  ASSERT_EQ(d.clutches.size(), 3u);
  for (const DrivelineClutch& c : d.clutches) {
    EXPECT_EQ(c.friction.law, "table");
    EXPECT_EQ(c.friction.Mu0(), 0.5);
    EXPECT_EQ(c.friction.peak, 1.1);
    EXPECT_EQ(c.cgeo, 1.0);
  }
  EXPECT_EQ(d.clutches[0].fn.kind, "sine");
  EXPECT_NEAR(d.clutches[0].fn(0.0), 20.0, 1e-12);
  EXPECT_NEAR(d.clutches[0].fn(1.25), 0.0, 1e-12);
  EXPECT_EQ(d.clutches[1].fn(0.39), 0.0);
  EXPECT_EQ(d.clutches[1].fn(0.4), 20.0);
  EXPECT_EQ(d.clutches[2].fn(0.9), 20.0);
  ASSERT_EQ(d.torques.size(), 1u);
  EXPECT_NEAR(d.torques[0].torque(0.05), 10.0, 1e-12);  // 10 sin(2π 5 · 0.05)

  // The writer's text reads back to the same scenario.
  Scenario again;
  LoadScenarioString(ToYaml(sc), kFile, &again);
  EXPECT_EQ(ToYaml(again), ToYaml(sc));

  const SimulateOutcome out = Simulate(sc);
  ASSERT_TRUE(out.ok()) << out.error;
  EXPECT_EQ(out.result.events.size(), 9u);
  EXPECT_NEAR(out.result.MetricValue("driveline.energy_balance_residual_J"), 0.0, 1e-5);
}

// The docs' sketch of a two-speed EV gearbox (tests/data/driveline/two_speed_sketch.yaml):
// gears, a planetary set, a shaft and a brake from YAML. 1st: ω_motor = (1 + K) ω_carrier;
// the shift hands over from B1 to C2 (C2 engages slipping, B1 breaks away and goes free,
// C2 locks); 2nd: 1 : 1. The energy balance closes.
TEST(DrivelineScenario, TwoSpeedSketchShiftsFromFirstToSecond) {
  Scenario sc;
  LoadScenarioFile(std::string(WEDGESHIFT_SOURCE_DIR) + "/tests/data/driveline/two_speed_sketch.yaml",
                   &sc);
  const SimulateOutcome out = Simulate(sc);
  ASSERT_TRUE(out.ok()) << out.error;
  const Trajectory& tr = out.result.trajectory;
  auto at = [&](const char* col, double t) {
    for (const auto& r : tr.rows)
      if (std::abs(r[0] - t) < 1e-9) return r[tr.Column(col)];
    return std::nan("");
  };
  EXPECT_NEAR(at("motor_w_rad_s", 0.1), 3.0 * at("carrier_w_rad_s", 0.1), 1e-8);
  EXPECT_NEAR(at("ring_w_rad_s", 0.1), 0.0, 1e-9);
  EXPECT_NEAR(at("motor_w_rad_s", 0.6), at("carrier_w_rad_s", 0.6), 1e-8);
  EXPECT_NEAR(at("ring_w_rad_s", 0.6), at("carrier_w_rad_s", 0.6), 1e-8);
  const std::vector<ModelEvent>& ev = out.result.events;
  ASSERT_EQ(ev.size(), 4u);
  EXPECT_EQ(ev[0].actuator + " " + ev[0].what, "C2 engage forward");
  EXPECT_EQ(ev[1].actuator + " " + ev[1].what.substr(0, 10), "B1 break-away");
  EXPECT_EQ(ev[2].actuator + " " + ev[2].what, "B1 free");
  EXPECT_EQ(ev[3].actuator + " " + ev[3].what, "C2 lock");
  EXPECT_NEAR(ev[2].time_s, 0.3, 1e-9);  // where B1's force ramp reaches 0
  const double work = out.result.MetricValue("driveline.external_work_J");
  EXPECT_NEAR(out.result.MetricValue("driveline.energy_balance_residual_J"), 0.0,
              1e-7 * (std::abs(work) + out.result.MetricValue("driveline.friction_work_J")));
}

std::string LoadError(const std::string& text) {
  Scenario sc;
  try {
    LoadScenarioString(text, "dl.yaml", &sc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kBase =
    "name: t\nkind: driveline\nt_end_s: 1\ndriveline:\n"
    "  members: [{name: A, J_kgm2: 1}, {name: B, J_kgm2: 1}]\n";

TEST(DrivelineScenario, ErrorsNameFileAndKey) {
  // A key of another signal kind, of another friction law.
  std::string e = LoadError(std::string(kBase) +
                            "  clutches: [{name: c, a: A, b: B, fn: {kind: sine, amplitude_N: 1, "
                            "f_Hz: 1, height_N: 3}, friction: {law: coulomb, mu: 0.3}}]\n");
  EXPECT_NE(e.find("dl.yaml: driveline.clutches[0].fn.height_N"), std::string::npos) << e;
  EXPECT_NE(e.find("only with kind: step"), std::string::npos) << e;
  e = LoadError(std::string(kBase) +
                "  clutches: [{name: c, a: A, b: B, fn: {kind: step, height_N: 1}, "
                "friction: {law: coulomb, mu: 0.3, table_mu: [1]}}]\n");
  EXPECT_NE(e.find("friction.table_mu"), std::string::npos) << e;
  EXPECT_NE(e.find("only with law: table"), std::string::npos) << e;
  // An unknown member.
  e = LoadError(std::string(kBase) +
                "  clutches: [{name: c, a: A, b: Z, fn: {kind: step, height_N: 1}, "
                "friction: {law: coulomb, mu: 0.3}}]\n");
  EXPECT_NE(e.find("dl.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("clutches[0].b"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown member 'Z'"), std::string::npos) << e;
  // A friction law that is not one.
  e = LoadError(std::string(kBase) +
                "  clutches: [{name: c, a: A, b: B, fn: {kind: step, height_N: 1}, "
                "friction: {law: viscous}}]\n");
  EXPECT_NE(e.find("law"), std::string::npos) << e;
  EXPECT_NE(e.find("coulomb"), std::string::npos) << e;
  // A table whose columns differ in length.
  e = LoadError(std::string(kBase) +
                "  clutches: [{name: c, a: A, b: B, fn: {kind: step, height_N: 1}, "
                "friction: {law: table, table_w_rad_s: [0, 1], table_mu: [0.5]}}]\n");
  EXPECT_NE(e.find("friction.table_mu"), std::string::npos) << e;
  // The powertrain section under kind: driveline.
  e = LoadError(std::string(kBase) + "powertrain: {}\n");
  EXPECT_NE(e.find("powertrain"), std::string::npos) << e;
}

}  // namespace
}  // namespace wedgeshift
