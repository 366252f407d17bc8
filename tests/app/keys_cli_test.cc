// `wedgeshift keys`: the key reference of each file format, as the docs check regenerates it
// (docs/keys/<format>.md): every format of --list prints a table; a scenario's covers the keys
// the strict reader accepts; an unknown or missing format is one line naming the allowed ones.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/app/test_support/cli_text.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

const std::string kCli = WEDGESHIFT_CLI;

class KeysCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = cli_text::ScratchFolder("wedgeshift_keys_cli_test"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  cli_text::CliRun Run(const std::string& args) { return cli_text::RunIn(dir_, kCli, args); }
  fs::path dir_;
};

TEST_F(KeysCli, EveryListedFormatPrintsItsKeyTable) {
  const cli_text::CliRun list = Run("keys --list");
  ASSERT_EQ(list.code, 0) << list.err;
  const std::vector<std::string> formats = cli_text::Lines(list.out);
  for (const char* f : {"scenario", "problem", "batch", "design", "actuator", "shift"})
    EXPECT_NE(std::find(formats.begin(), formats.end(), f), formats.end()) << f;
  for (const std::string& f : formats) {
    const cli_text::CliRun r = Run("keys " + f);
    ASSERT_EQ(r.code, 0) << f << ": " << r.err;
    EXPECT_EQ(r.out.rfind("# Keys of a `" + f + "` file\n", 0), 0u) << r.out;
    EXPECT_NE(r.out.find("| key | type | range | default | required | description |"),
              std::string::npos)
        << f;
  }
}

TEST_F(KeysCli, ScenarioTableNamesNestedKeysWithTheirRangesAndDocs) {
  const cli_text::CliRun r = Run("keys scenario");
  ASSERT_EQ(r.code, 0) << r.err;
  // A component's key under its full path, range in key units, and the Serialize() doc.
  EXPECT_NE(r.out.find("| `bench.actuator.alpha_deg` | number | [0.5, 45] |"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| `powertrain.wedge_actuators[].hardware.alpha_deg` |"),
            std::string::npos);
  EXPECT_NE(r.out.find("| `powertrain.shift.phases[].name` |"), std::string::npos);
  EXPECT_NE(r.out.find("| `sample_rate_Hz` | number | [1, 1000000] | 1000 | no |"),
            std::string::npos);
}

TEST_F(KeysCli, UnknownOrMissingFormatIsOneLineNamingTheAllowedOnes) {
  for (const std::string& args : {std::string("keys scenaro"), std::string("keys")}) {
    const cli_text::CliRun r = Run(args);
    EXPECT_EQ(r.code, 1) << args;
    EXPECT_EQ(cli_text::Lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find("allowed: scenario, problem, batch, design"), std::string::npos) << r.err;
  }
  EXPECT_NE(Run("keys scenaro").err.find("did you mean scenario"), std::string::npos);
}

}  // namespace
}  // namespace wedgeshift
