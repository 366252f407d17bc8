// The study's design variables: unit coordinates mapped to values (studies/design.h).
#include "studies/design.h"

#include <gtest/gtest.h>

#include "core/common/samplers.h"

namespace wedgeshift {
namespace {

TEST(VariableValue, RangesLevelsAndDistributions) {
  StudyVariable lin{"a", {}, "value", "range", 6, 14, "linear"};
  EXPECT_DOUBLE_EQ(VariableValue(lin, 0.5), 10.0);
  StudyVariable lg{"n", {}, "value", "range", 80, 320, "log"};
  EXPECT_NEAR(VariableValue(lg, 0.5), 160.0, 1e-12);
  StudyVariable lv;
  lv.kind = "levels";
  lv.levels = {4, 6, 8};
  EXPECT_EQ(VariableValue(lv, 0.0), 4);
  EXPECT_EQ(VariableValue(lv, 0.5), 6);
  EXPECT_EQ(VariableValue(lv, 1.0), 8);
  StudyVariable nrm;
  nrm.kind = "distribution";
  nrm.distribution = "normal";
  nrm.mean = 1.0;
  nrm.sd = 0.1;
  EXPECT_NEAR(VariableValue(nrm, 0.975), 1.0 + 0.1959963984540054, 1e-12);
  StudyVariable tn = nrm;
  tn.distribution = "truncated_normal";
  tn.min = 0.9;
  tn.max = 1.3;
  EXPECT_NEAR(VariableValue(tn, 0.0), 0.9, 1e-9);
  EXPECT_NEAR(VariableValue(tn, 1.0), 1.3, 1e-9);
  // Median of the truncated normal: Φ((x-μ)/σ) = (Φ(-1) + Φ(3)) / 2.
  const double mid = VariableValue(tn, 0.5);
  EXPECT_NEAR(NormalCdf((mid - 1.0) / 0.1), 0.5 * (NormalCdf(-1) + NormalCdf(3)), 1e-12);
}

}  // namespace
}  // namespace wedgeshift
