// A dual-wedge actuator as a driveline clutch's normal force (driveline.wedge_actuators, the
// powertrain's slot, core/sim/wedge_actuator.h) against the same actuator on the bench model
// (paper §6.1, data/scenarios/f_bench_slope_a.yaml): tests/data/driveline/wedge_bench.yaml puts
// the bench's friction plate on a member of 1e4 kg·m² at its 100 rpm, braked by the clutch the
// wedge presses, on the same current step. The plate slows by 0.24 % over the run (the
// bench's dyno holds it), which μ at 100 rpm does not see (the slip law is flat there): the
// actuator's events, F_n, clutch torque and electrical energy agree with the bench's. Then a
// free disc braked to rest by the wedge (wedge_stop.yaml): the lock, the held block, the heat
// equal to the disc's kinetic energy.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/sim/simulate.h"
#include "io/scenario_file.h"

namespace wedgeshift {
namespace {

const std::string kSource = std::string(WEDGESHIFT_SOURCE_DIR);

SimResult RunFile(const std::string& file) {
  Scenario sc;
  LoadScenarioFile(kSource + file, &sc);
  const SimulateOutcome out = Simulate(sc);
  EXPECT_TRUE(out.ok()) << out.error;
  return out.result;
}

TEST(DrivelineWedge, DualWedgeClutchMatchesTheBenchModel) {
  const SimResult d = RunFile("/tests/data/driveline/wedge_bench.yaml");
  const SimResult b = RunFile("/data/scenarios/f_bench_slope_a.yaml");
  // The actuator's own events (contact, force<0, open, the slope switches), in order.
  std::vector<ModelEvent> de;
  for (const ModelEvent& e : d.events)
    if (e.what.rfind("engage", 0) != 0 && e.what != "free") de.push_back(e);
  ASSERT_EQ(de.size(), b.events.size());
  ASSERT_EQ(b.events.size(), 24u);
  for (std::size_t i = 0; i < de.size(); ++i) {
    EXPECT_EQ(de[i].what, b.events[i].what) << i;
    EXPECT_NEAR(de[i].time_s, b.events[i].time_s, 1e-6) << i;
  }
  // Engaged at every contact, free at every lift-off.
  int engaged = 0;
  for (const ModelEvent& e : d.events) engaged += e.what == "engage forward";
  EXPECT_EQ(engaged, 8);
  // F_n and the clutch torque at every sample, relative to their peaks.
  const Trajectory& td = d.trajectory;
  const Trajectory& tb = b.trajectory;
  ASSERT_EQ(td.rows.size(), tb.rows.size());
  const int fd = td.Column("C_fn_N"), Td = td.Column("C_torque_Nm");
  const int fb = tb.Column("F_n_N"), Tb = tb.Column("clutch_torque_Nm");
  double F_peak = 0.0, T_peak = 0.0, F_err = 0.0, T_err = 0.0;
  for (std::size_t i = 0; i < tb.rows.size(); ++i) {
    F_peak = std::max(F_peak, std::abs(tb.rows[i][fb]));
    T_peak = std::max(T_peak, std::abs(tb.rows[i][Tb]));
    F_err = std::max(F_err, std::abs(td.rows[i][fd] - tb.rows[i][fb]));
    T_err = std::max(T_err, std::abs(std::abs(td.rows[i][Td]) - std::abs(tb.rows[i][Tb])));
  }
  EXPECT_GT(F_peak, 4000.0);
  EXPECT_LT(F_err, 2e-5 * F_peak) << F_err;
  EXPECT_LT(T_err, 2e-5 * T_peak) << T_err;
  EXPECT_NEAR(d.MetricValue("clutch.C.electrical_energy_J"),
              b.MetricValue("actuator.electrical_energy_J"),
              1e-6 * b.MetricValue("actuator.electrical_energy_J"));
  // The plate's heat: the bench's at the dyno's speed, the driveline's at its slowing plate.
  EXPECT_NEAR(d.MetricValue("clutch.C.friction_work_J"), b.MetricValue("clutch.friction_work_J"),
              2e-3 * b.MetricValue("clutch.friction_work_J"));
  EXPECT_NEAR(d.MetricValue("driveline.energy_balance_residual_J"), 0.0,
              1e-6 * d.MetricValue("clutch.C.friction_work_J"));
}

TEST(DrivelineWedge, DualWedgeBrakesAFreeDiscToRestAndHoldsIt) {
  const SimResult d = RunFile("/tests/data/driveline/wedge_stop.yaml");
  std::vector<std::string> what;
  for (const ModelEvent& e : d.events) what.push_back(e.what);
  const std::vector<std::string> expected = {
      "contact", "engage forward", "lock", "block reverses on the held plate",
      "block sticks to the held plate", "block slides on the held plate", "force<0", "free",
      "open"};
  EXPECT_EQ(what, expected);
  // At rest from the lock on, until the force is gone.
  const Trajectory& t = d.trajectory;
  const int w = t.Column("plate_w_rad_s");
  const double t_lock = d.events[2].time_s, t_free = d.events[7].time_s;
  for (const auto& row : t.rows)
    if (row[0] > t_lock + 1e-3 && row[0] < t_free) EXPECT_EQ(row[w], 0.0) << row[0];
  // All of the disc's kinetic energy ½ J ω0² went into the clutch.
  const double ke0 = 0.5 * 0.5 * 10.471975511965978 * 10.471975511965978;
  EXPECT_NEAR(d.MetricValue("clutch.C.friction_work_J"), ke0, 1e-6 * ke0);
  EXPECT_NEAR(d.MetricValue("driveline.energy_balance_residual_J"), 0.0, 1e-6 * ke0);
}

TEST(DrivelineWedge, SlotErrorsNameTheKey) {
  Scenario sc;
  LoadScenarioFile(kSource + "/tests/data/driveline/wedge_bench.yaml", &sc);
  Scenario bad = sc;
  bad.driveline.wedge_actuators[0].clutch = "X";
  try {
    (void)Simulate(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "driveline.wedge_actuators[0].clutch: unknown clutch 'X'; allowed: a clutch name");
  }
  bad = sc;
  bad.driveline.hydraulic_actuators.push_back({});
  bad.driveline.hydraulic_actuators[0].clutch = "C";
  try {
    (void)Simulate(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "driveline.wedge_actuators[0].clutch: clutch 'C' has a second actuator; allowed: "
              "one actuator per clutch");
  }
  bad = sc;
  bad.driveline.wedge_actuators[0].orientation = 0;
  try {
    (void)Simulate(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("driveline.wedge_actuators[0].orientation: 0 is not "
                                         "allowed"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wedgeshift
