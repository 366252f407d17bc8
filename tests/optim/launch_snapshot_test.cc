// A run from the snapshot at the shift command (core/sim/simulate.h, RunSnapshot) is the full
// run, bit for bit: every row, event, metric and counter, on the shipped launch-and-shift
// scenarios and on calibrations a problem's variables perturb. Lives in optim_tests because
// core_tests has no YAML loader and the property is checked on the shipped scenarios; a
// missing piece of saved state (a mode, a filter, an accumulator, a counter) fails here.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/parameter_path.h"
#include "core/sim/gradient.h"
#include "core/sim/simulate.h"
#include "io/overrides.h"
#include "io/scenario_file.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = fs::path(WEDGESHIFT_SOURCE_DIR);

Scenario Load(const std::string& file, const std::vector<std::string>& set = {}) {
  Scenario sc;
  LoadScenarioFile((kSource / "data/scenarios" / file).string(), &sc, Overrides::Parse(set));
  return sc;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Everything but the wall time, bitwise.
void ExpectIdentical(const SimulateOutcome& a, const SimulateOutcome& b) {
  EXPECT_EQ(a.error, b.error);
  ASSERT_EQ(a.result.trajectory.columns, b.result.trajectory.columns);
  ASSERT_EQ(a.result.trajectory.rows.size(), b.result.trajectory.rows.size());
  for (std::size_t i = 0; i < a.result.trajectory.rows.size(); ++i) {
    const std::vector<double>& ra = a.result.trajectory.rows[i];
    const std::vector<double>& rb = b.result.trajectory.rows[i];
    ASSERT_EQ(ra.size(), rb.size());
    for (std::size_t c = 0; c < ra.size(); ++c)
      ASSERT_TRUE(SameBits(ra[c], rb[c]))
          << "row " << i << " (t = " << ra[0] << " s), " << a.result.trajectory.columns[c] << ": "
          << ra[c] << " vs " << rb[c];
  }
  ASSERT_EQ(a.result.metrics.size(), b.result.metrics.size());
  for (std::size_t m = 0; m < a.result.metrics.size(); ++m) {
    const Metric& ma = a.result.metrics[m];
    const Metric& mb = b.result.metrics[m];
    ASSERT_EQ(ma.key, mb.key);
    if (ma.key == "wall_time_s") continue;
    EXPECT_TRUE(SameBits(ma.value, mb.value)) << ma.key << ": " << ma.value << " vs " << mb.value;
  }
  ASSERT_EQ(a.result.events.size(), b.result.events.size());
  for (std::size_t e = 0; e < a.result.events.size(); ++e) {
    EXPECT_TRUE(SameBits(a.result.events[e].time_s, b.result.events[e].time_s)) << e;
    EXPECT_EQ(a.result.events[e].actuator, b.result.events[e].actuator) << e;
    EXPECT_EQ(a.result.events[e].what, b.result.events[e].what) << e;
    EXPECT_TRUE(SameBits(a.result.events[e].value, b.result.events[e].value)) << e;
  }
  EXPECT_EQ(a.result.stats.steps, b.result.stats.steps);
  EXPECT_EQ(a.result.stats.rhs_evals, b.result.stats.rhs_evals);
  EXPECT_EQ(a.result.stats.restarts, b.result.stats.restarts);
  EXPECT_EQ(a.result.stats.events, b.result.stats.events);
}

// Saves the base run at the shift command; then every variant (the base itself and
// calibrations that differ from the shift command on) resumed from it equals its full run.
void ExpectResumedRunsAreFullRuns(const std::string& file, const std::vector<std::string>& set,
                                  const std::vector<std::vector<std::string>>& variants) {
  const Scenario base = Load(file, set);
  std::shared_ptr<const RunSnapshot> snap;
  SimulateOptions save;
  save.save_snapshot = &snap;
  const SimulateOutcome saved = Simulate(base, save);
  ASSERT_TRUE(saved.ok()) << saved.error;
  ASSERT_TRUE(snap) << file << ": no snapshot saved";
  EXPECT_TRUE(snap->has_rows());
  EXPECT_GT(snap->time_s(), 1.0);  // after the launch
  // Saving changes nothing of the run.
  ExpectIdentical(saved, Simulate(base));
  for (const std::vector<std::string>& v : variants) {
    std::vector<std::string> all = set;
    all.insert(all.end(), v.begin(), v.end());
    const Scenario sc = Load(file, all);
    SimulateOptions from;
    from.resume = snap.get();
    SCOPED_TRACE(file + " with " + (v.empty() ? std::string("no change") : JoinList(v)));
    ExpectIdentical(Simulate(sc), Simulate(sc, from));
  }
}

TEST(LaunchSnapshot, DynoLaunchResumedIsTheFullRun) {
  ExpectResumedRunsAreFullRuns(
      "g_dyno_1_2_15pct.yaml", {},
      {{},
       {"powertrain.shift.phases.torque.duration_s=0.2",
        "powertrain.shift.phases.torque.oncoming_force.F_n_N[1]=300",
        "powertrain.shift.phases.inertia.oncoming_force.time_s[1]=0.05"},
       {"powertrain.shift.phases.inertia.oncoming_force.F_n_N[0]=140",
        "powertrain.shift.phases.inertia.oncoming_force.F_n_N[2]=500"}});
}

TEST(LaunchSnapshot, LaunchAndShiftAt30PercentResumedIsTheFullRun) {
  ExpectResumedRunsAreFullRuns("a_upshift_1_2_slope_a.yaml", {"powertrain.throttle=30"},
                               {{"powertrain.shift.phases.torque.duration_s=0.08",
                                 "powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]=400"}});
}

TEST(LaunchSnapshot, ActuatorModesSwitchedDuringTheLaunchAreRestored) {
  // A current on the on-coming wedge before the command: it leaves the neutral and takes a
  // slope during the launch, so its mode at the command is not its initial one.
  ExpectResumedRunsAreFullRuns("a_upshift_1_2_slope_a.yaml", {"powertrain.wedge_actuators[0].current=0.5"},
                               {{"powertrain.shift.phases.torque.duration_s=0.08"}});
}

TEST(LaunchSnapshot, AScenarioThatDiffersBeforeTheCommandIsRefused) {
  const Scenario base = Load("g_dyno_1_2_15pct.yaml");
  std::shared_ptr<const RunSnapshot> snap;
  SimulateOptions save;
  save.keep_rows = false;
  save.save_snapshot = &snap;
  ASSERT_TRUE(Simulate(base, save).ok());
  ASSERT_TRUE(snap);
  EXPECT_FALSE(snap->has_rows());
  SimulateOptions from;
  from.resume = snap.get();
  // Rows asked of a snapshot without them.
  EXPECT_THROW(Simulate(base, from), std::invalid_argument);
  from.keep_rows = false;
  EXPECT_NO_THROW(Simulate(base, from));
  // What Simulate can see: the sample grid, the solver, the metric window.
  for (const std::string& set : {"sample_rate_Hz=500", "solver.rtol=1e-7",
                                 "powertrain.shift.time_limit_s=1.2"}) {
    SCOPED_TRACE(set);
    EXPECT_THROW(Simulate(Load("g_dyno_1_2_15pct.yaml", {set}), from), std::invalid_argument);
  }
}

TEST(LaunchSnapshot, NoSnapshotWhereSwitchesNeedNotRestart) {
  // solver.restart_at_kinks = false: a switch may keep CVODE's history, which no snapshot has.
  std::shared_ptr<const RunSnapshot> snap;
  SimulateOptions save;
  save.keep_rows = false;
  save.save_snapshot = &snap;
  ASSERT_TRUE(Simulate(Load("g_dyno_1_2_15pct.yaml", {"solver.restart_at_kinks=false"}), save).ok());
  EXPECT_FALSE(snap);
}

// The sensitivity run (GradientSnapshot): every metric's value and gradient, the events and
// the counters bitwise, from the base's snapshot, for calibrations that differ after it.
void ExpectIdentical(const GradientResult& a, const GradientResult& b) {
  ASSERT_EQ(a.metrics.size(), b.metrics.size());
  for (std::size_t m = 0; m < a.metrics.size(); ++m) {
    const MetricGradient& ma = a.metrics[m];
    const MetricGradient& mb = b.metrics[m];
    SCOPED_TRACE(ma.name);
    EXPECT_EQ(ma.name, mb.name);
    EXPECT_TRUE(SameBits(ma.value, mb.value)) << ma.value << " vs " << mb.value;
    EXPECT_EQ(ma.differentiable, mb.differentiable);
    EXPECT_EQ(ma.note, mb.note);
    ASSERT_EQ(ma.gradient.size(), mb.gradient.size());
    for (std::size_t k = 0; k < ma.gradient.size(); ++k)
      EXPECT_TRUE(SameBits(ma.gradient[k], mb.gradient[k]))
          << k << ": " << ma.gradient[k] << " vs " << mb.gradient[k];
  }
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t e = 0; e < a.events.size(); ++e) {
    EXPECT_TRUE(SameBits(a.events[e].time_s, b.events[e].time_s)) << e;
    EXPECT_EQ(a.events[e].what, b.events[e].what) << e;
  }
  EXPECT_EQ(a.unread, b.unread);
  EXPECT_EQ(a.stats.solver.steps, b.stats.solver.steps);
  EXPECT_EQ(a.stats.solver.rhs_evals, b.stats.solver.rhs_evals);
  EXPECT_EQ(a.stats.solver.restarts, b.stats.solver.restarts);
  EXPECT_EQ(a.stats.sens_rhs_evals, b.stats.sens_rhs_evals);
  EXPECT_EQ(a.stats.jumps, b.stats.jumps);
}

