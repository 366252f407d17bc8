// Exact gradients through whole shipped shifts (issue 7): CVODES forward sensitivities across
// the command, the phase timers and conditions, the lock, the release and every actuator event,
// against central finite differences of plain runs, plus the event-time identities that hold
// exactly. The full step study over every scenario is docs/gradients.md.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "core/common/error.h"
#include "core/sim/gradient.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

const std::string kScenarios = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/";

// A shipped scenario at the tolerances gradients need (docs/gradients.md: rtol <= 1e-9).
Scenario Load(const std::string& stem) {
  Scenario sc;
  LoadScenarioFile(kScenarios + stem + ".yaml", &sc,
                   Overrides::Parse({"solver.rtol=1e-10", "solver.atol=1e-12"}));
  return sc;
}

const std::string kP = "powertrain.";

// Each pair (metric, parameter) against central FD at relative step 1e-4, a step inside the
// plateau of the step study for these pairs. The tolerance is relative to the metric's
// sensitivity norm max_k |p_k ∂m/∂p_k| (parameters of different units compare on a log
// scale), 1e-3: the FD's own noise at this step is ~1e-4 of it.
void ExpectMatchesFd(const Scenario& sc, const std::vector<std::string>& wrt,
                     const std::vector<std::string>& metrics) {
  GradientRequest rq;
  rq.wrt = wrt;
  rq.metrics = metrics;
  const GradientResult g = ComputeGradient(sc, rq);
  ASSERT_EQ(g.metrics.size(), metrics.size());
  const auto fd = FiniteDifferenceGradient(sc, wrt, metrics, 1e-4);
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    const MetricGradient& m = g.metrics[i];
    ASSERT_TRUE(m.differentiable) << m.name << ": " << m.note;
    double norm = 0.0;
    for (std::size_t k = 0; k < wrt.size(); ++k)
      norm = std::max(norm, std::abs(m.gradient[k] * g.parameter_values[k]));
    ASSERT_GT(norm, 0.0) << m.name;
    for (std::size_t k = 0; k < wrt.size(); ++k)
      EXPECT_NEAR(m.gradient[k] * g.parameter_values[k], fd[i][k] * g.parameter_values[k],
                  1e-3 * norm)
          << m.name << " d/d " << wrt[k] << ": exact " << m.gradient[k] << ", FD " << fd[i][k];
  }
}

TEST(ShiftGradient, UpshiftOneTwoMatchesFiniteDifferences) {
  ExpectMatchesFd(Load("a_shift_only_1_2"),
                  {kP + "wedge_actuators[0].hardware.alpha_deg",
                   kP + "wedge_actuators[0].hardware.clutch.mu_k", kP + "engine.J_e_kgm2",
                   kP + "shift.phases.fill.duration_s",
                   kP + "shift.phases.inertia.oncoming_force.F_n_N[1]",
                   kP + "shift.phases.inertia.oncoming_force.time_s[1]"},
                  {"shift.shift_time_s", "shift.jerk_rms_m_s3", "shift.friction_energy.CB26_J",
                   "shift.engine_flare_rpm", "output_torque_Nm@0.35"});
}

// Issue 21 §6: a profile breakpoint's time is a parameter like any other; a planted bug that
// took the knot-time sensitivity for parameter 0 instead of parameter k passed every test (each
// had at most one knot time, or it came first). Here two knot times of two profiles, behind a
// plain parameter, each against its own difference.
TEST(ShiftGradient, TwoKnotTimesEachMatchTheirOwnFiniteDifference) {
  const std::vector<std::string> wrt = {kP + "engine.J_e_kgm2",
                                        kP + "shift.phases.fill.oncoming_force.time_s[1]",
                                        kP + "shift.phases.inertia.oncoming_force.time_s[1]"};
  const std::vector<std::string> metrics = {"shift.shift_time_s", "shift.friction_energy.CB26_J",
                                            "output_torque_Nm@0.35"};
  const Scenario sc = Load("a_shift_only_1_2");
  ExpectMatchesFd(sc, wrt, metrics);
  GradientRequest rq;
  rq.wrt = wrt;
  rq.metrics = metrics;
  const GradientResult g = ComputeGradient(sc, rq);
  for (const MetricGradient& m : g.metrics)
    EXPECT_NE(m.gradient[1], m.gradient[2]) << m.name << ": the two knot times are different parameters";
}

