#include "core/clutch/friction.h"

#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

void ClutchParams::Validate(const std::string& where) const {
  if (!(mu_k > 0.0))
    throw InputError(FieldWhere(where, "mu_k") + ": must be > 0, got " + FormatNumber(mu_k));
  if (!(mu_s >= mu_k))
    throw InputError(FieldWhere(where, "mu_s") + ": " + FormatNumber(mu_s) +
                     " must be >= mu_k (" + FormatNumber(mu_k) +
                     "): the static (peak) coefficient is the larger one (MODEL.md §3)");
}

}  // namespace wedgeshift
