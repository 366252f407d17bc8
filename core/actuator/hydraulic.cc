#include "core/actuator/hydraulic.h"

#include "core/common/parameter_path.h"

namespace wedgeshift {

void HydraulicParams::Validate(const std::string& where) const {
  // At full pressure the piston must beat the return spring at the end of the fill, or it
  // can never press the plates.
  const double spring = ReturnSpringForce(*this, s_fill);
  if (!(A_p * p_max > spring))
    throw InputError(where + ": A_p_m2 * p_max_bar (" + FormatRounded(A_p * p_max) +
                     " N) must exceed F_return_N + k_return_N_per_m * s_fill_m (" +
                     FormatRounded(spring) +
                     " N): the piston could never fill the clutch");
  clutch.Validate(FieldWhere(where, "clutch"));
}

HydraulicMode InitialHydraulicMode(const HydraulicParams& p, double pressure, double stroke) {
  HydraulicMode m;
  const double piston = p.A_p * pressure;
  if (stroke > p.s_fill || (stroke == p.s_fill && piston > ReturnSpringForce(p, p.s_fill))) {
    m.phase = HydraulicPhase::kFilled;
  } else if (stroke <= 0.0 && piston <= ReturnSpringForce(p, 0.0)) {
    m.phase = HydraulicPhase::kAtStop;
  } else {
    m.phase = HydraulicPhase::kFilling;
  }
  return m;
}

void HydraulicRoots(const HydraulicParams& p, const HydraulicMode& mode, double pressure,
                    double stroke, double* g) {
  g[kHydraulicRootFillEnd] = 1.0;
  g[kHydraulicRootNetForce] = 1.0;
  g[kHydraulicRootStop] = 1.0;
  switch (mode.phase) {
    case HydraulicPhase::kFilling:
      g[kHydraulicRootFillEnd] = stroke - p.s_fill;
      g[kHydraulicRootStop] = stroke;
      break;
    case HydraulicPhase::kFilled:
      g[kHydraulicRootFillEnd] = stroke - p.s_fill;
      break;
    case HydraulicPhase::kAtStop:
      g[kHydraulicRootNetForce] = p.A_p * pressure - ReturnSpringForce(p, 0.0);
      break;
  }
}

HydraulicMode NextHydraulicMode(const HydraulicParams& p, const HydraulicMode& mode, int index,
                                int direction, double pressure, double* stroke) {
  (void)pressure;
  (void)p;
  HydraulicMode next = mode;
  switch (mode.phase) {
    case HydraulicPhase::kFilling:
      if (index == kHydraulicRootFillEnd && direction > 0) {
        next.phase = HydraulicPhase::kFilled;  // touches the pack: F_n grows from 0
      } else if (index == kHydraulicRootStop && direction < 0) {
        next.phase = HydraulicPhase::kAtStop;
        *stroke = 0.0;
      }
      break;
    case HydraulicPhase::kFilled:
      if (index == kHydraulicRootFillEnd && direction < 0) next.phase = HydraulicPhase::kFilling;
      break;
    case HydraulicPhase::kAtStop:
      if (index == kHydraulicRootNetForce && direction > 0) next.phase = HydraulicPhase::kFilling;
      break;
  }
  return next;
}

}  // namespace wedgeshift
