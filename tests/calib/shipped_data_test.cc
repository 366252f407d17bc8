// The shipped calib data (data/fits/, data/logs/): every fit problem prepares against its
// logs, every mapping loads, and the logs are exactly what synth-log writes from their specs
// (so the specs document them and the fits' "truth" is the spec's).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "calib/fit_model.h"
#include "calib/fit_problem.h"
#include "calib/log_mapping.h"
#include "calib/synth_log.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
const fs::path kData = fs::path(WEDGESHIFT_SOURCE_DIR) / "data";

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ShippedCalibData, FitProblemsPrepare) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kData / "fits")) {
    if (e.path().extension() != ".yaml") continue;
    const PreparedFit fit = PrepareFit(LoadFitProblem(e.path().string()));
    EXPECT_FALSE(fit.blocks.empty()) << e.path();
    EXPECT_GE(fit.vars.size(), 7u) << e.path();
    ++n;
  }
  EXPECT_GE(n, 2);
}

TEST(ShippedCalibData, LogsAreWhatSynthLogWrites) {
  int n = 0;
  const fs::path out = fs::temp_directory_path() / "wedgeshift_shipped_logs";
  for (const auto& e : fs::directory_iterator(kData / "logs")) {
    const std::string name = e.path().filename().string();
    if (name.size() < 11 || name.substr(name.size() - 11) != "_synth.yaml") continue;
    fs::remove_all(out);
    const SynthLogSummary s = WriteSynthLogs(e.path().string(), out.string());
    for (const std::string& f : s.files) {
      const fs::path shipped = kData / "logs" / fs::path(f).filename();
      ASSERT_TRUE(fs::exists(shipped)) << shipped;
      EXPECT_EQ(Read(f), Read(shipped)) << shipped << " differs from what " << e.path()
                                        << " writes: rerun wedgeshift synth-log";
      if (fs::path(f).extension() == ".yaml") LoadLogMapping(f);
      ++n;
    }
  }
  EXPECT_GE(n, 7);
}

}  // namespace
}  // namespace wedgeshift
