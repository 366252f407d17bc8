// The one Model interface and its factory (core/sim/model.h, model_factory.h, issue 19) on
// the shipped scenarios of each kind: the factory builds the kind's model, only bench and
// powertrain carry sensitivities, a powertrain shift and a driveline with a shift section
// have a metric window, the signal row through the interface is the model's own, and an
// unknown kind is refused naming the kinds there are (and a gradient of a kind without
// sensitivities names the kinds that have them).
#include "core/sim/model_factory.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/sim/gradient.h"
#include "core/sim/simulate.h"
#include "io/scenario_file.h"

namespace wedgeshift {
namespace {

const std::string kScenarios = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/";

Scenario Load(const std::string& stem) {
  Scenario sc;
  LoadScenarioFile(kScenarios + stem + ".yaml", &sc);
  return sc;
}

TEST(ModelFactory, KindsAndTheirSensitivities) {
  EXPECT_EQ(ModelKinds(), (std::vector<std::string>{"bench", "powertrain", "driveline"}));
  EXPECT_EQ(ModelKinds(true), (std::vector<std::string>{"bench", "powertrain"}));
}

TEST(ModelFactory, BuildsEachShippedKind) {
  struct Case {
    const char* stem;
    const char* kind;
    bool sensitivities, window;
  };
  for (const Case& c : {Case{"f_bench_slope_a", "bench", true, false},
                        Case{"a_shift_only_1_2", "powertrain", true, true},
                        Case{"gear1_throttle_steps", "powertrain", true, false},
                        Case{"coupled_clutches", "driveline", false, false},
                        Case{"ev_two_speed_upshift_1_2", "driveline", false, true}}) {
    SCOPED_TRACE(c.stem);
    const Scenario sc = Load(c.stem);
    ASSERT_EQ(sc.kind, c.kind);
    const std::unique_ptr<Model> m = MakeModel(sc);
    EXPECT_EQ(m->sensitivity_system() != nullptr, c.sensitivities);
    EXPECT_EQ(m->metric_window().active, c.window);
    if (c.sensitivities) EXPECT_EQ(m->sensitivity_system(), static_cast<OdeSystem*>(&m->ode()));
    const std::vector<std::string> names = m->SignalNames();
    ASSERT_FALSE(names.empty());
    EXPECT_EQ(names[0], "time_s");
    std::vector<double> x = m->InitialState();
    EXPECT_EQ(static_cast<int>(x.size()), m->ode().size());
    // Every overload of the signal row gives the same values, as wide as the names.
    const std::vector<double> row = m->Signals(0.0, x.data());
    std::vector<double> values, xdot;
    m->Signals(0.0, x.data(), &values, &xdot);
    EXPECT_EQ(row.size(), names.size());
    EXPECT_EQ(values, row);
    EXPECT_EQ(m->DefaultGradientMetrics().empty(), !c.sensitivities);
  }
}

TEST(ModelFactory, ShiftWindowSpansCommandToLimitPlusAfterLock) {
  const Scenario sc = Load("a_shift_only_1_2");
  const MetricWindow w = MakeModel(sc)->metric_window();
  EXPECT_DOUBLE_EQ(w.t_begin, sc.powertrain.shift.command_time);
  EXPECT_GT(w.t_cap, w.t_begin + sc.powertrain.shift.time_limit);
  EXPECT_NE(w.what.find("powertrain.shift.time_limit_s"), std::string::npos) << w.what;
  EXPECT_EQ(w.key_to_lower, "time_limit_s");
}

TEST(ModelFactory, UnknownKindNamesTheKindsThereAre) {
  Scenario sc = Load("f_bench_slope_a");
  sc.kind = "bnech";
  try {
    (void)MakeModel(sc);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "kind: 'bnech' is not a model; allowed: bench, powertrain, driveline");
  }
  EXPECT_THROW((void)Simulate(sc), InputError);
}

TEST(ModelFactory, GradientOfAKindWithoutSensitivitiesNamesTheKindsWithThem) {
  const Scenario sc = Load("ev_two_speed_upshift_1_2");
  GradientRequest req;
  req.wrt = {"driveline.clutches.C2.fn.table.fn_N[1]"};
  try {
    (void)ComputeGradient(sc, req);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "gradient: kind 'driveline' has no sensitivities; allowed: bench, powertrain");
  }
}

TEST(ModelFactory, DrivelineShiftWindowAndCommandOutsideTheRun) {
  Scenario sc = Load("ev_two_speed_upshift_1_2");
  const MetricWindow w = MakeModel(sc)->metric_window();
  EXPECT_DOUBLE_EQ(w.t_begin, 0.2);
  EXPECT_DOUBLE_EQ(w.t_cap, 0.2 + 0.4 + 0.3);  // command + time_limit_s + after_lock_s
  EXPECT_EQ(w.key_to_lower, "driveline.shift.time_limit_s");
  sc.t_end = 0.2;
  try {
    (void)Simulate(sc);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "driveline.shift.command_time_s = 0.2 s is not before t_end_s = 0.2 s: the shift "
              "would not be in the run; lower command_time_s or raise t_end_s");
  }
}

TEST(ModelFactory, ShiftCommandOutsideTheRunIsRefusedBeforeIntegrating) {
  Scenario sc = Load("a_shift_only_1_2");
  sc.t_end = sc.powertrain.shift.command_time;
  try {
    (void)Simulate(sc);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not before t_end_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wedgeshift