TEST(ShiftGradient, HydraulicUpshiftMatchesFiniteDifferences) {
  // Scenario (c): the pistons' fill and stop events and the pressure profiles.
  ExpectMatchesFd(Load("c_upshift_1_2_hydraulic"),
                  {kP + "hydraulic_actuators[0].hardware.clutch.mu_k", kP + "engine.J_e_kgm2",
                   kP + "shift.phases.inertia.oncoming_pressure.pressure_bar[1]",
                   kP + "shift.phases.fill.duration_s"},
                  {"shift.shift_time_s", "shift.friction_energy.CB26_J"});
}

TEST(ShiftGradient, StickSlipWithoutAShiftMatchesFiniteDifferences) {
  // The tie-up run: CB26 sticks, breaks away, CB1R sticks (no shift, so the lock threshold is a
  // constant, not a calibration parameter: its AutoDiff form once dropped every dτ/dp of a
  // lock here). The lock times and the speeds after them against FD.
  Scenario sc = Load("cb26_wedge_engage_in_1st");
  sc.t_end = 0.25;
  sc.solver.atol = 1e-14;
  ExpectMatchesFd(sc,
                  {kP + "wedge_actuators[0].hardware.clutch.mu_k", kP + "engine.J_e_kgm2",
                   kP + "wedge_actuators[0].hardware.alpha_deg"},
                  {"event.sticks[0].time_s", "event.sticks[1].time_s", "CB26_slip_rpm@0.172",
                   "final.vehicle_speed_kmh"});
}

TEST(ShiftGradient, PhaseStartsMoveWithTheTimerExactly) {
  // The torque phase starts when the fill timer runs out: start = command + fill duration, so
  // d(start - command)/d(fill duration) = 1 and d/d(command time) = 0, exactly.
  const Scenario sc = Load("a_shift_only_1_2");
  GradientRequest rq;
  rq.wrt = {kP + "shift.phases.fill.duration_s", kP + "shift.command_time_s"};
  rq.metrics = {"shift.phase.torque.start_s", "shift.phase.fill.duration_s"};
  const GradientResult g = ComputeGradient(sc, rq);
  ASSERT_TRUE(g.metrics[0].differentiable) << g.metrics[0].note;
  EXPECT_NEAR(g.metrics[0].gradient[0], 1.0, 1e-9);
  EXPECT_NEAR(g.metrics[0].gradient[1], 0.0, 1e-9);
  EXPECT_NEAR(g.metrics[1].gradient[0], 1.0, 1e-9);
}

TEST(ShiftGradient, FlagsAreReportedNotDifferentiable) {
  const Scenario sc = Load("a_shift_only_1_2");
  GradientRequest rq;
  rq.wrt = {kP + "engine.J_e_kgm2"};
  rq.metrics = {"shift.completed", "shift.shift_time_s"};
  const GradientResult g = ComputeGradient(sc, rq);
  EXPECT_FALSE(g.metrics[0].differentiable);
  EXPECT_NE(g.metrics[0].note.find("flag"), std::string::npos) << g.metrics[0].note;
  EXPECT_TRUE(g.metrics[0].gradient.empty());
  EXPECT_TRUE(g.metrics[1].differentiable);
}

// Issue 20 §4: the end phase's force peak, its time and the output torque's dip and overshoot
// are located exactly (monitor roots of Ḟ_n and Ṫ_v, core/sim/powertrain_model.h), so their
// times move with the parameters as event times do (dτ/dp = −(ġ_x s + ġ_p)/g̈): once a time
// read at the nearest sample, flagged not differentiable.
TEST(ShiftGradient, LocatedPeaksAndTheirTimesMatchFiniteDifferences) {
  ExpectMatchesFd(Load("a_shift_only_1_2"),
                  {kP + "engine.J_e_kgm2", kP + "shift.phases.fill.duration_s",
                   kP + "shift.phases.inertia.oncoming_force.F_n_N[1]"},
                  {"shift.end_phase.F_n_peak_N", "shift.end_phase.time_to_peak_s",
                   "shift.output_torque_dip_Nm", "shift.output_torque_overshoot_Nm"});
}

