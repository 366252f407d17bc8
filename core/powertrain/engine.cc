#include "core/powertrain/engine.h"

#include "core/common/parameter_path.h"

namespace wedgeshift {

void EngineParams::Validate(const std::string& where) const {
  // Axes first, each by its own key; then the shape of the grid.
  ValidateTable1D(speed, speed, FieldWhere(where, "speed_rpm"));
  ValidateTable1D(throttle, throttle, FieldWhere(where, "throttle_pct"));
  ValidateTable2D(speed, throttle, torque,
                  FieldWhere(where, "torque_Nm") + " (one row per throttle_pct, one column per speed_rpm)");
}

}  // namespace wedgeshift
