// Issue 11 §2 on the shipped scenarios: runs are bounded (steps, memory) and say why they
// stopped; the rows can be kept, streamed to a sink or dropped without changing a metric; the
// inputs that used to stall or poison a run are skipped or refused naming the key.
#include <cmath>
#include <new>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "core/common/error.h"
#include "core/sim/simulate.h"
#include "tests/core/test_support/expect_input_error.h"

namespace wedgeshift {
namespace {

using test_support::ExpectInputError;

const std::string kScenarios = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/";

Scenario Load(const std::string& stem, const std::vector<std::string>& sets = {}) {
  Scenario sc;
  LoadScenarioFile(kScenarios + stem + ".yaml", &sc, Overrides::Parse(sets));
  return sc;
}

double M(const SimulateOutcome& r, const std::string& key) { return r.result.MetricValue(key); }

// Collects what a sink is given.
struct CollectingSink : RowSink {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int begins = 0;
  void Begin(const std::vector<std::string>& c) override {
    columns = c;
    ++begins;
  }
  void Row(const std::vector<double>& r) override { rows.push_back(r); }
};

// Throws `E` at the first row after `t_fail`.
template <class E>
struct FailingSink : RowSink {
  explicit FailingSink(double t) : t_fail(t) {}
  double t_fail;
  int rows = 0;
  void Begin(const std::vector<std::string>&) override {}
  void Row(const std::vector<double>& r) override {
    if (r[0] > t_fail) throw E();
    ++rows;
  }
};
struct DiskFull : InputError {
  DiskFull() : InputError("trajectory.csv: error while writing CSV file (No space left)") {}
};

void ExpectSameMetrics(const SimulateOutcome& a, const SimulateOutcome& b) {
  ASSERT_EQ(a.result.metrics.size(), b.result.metrics.size());
  for (std::size_t i = 0; i < a.result.metrics.size(); ++i) {
    const Metric &ma = a.result.metrics[i], &mb = b.result.metrics[i];
    EXPECT_EQ(ma.key, mb.key);
    if (ma.key == "wall_time_s") continue;
    if (std::isnan(ma.value)) EXPECT_TRUE(std::isnan(mb.value)) << ma.key;
    else EXPECT_EQ(ma.value, mb.value) << ma.key;
  }
}

TEST(BoundedRuns, RowsKeptStreamedOrDroppedGiveTheSameMetrics) {
  const Scenario sc = Load("a_shift_only_1_2");
  const SimulateOutcome kept = Simulate(sc);
  ASSERT_TRUE(kept.ok()) << kept.error;
  ASSERT_EQ(kept.result.trajectory.rows.size(), 1201u);  // t_end_s 1.2 (issue 20 §6)
  EXPECT_EQ(M(kept, "shift.completed"), 1.0);

  CollectingSink sink;
  SimulateOptions streamed;
  streamed.keep_rows = false;
  streamed.sink = &sink;
  const SimulateOutcome s = Simulate(sc, streamed);
  ASSERT_TRUE(s.ok()) << s.error;
  EXPECT_TRUE(s.result.trajectory.rows.empty());
  EXPECT_EQ(s.result.trajectory.columns, kept.result.trajectory.columns);
  EXPECT_EQ(sink.begins, 1);
  EXPECT_EQ(sink.columns, kept.result.trajectory.columns);
  EXPECT_EQ(sink.rows, kept.result.trajectory.rows);
  ExpectSameMetrics(kept, s);

  SimulateOptions none;  // an optimiser: metrics only
  none.keep_rows = false;
  const SimulateOutcome n = Simulate(sc, none);
  ASSERT_TRUE(n.ok()) << n.error;
  EXPECT_TRUE(n.result.trajectory.rows.empty());
  ExpectSameMetrics(kept, n);
}

TEST(BoundedRuns, StepBudgetCoversTheWholeRunAndNamesTheKey) {
  // Issue 11 reproducer: a budget of 1000 steps with 1e-5 s steps used to run 200001 steps.
  const Scenario sc = Load("gear1_throttle_steps", {"powertrain.throttle=20",
                                                    "solver.max_steps=1000",
                                                    "solver.max_step_s=1e-5"});
  const SimulateOutcome r = Simulate(sc);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("solver.max_steps = 1000"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("at t = "), std::string::npos) << r.error;
  EXPECT_EQ(r.error.find("mxstep"), std::string::npos) << r.error;
  EXPECT_EQ(r.result.stats.steps, 1000);
  EXPECT_EQ(M(r, "completed"), 0.0);
  // 1000 steps of at most 1e-5 s: the run got no further than 0.01 s.
  EXPECT_LE(r.result.trajectory.rows.back()[0], 0.01 + 1e-12);
}

TEST(BoundedRuns, AFailedRunReportsItsRealSolverCounters) {
  // (a) needs 1441 steps (issue 24): a budget of 1400 stops it after the launch.
  const SimulateOutcome r = Simulate(Load("a_upshift_1_2_slope_a", {"solver.max_steps=1400"}));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.result.stats.steps, 1400);
  EXPECT_EQ(M(r, "solver.steps"), 1400.0);
  EXPECT_GT(M(r, "solver.rhs_evals"), 1400.0);
  EXPECT_GT(M(r, "solver.jac_evals"), 0.0);
  EXPECT_GT(M(r, "solver.restarts"), 0.0);
  // The partial trajectory and the final values are those of the time reached, not t = 0.
  const double t_reached = r.result.trajectory.rows.back()[0];
  EXPECT_GT(t_reached, 1.0);
  EXPECT_NE(M(r, "final.vehicle_speed_kmh"), r.result.trajectory.rows.front()[5]);
}

TEST(BoundedRuns, MemoryIsCheckedUpFrontNamingTheKeys) {
  // Keeping 1e4 s at 1 MHz would need ~1.5 TB: refused before the run.
  ExpectInputError([] { Simulate(Load("gear1_throttle_steps", {"t_end_s=1e4",
                                                               "sample_rate_Hz=1e6"})); },
                   {"t_end_s = 10000", "sample_rate_Hz = 1e+06", "GiB", "stream"});
  // Streamed, the same run holds no rows, so it would be accepted: a tiny limit shows it.
  SimulateOptions streamed;
  streamed.keep_rows = false;
  streamed.max_stored_bytes = 1;  // no row at all may be kept
  const Scenario fixed = Load("gear1_throttle_steps", {"t_end_s=20"});
  EXPECT_TRUE(Simulate(fixed, streamed).ok());
  SimulateOptions kept;
  kept.max_stored_bytes = 1;
  ExpectInputError([&] { Simulate(fixed, kept); }, {"t_end_s = 20", "sample_rate_Hz = 1000"});
  // A shift keeps the rows of its window: a 100 s limit at 1 MHz is refused, naming the keys.
  ExpectInputError([] { Simulate(Load("a_shift_only_1_2", {"powertrain.shift.time_limit_s=100",
                                                           "sample_rate_Hz=1e6", "t_end_s=200"}),
                                 SimulateOptions{false, nullptr}); },
                   {"powertrain.shift.time_limit_s = 100", "sample_rate_Hz = 1e+06"});
}

TEST(BoundedRuns, OutOfMemoryNeverEscapesAndKeepsThePartialRun) {
  FailingSink<std::bad_alloc> sink(0.3);
  SimulateOptions o;
  o.sink = &sink;
  const SimulateOutcome r = Simulate(Load("a_shift_only_1_2"), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("out of memory at t = 0.3"), std::string::npos) << r.error;
  EXPECT_EQ(r.result.trajectory.rows.size(), 301u);  // 0 .. 0.3 s kept
  EXPECT_GT(r.result.stats.steps, 0);
  EXPECT_EQ(M(r, "completed"), 0.0);
}

TEST(BoundedRuns, ASinkThatFailsStopsTheRunWithItsMessage) {
  FailingSink<DiskFull> sink(0.2);
  SimulateOptions o;
  o.keep_rows = false;
  o.sink = &sink;
  const SimulateOutcome r = Simulate(Load("a_shift_only_1_2"), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("No space left"), std::string::npos) << r.error;
  EXPECT_EQ(sink.rows, 201);
  EXPECT_GT(r.result.stats.steps, 0);
}

TEST(BoundedRuns, AZeroLengthPhaseIsSkippedWithAnEvent) {
  const SimulateOutcome r = Simulate(Load("a_shift_only_1_2",
                                          {"powertrain.shift.phases[0].duration_s=0"}));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(M(r, "shift.completed"), 1.0);  // used to stall in "fill" to the end of the run
  EXPECT_EQ(M(r, "shift.phase.fill.duration_s"), 0.0);
  EXPECT_EQ(M(r, "shift.phase.torque.start_s"), 0.0);
  bool skipped = false;
  for (const ModelEvent& e : r.result.events)
    if (e.actuator == "shift" && e.what == "phase skipped (duration_s = 0): fill") {
      skipped = true;
      EXPECT_NEAR(e.time_s, 0.01, 1e-12);  // at the command
    }
  EXPECT_TRUE(skipped);
  // A phase of 2 ns is not skipped: it starts and ends.
  const SimulateOutcome s = Simulate(Load("a_shift_only_1_2",
                                          {"powertrain.shift.phases[0].duration_s=2e-9"}));
  ASSERT_TRUE(s.ok()) << s.error;
  EXPECT_EQ(M(s, "shift.completed"), 1.0);
  EXPECT_NEAR(M(s, "shift.phase.fill.duration_s"), 2e-9, 1e-12);
}

TEST(BoundedRuns, TheLastPhaseOfZeroLengthEndsTheShift) {
  const SimulateOutcome r = Simulate(Load("a_shift_only_1_2",
                                          {"powertrain.shift.phases[3].duration_s=0"}));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(M(r, "shift.completed"), 1.0);
  EXPECT_EQ(M(r, "shift.phase.end.duration_s"), 0.0);
}

TEST(BoundedRuns, ACommandOutsideTheRunIsAnError) {
  ExpectInputError([] { Simulate(Load("a_shift_only_1_2", {"powertrain.shift.command_time_s=1.5"})); },
                   {"powertrain.shift.command_time_s = 1.5 s", "t_end_s = 1.2 s"});
  ExpectInputError([] { Simulate(Load("a_shift_only_1_2",
                                      {"powertrain.shift.command_time_s=1.2"})); },
                   {"powertrain.shift.command_time_s", "t_end_s"});
  ExpectInputError([] { Simulate(Load("a_shift_only_1_2", {"powertrain.shift.command_time_s=0"})); },
                   {"powertrain.shift.command_time_s = 0 s", "> 0 s"});
}

TEST(BoundedRuns, ProfileTimesMustBeFiniteAndInRange) {
  for (const std::string& times : {"[-.inf, 1]", "[0, .inf]", "[0, .nan]", "[-1e308, 1]",
                                   "[0, 1e308]", "[0, 20000]"}) {
    SCOPED_TRACE(times);
    ExpectInputError([&] { Load("gear1_throttle_steps",
                                {"powertrain.throttle={time_s: " + times +
                                 ", throttle_pct: [10, 20]}"}); },
                     {"powertrain.throttle.time_s[", "out of range [-10000, 10000] s"});
  }
  // The edges of the range are fine.
  EXPECT_NO_THROW(Load("gear1_throttle_steps",
                       {"powertrain.throttle={time_s: [-10000, 10000], throttle_pct: [10, 20]}"}));
}

}  // namespace
}  // namespace wedgeshift