// Issue 20 §4: where the on-coming block sticks in the end phase its force is a plateau that
// starts at the stick (a point of the 1->2 problem's box, the gradient audit's first): the
// plateau's peak, its time (the stick's) and the 90 % crossing before it are differentiable
// and match differences.
TEST(ShiftGradient, PlateauPeaksTheirTimesAndTheCrossingMatchFiniteDifferences) {
  Scenario sc;
  LoadScenarioFile(kScenarios + "a_shift_only_1_2.yaml", &sc,
                   Overrides::Parse({"solver.rtol=1e-10", "solver.atol=1e-12",
                                     kP + "shift.phases.torque.duration_s=0.0836",
                                     kP + "shift.phases.torque.oncoming_force.F_n_N[1]=1062.7",
                                     kP + "shift.phases.inertia.oncoming_force.F_n_N[0]=1316.5",
                                     kP + "shift.phases.inertia.oncoming_force.F_n_N[1]=1084.6",
                                     kP + "shift.phases.inertia.oncoming_force.time_s[1]=0.1537",
                                     kP + "shift.phases.inertia.oncoming_force.F_n_N[2]=1788.9"}));
  ExpectMatchesFd(sc,
                  {kP + "shift.phases.torque.duration_s",
                   kP + "shift.phases.inertia.oncoming_force.F_n_N[0]",
                   kP + "shift.phases.inertia.oncoming_force.F_n_N[2]"},
                  {"shift.end_phase.F_n_peak_N", "shift.end_phase.time_to_peak_s",
                   "shift.end_phase.rise_time_90_s"});
}

TEST(ShiftGradient, InertiasAndMapsMatchFiniteDifferences) {
  // The reduced inertia M(p) = Gᵀ diag(J_m) G + J_t r_inᵀ r_in + J_out r_outᵀ r_out on SensAD
  // when one of them is seeded (RHS, held reaction λ, lock projection), and the converter's
  // K-factor and torque-ratio knots and an engine-map cell through the pchip's Par reads.
  // K_factor[12] is the last knot: the coupling-side closing segment of C(λ) carries it too.
  ExpectMatchesFd(Load("a_shift_only_1_2"),
                  {kP + "converter.J_t_kgm2", kP + "J_out_kgm2",
                   kP + "converter.K_factor_rad_s_per_sqrtNm[5]",
                   kP + "converter.K_factor_rad_s_per_sqrtNm[12]",
                   kP + "converter.torque_ratio[3]", kP + "engine.torque_Nm[7][4]"},
                  {"shift.shift_time_s", "shift.friction_energy.CB26_J", "shift.engine_flare_rpm",
                   "final.engine_speed_rpm"});
}

TEST(ShiftGradient, TrackingCurrentLimitMatchesFiniteDifferences) {
  // Position tracking saturates smoothly towards the limit (scenario (a) peaks at 3.9995 A of
  // I_max = 4 A): the limit is a parameter of the knee, I_max_A of the on-coming actuator by
  // default, the calibration's current_limit_A when that is lower.
  const std::vector<std::string> metrics = {"shift.shift_time_s", "shift.peak_current_A",
                                            "shift.friction_energy.CB26_J"};
  ExpectMatchesFd(Load("a_shift_only_1_2"),
                  {kP + "wedge_actuators[0].hardware.I_max_A", kP + "engine.J_e_kgm2"}, metrics);
  Scenario limited = Load("a_shift_only_1_2");
  limited.powertrain.shift.current_limit = 3.5;
  ExpectMatchesFd(limited, {kP + "shift.current_limit_A", kP + "engine.J_e_kgm2"}, metrics);
}

