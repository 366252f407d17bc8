// Every shipped data file loads with the strict loader into its struct, every shipped
// scenario simulates to completion, the 6T40 file gives the ratios of MODEL.md §5, and the
// resolved config (ToYaml) reloads to the same scenario and repeats the run exactly.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "core/shift/shift_calibration.h"
#include "io/yaml_archive.h"
#include "core/actuator/dual_wedge.h"
#include "core/actuator/hydraulic.h"
#include "core/clutch/friction.h"
#include "core/powertrain/engine.h"
#include "core/powertrain/gearbox.h"
#include "core/powertrain/torque_converter.h"
#include "core/powertrain/vehicle.h"
#include "core/sim/scenario.h"
#include "core/sim/simulate.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(WEDGESHIFT_SOURCE_DIR) / "data";

// *.yaml files of a data folder, sorted.
std::vector<fs::path> YamlFiles(const std::string& folder) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kData / folder))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

template <class S>
void ExpectLoads(const fs::path& file) {
  S s;
  try {
    LoadYamlFile(file.string(), &s);
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << ": " << e.what();
  }
}

// Every YAML file under data/ belongs to one of these folders, so none escapes the tests.
TEST(DataFiles, EveryYamlFileIsInAKnownFolder) {
  const std::vector<std::string> known = {"actuators", "clutch",  "converter", "engine",
                                          "gearbox",   "vehicle", "scenarios", "shifts",
                                          "fits",      "logs",  // fits, logs: calib_tests
                                          "studies",  // studies: tests/studies/shipped_studies_test.cc
                                          "optim",    // optim: tests/optim loads them
                                          "design"};  // design: tests/design (ShippedProblemLoads)
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(kData)) {
    if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
    ++n;
    // data/<folder>/x.yaml, or the optimiser's benchmark problems in data/optim/benchmark/
    // (tests/optim/shift_problem_test.cc loads them).
    const fs::path rel = fs::relative(e.path().parent_path(), kData);
    const std::string folder = rel == fs::path("optim/benchmark") ? "optim" : rel.string();
    EXPECT_NE(std::find(known.begin(), known.end(), folder), known.end())
        << e.path() << " is in no folder this test loads";
  }
  EXPECT_GE(n, 13);
}

TEST(DataFiles, ShiftCalibrationsLoad) {
  int n = 0;
  for (const fs::path& f : YamlFiles("shifts")) {
    ExpectLoads<ShiftCalibration>(f);
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(DataFiles, ActuatorsLoad) {
  int wedges = 0, pistons = 0;
  for (const fs::path& f : YamlFiles("actuators")) {
    const std::string stem = f.stem().string();
    if (stem.rfind("dual_wedge", 0) == 0) {
      ExpectLoads<DualWedgeParams>(f);
      ++wedges;
    } else if (stem.rfind("hydraulic", 0) == 0) {
      ExpectLoads<HydraulicParams>(f);
      ++pistons;
    } else {
      ADD_FAILURE() << f << ": actuator files are dual_wedge_*.yaml or hydraulic_*.yaml";
    }
  }
  EXPECT_GE(wedges, 2);
  EXPECT_GE(pistons, 1);
}

TEST(DataFiles, ConsistentActuatorIsTheStructDefault) {
  // dual_wedge_consistent.yaml documents itself as "also the defaults of DualWedgeParams".
  DualWedgeParams p;
  LoadYamlFile((kData / "actuators/dual_wedge_consistent.yaml").string(), &p);
  EXPECT_EQ(ToYaml(p), ToYaml(DualWedgeParams{}));
  HydraulicParams h;
  LoadYamlFile((kData / "actuators/hydraulic_6t40.yaml").string(), &h);
  EXPECT_EQ(ToYaml(h), ToYaml(HydraulicParams{}));
}

TEST(DataFiles, ComponentsLoad) {
  for (const fs::path& f : YamlFiles("engine")) ExpectLoads<EngineParams>(f);
  for (const fs::path& f : YamlFiles("converter")) ExpectLoads<TorqueConverterParams>(f);
  for (const fs::path& f : YamlFiles("vehicle")) ExpectLoads<VehicleParams>(f);
  for (const fs::path& f : YamlFiles("clutch")) ExpectLoads<ClutchParams>(f);
  for (const fs::path& f : YamlFiles("gearbox")) ExpectLoads<GearboxSpec>(f);
  EXPECT_FALSE(YamlFiles("engine").empty());
  EXPECT_FALSE(YamlFiles("converter").empty());
  EXPECT_FALSE(YamlFiles("vehicle").empty());
  EXPECT_FALSE(YamlFiles("clutch").empty());
}

TEST(DataFiles, SixT40GivesTheRatiosOfModelSection5) {
  GearboxSpec g;
  LoadYamlFile((kData / "gearbox/6t40.yaml").string(), &g);
  ASSERT_EQ(g.sets.size(), 3u);
  EXPECT_EQ(g.sets[0].K, 2.2422);
  EXPECT_EQ(g.sets[1].K, 2.1701);
  EXPECT_EQ(g.sets[2].K, 2.9370);
  const std::vector<GearAnalysis> a = AnalyzeAllGears(g);
  const std::vector<std::pair<std::string, double>> expected = {
      {"1", 4.584}, {"2", 2.965}, {"3", 1.912}, {"4", 1.446},
      {"5", 1.000}, {"6", 0.746}, {"R", -2.937}};
  ASSERT_EQ(a.size(), expected.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].gear, expected[i].first);
    EXPECT_NEAR(a[i].ratio, expected[i].second, 1e-3) << "gear " << a[i].gear;
    EXPECT_NEAR(a[i].output_torque_per_input_torque, a[i].ratio, 1e-9) << "gear " << a[i].gear;
  }
  // CB26's slip per input speed: −0.641 in 1st, +1.000 in 5th (MODEL.md §5: opposite slopes).
  const int cb26 = ClutchIndex(g, "CB26");
  EXPECT_NEAR(a[0].slip_per_input_speed[cb26], -0.641, 1e-3);
  EXPECT_NEAR(a[4].slip_per_input_speed[cb26], 1.000, 1e-9);
}

