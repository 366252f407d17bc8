// Derived scenario files (io/scenario_file.h): `base:` + `set:`, and the errors a user can
// meet writing one.
#include "io/scenario_file.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "io/yaml_archive.h"
#include "core/common/error.h"

namespace wedgeshift {
namespace {

const std::string kScenarios = std::string(WEDGESHIFT_SOURCE_DIR) + "/data/scenarios/";

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const std::string& path) {
  Scenario sc;
  try {
    LoadScenarioFile(path, &sc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioFile, DerivedScenarioAppliesItsSetOnTheBase) {
  const std::string p = Write("derived_bench.yaml", "base: " + kScenarios +
                                                        "f_bench_slope_a.yaml\n"
                                                        "set: {name: derived_bench}\n");
  Scenario sc;
  ASSERT_NO_THROW(LoadScenarioFile(p, &sc));
  EXPECT_EQ(sc.name, "derived_bench");
}

// A base chain that leads back to itself recursed until the stack overflowed (a crash, not an
// error message).
TEST(ScenarioFile, TextInMemoryLoadsLikeTheFile) {
  // LoadScenarioString (studies, the fuzz targets): relative names resolve against `path`'s
  // folder, and the result equals the file's, overrides included.
  const Overrides set = Overrides::Parse({"t_end_s=1.25"});
  Scenario from_file, from_text;
  LoadScenarioFile(kScenarios + "b_upshift_1_2_slope_b.yaml", &from_file, set);
  LoadScenarioString("base: a_upshift_1_2_slope_a.yaml\n"
                     "set: {name: b_upshift_1_2_slope_b, powertrain.shift.wrong_slope: true}\n",
                     kScenarios + "in_memory.yaml", &from_text, set);
  EXPECT_EQ(ToYaml(from_text), ToYaml(from_file));
  EXPECT_EQ(from_text.t_end, 1.25);
  Scenario bad;
  try {
    LoadScenarioString("t_end_s: [", kScenarios + "in_memory.yaml", &bad);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in_memory.yaml: line 1: invalid YAML"),
              std::string::npos) << e.what();
  }
}

TEST(ScenarioFile, BaseNamingADirectoryIsAClearError) {
  // Fuzz finding (scenario_fuzz): `base: .` threw std::ios_base::failure, not InputError.
  const std::string p = Write("base_dir.yaml", "base: .\n");
  const std::string msg = LoadError(p);
  EXPECT_NE(msg.find("base_dir.yaml: base: "), std::string::npos) << msg;
  EXPECT_NE(msg.find("is a directory; expected a scenario file"), std::string::npos) << msg;
}

TEST(ScenarioFile, BaseCycleIsAnErrorNamingTheFile) {
  const std::string self = Write("cycle_self.yaml", "base: cycle_self.yaml\n");
  std::string msg = LoadError(self);
  EXPECT_NE(msg.find("cycle_self.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("leads back"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;

  const std::string a = Write("cycle_a.yaml", "base: cycle_b.yaml\nset: {name: a}\n");
  Write("cycle_b.yaml", "base: cycle_a.yaml\n");
  msg = LoadError(a);
  EXPECT_NE(msg.find("cycle_a.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cycle_b.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("leads back"), std::string::npos) << msg;
}

// A non-scalar key escaped as yaml-cpp's "bad conversion", naming neither file nor key.
TEST(ScenarioFile, NonScalarKeysAreInputErrors) {
  const std::string base = kScenarios + "f_bench_slope_a.yaml";
  std::string msg = LoadError(Write("bad_set_key.yaml", "base: " + base +
                                                            "\nset:\n  ? [a, b]\n  : 1\n"));
  EXPECT_NE(msg.find("bad_set_key.yaml: set:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("dotted parameter name"), std::string::npos) << msg;
  msg = LoadError(Write("bad_top_key.yaml", "base: " + base + "\n? [a, b]\n: 1\n"));
  EXPECT_NE(msg.find("bad_top_key.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("allowed keys: base, set"), std::string::npos) << msg;
}

}  // namespace
}  // namespace wedgeshift
