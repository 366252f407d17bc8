#include "studies/design.h"

#include <algorithm>
#include <cmath>

namespace wedgeshift {

double VariableValue(const StudyVariable& v, double u) {
  if (v.kind == "range") {
    // Written so that u = 0 and u = 1 give the bounds exactly (grids include them).
    if (u >= 1.0) return v.max;
    if (v.scale == "log") return v.min * std::pow(v.max / v.min, u);
    return (1.0 - u) * v.min + u * v.max;
  }
  if (v.kind == "levels") {
    const long L = static_cast<long>(v.levels.size());
    const long i = std::min(L - 1, std::max(0L, static_cast<long>(std::floor(u * L))));
    return v.levels[i];
  }
  if (v.distribution == "uniform") return (1.0 - u) * v.min + u * v.max;
  if (v.distribution == "normal")
    return v.mean + v.sd * NormalQuantile(std::min(1 - 1e-12, std::max(1e-12, u)));
  // Truncated normal: inverse CDF between the bounds' CDF values.
  const double pa = NormalCdf((v.min - v.mean) / v.sd), pb = NormalCdf((v.max - v.mean) / v.sd);
  const double p = std::min(1 - 1e-15, std::max(1e-15, pa + u * (pb - pa)));
  return std::min(v.max, std::max(v.min, v.mean + v.sd * NormalQuantile(p)));
}

StudyDesign BuildDesign(const StudySpec& spec) {
  StudyDesign d;
  const int dims = static_cast<int>(spec.variables.size());
  // The registry's kind (core/common/sampler_registry.h); morris fills morris_changed.
  d.u = SamplePoints(spec.sampler, SamplerGridOf(spec), &d.morris_changed);
  d.values.resize(d.u.size(), std::vector<double>(dims));
  for (std::size_t i = 0; i < d.u.size(); ++i)
    for (int k = 0; k < dims; ++k) d.values[i][k] = VariableValue(spec.variables[k], d.u[i][k]);
  return d;
}

}  // namespace wedgeshift
