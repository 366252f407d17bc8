// Every shipped study file loads, its variable paths resolve on its scenarios, its outputs
// exist in a base run, and its design has the size its header comment says.
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "studies/design.h"
#include "studies/evaluator.h"
#include "studies/nested/nested_calibration.h"
#include "studies/study_spec.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

TEST(ShippedStudies, EveryStudyFileLoadsAndChecks) {
  const std::map<std::string, long> sizes = {{"alpha_n_shift_only_1_2", 1000}, {"alpha_n_1_2_and_5_6", 81},
                                             {"friction_robustness_1_2", 1024}, {"plates_kt_1_2", 25},
                                             {"morris_screening_1_2", 120}, {"alpha_n_calibrated_1_2", 9},
                                             {"ev_two_speed_c2_force", 25}};
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(WEDGESHIFT_SOURCE_DIR) / "data/studies")) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    const std::string stem = e.path().stem().string();
    SCOPED_TRACE(stem);
    try {
      const StudySpec spec = LoadStudyFile(e.path().string());
      // Runs each base scenario once for the outputs (and checks a calibration problem on it).
      const StudyEvaluator ev(spec, true, spec.calibration.enabled ? CalibrationBinder(MakeNestedCalibration)
                                                                    : CalibrationBinder());
      ASSERT_TRUE(sizes.count(stem)) << "add " << stem << " to this test";
      EXPECT_EQ(BuildDesign(spec).size(), sizes.at(stem));
    } catch (const std::exception& x) {
      ADD_FAILURE() << x.what();
    }
  }
  EXPECT_EQ(n, static_cast<int>(sizes.size()));
}

}  // namespace
}  // namespace wedgeshift
