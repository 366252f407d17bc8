#include "core/powertrain/torque_converter.h"

#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

void TorqueConverterParams::Validate(const std::string& where) const {
  ValidateTable1D(lambda, K_factor, FieldWhere(where, "K_factor_rad_s_per_sqrtNm") + " over lambda");
  ValidateTable1D(lambda, torque_ratio, FieldWhere(where, "torque_ratio") + " over lambda");
  if (lambda.front() < 0.0)
    throw InputError(FieldWhere(where, "lambda[0]") + ": must be >= 0, got " +
                     FormatNumber(lambda.front()));
  if (!(lambda.back() < 1.0))
    throw InputError(FieldWhere(where, "lambda[" + std::to_string(lambda.size() - 1) + "]") +
                     ": the last lambda must be below 1 (got " + FormatNumber(lambda.back()) +
                     "): K is infinite at λ = 1, where the model closes C(1) = 0 itself");
  for (std::size_t i = 0; i < K_factor.size(); ++i)
    if (!(K_factor[i] > 0.0))
      throw InputError(FieldWhere(where, "K_factor_rad_s_per_sqrtNm[" + std::to_string(i) + "]") +
                       ": must be > 0, got " + FormatNumber(K_factor[i]));
  for (std::size_t i = 0; i < torque_ratio.size(); ++i)
    if (!(torque_ratio[i] > 0.0))
      throw InputError(FieldWhere(where, "torque_ratio[" + std::to_string(i) + "]") +
                       ": must be > 0, got " + FormatNumber(torque_ratio[i]));
}

}  // namespace wedgeshift
