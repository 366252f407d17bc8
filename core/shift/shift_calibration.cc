#include "core/shift/shift_calibration.h"

#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

std::vector<std::string> PhaseOrder(const std::string& kind) {
  if (kind == "upshift") return {"fill", "torque", "inertia", "end"};
  if (kind == "downshift") return {"fill", "inertia", "torque", "end"};
  return {};
}

void ShiftCalibration::Validate(const std::string& where) const {
  if (!active()) return;
  const std::vector<std::string> order = PhaseOrder(kind);
  std::string expected;
  for (const auto& n : order) expected += (expected.empty() ? "" : ", ") + n;
  std::string got;
  for (const auto& p : phases) got += (got.empty() ? "" : ", ") + p.name;
  if (phases.size() != order.size())
    throw InputError(FieldWhere(where, "phases") + ": a " + kind + " has " + std::to_string(order.size()) +
                     " phases (" + expected + "), got " + std::to_string(phases.size()) +
                     (got.empty() ? "" : " (" + got + ")"));
  for (std::size_t i = 0; i < order.size(); ++i)
    if (phases[i].name != order[i])
      throw InputError(FieldWhere(where, "phases[" + std::to_string(i) + "].name") + ": a " + kind +
                       " runs its phases in the order " + expected + "; got " + got);
  if (from_gear == to_gear)
    throw InputError(FieldWhere(where, "to_gear") + ": '" + to_gear + "' is the same gear as from_gear");
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const ShiftPhase& p = phases[i];
    if (p.end_when == "offgoing_torque_zero" && p.name != "torque")
      throw InputError(FieldWhere(where, "phases[" + std::to_string(i) + "].end_when") +
                       ": offgoing_torque_zero is for the torque phase");
    if (p.end_when == "oncoming_slip_below" && p.name != "inertia")
      throw InputError(FieldWhere(where, "phases[" + std::to_string(i) + "].end_when") +
                       ": oncoming_slip_below is for the inertia phase");
  }
}

}  // namespace wedgeshift
