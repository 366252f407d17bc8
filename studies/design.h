#pragma once
// The points of a study: the sampler's unit coordinates mapped onto each variable's range,
// levels or distribution. The same on every thread and rank (deterministic from the file).
#include <vector>

#include "core/common/samplers.h"
#include "studies/study_spec.h"

namespace wedgeshift {

struct StudyDesign {
  UnitPoints u;                             // [point][variable], in [0, 1]
  std::vector<std::vector<double>> values;  // [point][variable], in the variable's key units
  std::vector<int> morris_changed;          // morris: variable changed by each step
  long size() const { return static_cast<long>(values.size()); }
};

// Unit coordinate -> value: range (linear or log), levels (the cell floor(u L)), uniform,
// normal (quantile of u clamped to [1e-12, 1 - 1e-12]), truncated normal (quantile between
// the CDF values of the bounds).
double VariableValue(const StudyVariable& v, double u);

StudyDesign BuildDesign(const StudySpec& spec);

}  // namespace wedgeshift