std::vector<fs::path> Scenarios() { return YamlFiles("scenarios"); }

TEST(DataFiles, ScenariosLoadAndSimulateToCompletion) {
  ASSERT_GE(Scenarios().size(), 5u);
  for (const fs::path& f : Scenarios()) {
    SCOPED_TRACE(f.string());
    Scenario sc;
    ASSERT_NO_THROW(LoadScenarioFile(f.string(), &sc));
    // The default run folder is runs/<name>: the name is the file's.
    EXPECT_EQ(sc.name, f.stem().string());
    const SimulateOutcome r = Simulate(sc);
    EXPECT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(r.result.MetricValue("completed"), 1.0);
    ASSERT_FALSE(r.result.trajectory.rows.empty());
    EXPECT_NEAR(r.result.trajectory.rows.back()[0], sc.t_end, 1e-9);
    EXPECT_GE(r.result.trajectory.rows.size(),
              static_cast<std::size_t>(std::floor(sc.t_end * sc.sample_rate + 1e-9)) + 1);
    EXPECT_GT(r.result.stats.steps, 0);
    for (const auto& row : r.result.trajectory.rows)
      for (double v : row) ASSERT_TRUE(std::isfinite(v));
  }
}

std::map<std::string, double> MetricsWithoutWallTime(const SimResult& r) {
  std::map<std::string, double> m;
  for (const Metric& x : r.metrics)
    if (x.key != "wall_time_s") m[x.key] = x.value;
  return m;
}

TEST(DataFiles, ResolvedConfigReloadsAndRepeatsExactly) {
  for (const fs::path& f : Scenarios()) {
    SCOPED_TRACE(f.string());
    Scenario sc;
    LoadScenarioFile(f.string(), &sc);
    const std::string text = ToYaml(sc);
    // Components are inlined, so the text stands alone (any folder).
    Scenario again;
    ASSERT_NO_THROW(LoadYamlString(text, "resolved_config.yaml", &again));
    EXPECT_EQ(ToYaml(again), text);

    const SimulateOutcome a = Simulate(sc);
    const SimulateOutcome b = Simulate(again);
    ASSERT_TRUE(a.ok()) << a.error;
    ASSERT_TRUE(b.ok()) << b.error;
    const auto ma = MetricsWithoutWallTime(a.result), mb = MetricsWithoutWallTime(b.result);
    EXPECT_EQ(ma.size(), mb.size());
    for (const auto& [key, value] : ma) {
      const auto it = mb.find(key);
      ASSERT_NE(it, mb.end()) << key;
      EXPECT_EQ(it->second, value) << key;  // exact repeat, not "close"
    }
    EXPECT_EQ(a.result.trajectory.columns, b.result.trajectory.columns);
    EXPECT_TRUE(a.result.trajectory.rows == b.result.trajectory.rows);
    EXPECT_EQ(a.result.stats.steps, b.result.stats.steps);
    EXPECT_EQ(a.result.stats.rhs_evals, b.result.stats.rhs_evals);
    EXPECT_EQ(a.result.events.size(), b.result.events.size());
  }
}

}  // namespace
}  // namespace wedgeshift