TEST(LaunchSnapshot, DynoSensitivityRunResumedIsTheFullRun) {
  GradientRequest req;
  req.wrt = {"powertrain.shift.phases.torque.duration_s",
             "powertrain.shift.phases.torque.oncoming_force.F_n_N[1]",
             "powertrain.shift.phases.inertia.oncoming_force.F_n_N[0]",
             "powertrain.shift.phases.inertia.oncoming_force.time_s[1]"};
  req.metrics = {"shift.shift_time_s", "shift.jerk_rms_m_s3", "shift.friction_energy.CB26_J",
                 "shift.peak_current_A", "shift.output_torque_dip_Nm", "shift.engine_flare_rpm",
                 "shift.tie_up_torque_Nm", "max.CB26_F_n_N"};
  std::shared_ptr<const GradientSnapshot> snap;
  GradientRequest save = req;
  save.save_snapshot = &snap;
  const Scenario base = Load("g_dyno_1_2_15pct.yaml");
  const GradientResult saved = ComputeGradient(base, save);
  ASSERT_TRUE(snap);
  EXPECT_GT(snap->time_s(), 1.0);
  ExpectIdentical(saved, ComputeGradient(base, req));
  for (const std::vector<std::string>& v :
       std::vector<std::vector<std::string>>{{},
                                             {"powertrain.shift.phases.torque.duration_s=0.2",
                                              "powertrain.shift.phases.torque.oncoming_force.F_n_N[1]=300"},
                                             {"powertrain.shift.phases.inertia.oncoming_force.time_s[1]=0.05"}}) {
    SCOPED_TRACE(v.empty() ? std::string("no change") : JoinList(v));
    const Scenario sc = Load("g_dyno_1_2_15pct.yaml", v);
    GradientRequest from = req;
    from.resume = snap.get();
    ExpectIdentical(ComputeGradient(sc, req), ComputeGradient(sc, from));
  }
  // Another parameter set is refused.
  GradientRequest other = req;
  other.wrt.pop_back();
  other.resume = snap.get();
  EXPECT_THROW(ComputeGradient(base, other), std::invalid_argument);
}

}  // namespace
}  // namespace wedgeshift