TEST(ShiftGradient, ParameterTheModelDoesNotDifferentiateIsNamed) {
  // A converter table's knot position (λ_5) enters the pchip as a double, not through Par:
  // the sensitivity model never reads it, so its (zero) gradient is flagged instead of
  // passing as exact.
  const Scenario sc = Load("a_shift_only_1_2");
  GradientRequest rq;
  rq.wrt = {kP + "converter.lambda[5]", kP + "engine.J_e_kgm2"};
  rq.metrics = {"shift.shift_time_s"};
  const GradientResult g = ComputeGradient(sc, rq);
  ASSERT_EQ(g.unread.size(), 1u);
  EXPECT_EQ(g.unread[0], kP + "converter.lambda[5]");
}

TEST(ShiftGradient, UnknownShiftMetricIsAOneLineError) {
  const Scenario sc = Load("a_shift_only_1_2");
  GradientRequest rq;
  rq.wrt = {kP + "engine.J_e_kgm2"};
  rq.metrics = {"shift.shift_tme_s"};
  try {
    ComputeGradient(sc, rq);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("shift.shift_tme_s"), std::string::npos) << w;
    EXPECT_NE(w.find("shift.shift_time_s"), std::string::npos) << w;  // did you mean
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;
  }
}

TEST(ShiftGradient, ValuesEqualThePlainRun) {
  // The sensitivity run integrates the same model: its metric values agree with Simulate's to
  // the integration tolerance.
  const Scenario sc = Load("d_downshift_2_1_slope_a");
  GradientRequest rq;
  rq.wrt = {kP + "engine.J_e_kgm2"};
  rq.metrics = {"shift.shift_time_s", "shift.friction_energy.CB1R_J", "shift.engine_flare_rpm"};
  const GradientResult g = ComputeGradient(sc, rq);
  const SimulateOutcome r = Simulate(sc);
  ASSERT_TRUE(r.ok()) << r.error;
  for (const MetricGradient& m : g.metrics)
    EXPECT_NEAR(m.value, r.result.MetricValue(m.name), 1e-6 * std::max(1.0, std::abs(m.value)))
        << m.name;
}

// Issue 24: with solver.restart_at_kinks false the sensitivity run goes on at a kink of a
// command as the plain run does (one rule for both, cvode_support::SwitchCheck): the same
// events, the same stops without a restart, the plain run's values, and gradients that match
// finite differences of the continuing plain runs (before, only the plain run continued, and
// a fit's Jacobians and residuals came from different step sequences).
TEST(ShiftGradient, ContinuingAtKinksBothRunsTakeTheSameStops) {
  Scenario sc = Load("a_shift_only_1_2");
  sc.solver.restart_at_kinks = false;
  const SimulateOutcome r = Simulate(sc);
  ASSERT_TRUE(r.ok()) << r.error;
  const std::vector<std::string> wrt = {kP + "wedge_actuators[0].hardware.alpha_deg",
                                        kP + "shift.phases.fill.duration_s",
                                        kP + "shift.phases.inertia.oncoming_force.F_n_N[1]"};
  const std::vector<std::string> metrics = {"shift.shift_time_s", "shift.jerk_rms_m_s3",
                                            "shift.friction_energy.CB26_J"};
  GradientRequest rq;
  rq.wrt = wrt;
  rq.metrics = metrics;
  const GradientResult g = ComputeGradient(sc, rq);
  EXPECT_GT(r.result.stats.continued, 0);
  EXPECT_EQ(g.stats.solver.continued, r.result.stats.continued);
  EXPECT_EQ(g.stats.solver.events, r.result.stats.events);
  // One stop loop for both (core/sim/cvode_stop_loop.h): the same restarts too.
  EXPECT_EQ(g.stats.solver.restarts, r.result.stats.restarts);
  for (const MetricGradient& m : g.metrics)
    EXPECT_NEAR(m.value, r.result.MetricValue(m.name), 1e-6 * std::max(1.0, std::abs(m.value)))
        << m.name;
  ExpectMatchesFd(sc, wrt, metrics);
}

}  // namespace
}  // namespace wedgeshift
