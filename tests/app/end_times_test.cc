// Issue 20 §5: runs whose end time lies within rounding of a phase end or a profile knot
// (t_end_s = 0.11 against the 1→2 fill ending at 0.01 + 0.1, 0.05 against its knot at
// 0.01 + 0.04) used to fail with "tstop is behind current t". The two reported runs, then a
// sweep of 1000 random end times and phase durations, most of them decimal sums that land on
// a breakpoint within a few ulps, on the short 1→2 shift scenario, plain and (fewer: each is
// a sensitivity run) with gradients: none may fail.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "core/sim/gradient.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

const std::string kShift = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/a_shift_only_1_2.yaml";

Scenario Load(const std::vector<std::string>& sets = {}) {
  Scenario sc;
  LoadScenarioFile(kShift, &sc, Overrides::Parse(sets));
  return sc;
}

// A decimal as a user writes it (the text parsed, not the sum computed): 0.11, not 0.01 + 0.1.
double Decimal(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return std::stod(buf);
}

TEST(EndTimes, TheReportedRunsEndingOnABreakpointComplete) {
  for (const char* t_end : {"0.11", "0.05", "0.09", "0.06", "0.26"}) {
    const SimulateOutcome r = Simulate(Load({std::string("t_end_s=") + t_end}));
    EXPECT_TRUE(r.ok()) << "t_end_s = " << t_end << ": " << r.error;
  }
}

// One random case: the end time is a decimal on the breakpoint grid (command time + sums of
// phase durations and knot times, rounded as text) or anywhere; the phase durations are
// decimals too, so phase ends and knots coincide with the end and with each other.
struct Case {
  double t_end;
  std::vector<double> durations;
};

Case RandomCase(std::mt19937& rng, const Scenario& base) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Case c;
  const ShiftCalibration& shift = base.powertrain.shift;
  for (std::size_t i = 0; i < shift.phases.size(); ++i)
    c.durations.push_back(u(rng) < 0.3 ? shift.phases[i].duration
                                       : Decimal(0.01 + 0.14 * u(rng), 2));
  if (u(rng) < 0.7) {
    // On a breakpoint: command + the first k phase durations + a knot of phase k.
    double t = shift.command_time;
    const std::size_t k = static_cast<std::size_t>(u(rng) * 2.0);  // fill or torque
    for (std::size_t i = 0; i < k; ++i) t += c.durations[i];
    const std::vector<double>& knots = shift.phases[k].oncoming_pressure.time;
    const double knot = knots[static_cast<std::size_t>(u(rng) * knots.size()) % knots.size()];
    t += std::min(knot, c.durations[k]);
    c.t_end = Decimal(t, u(rng) < 0.5 ? 2 : 3);
  } else {
    c.t_end = Decimal(0.011 + 0.25 * u(rng), 3);
  }
  // At or before the command the scenario is refused (InputError, tests/app/bad_inputs_test.cc).
  c.t_end = std::max(c.t_end, Decimal(shift.command_time + 0.001, 3));
  return c;
}

void Apply(const Case& c, Scenario* sc) {
  sc->t_end = c.t_end;
  for (std::size_t i = 0; i < c.durations.size(); ++i)
    sc->powertrain.shift.phases[i].duration = c.durations[i];
}

std::string Describe(const Case& c) {
  char buf[64];
  std::string s;
  std::snprintf(buf, sizeof buf, "t_end_s = %.17g, durations_s =", c.t_end);
  s = buf;
  for (double d : c.durations) {
    std::snprintf(buf, sizeof buf, " %.17g", d);
    s += buf;
  }
  return s;
}

TEST(EndTimes, AThousandRandomEndTimesAndPhaseDurationsAllComplete) {
  const Scenario base = Load();
  std::mt19937 rng(20);
  int failures = 0, completed = 0, window_refused = 0;
  for (int i = 0; i < 1000; ++i) {
    const Case c = RandomCase(rng, base);
    Scenario sc = base;
    Apply(c, &sc);
    const SimulateOutcome r = Simulate(sc);
    // An end before lock + 0.3 s is refused by the metric-window check (issue 20 §6), naming
    // t_end_s: a stated refusal, not an integrator failure on a breakpoint.
    const bool refused = !r.ok() && r.error.find("cuts the shift-metric window") != std::string::npos &&
                         r.error.find("t_end_s") != std::string::npos;
    window_refused += refused;
    if (!r.ok() && !refused && ++failures <= 5) ADD_FAILURE() << Describe(c) << ": " << r.error;
    if (r.ok()) {
      ++completed;
      // It ran to the end: the last row is at t_end.
      ASSERT_FALSE(r.result.trajectory.rows.empty());
      EXPECT_NEAR(r.result.trajectory.rows.back()[0], c.t_end, 1e-9) << Describe(c);
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(completed, 500) << window_refused << " refused by the metric window";
}

TEST(EndTimes, SensitivityRunsEndingOnABreakpointComplete) {
  const Scenario base = Load();
  std::mt19937 rng(7);
  GradientRequest req;
  req.wrt = {"powertrain.shift.phases[0].duration_s"};
  int failures = 0;
  for (int i = 0; i < 60; ++i) {
    const Case c = RandomCase(rng, base);
    Scenario sc = base;
    Apply(c, &sc);
    try {
      ComputeGradient(sc, req);
    } catch (const std::exception& e) {
      if (++failures <= 5) ADD_FAILURE() << Describe(c) << ": " << e.what();
    }
  }
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace wedgeshift
