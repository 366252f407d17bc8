#include "core/sim/clutch_actuators.h"

#include "core/sim/hydraulic_actuator.h"
#include "core/sim/wedge_actuator.h"

namespace wedgeshift {

std::vector<NamedActuator> MakeClutchActuators(const PowertrainConfig& c,
                                               const std::string& where) {
  std::vector<NamedActuator> out;
  for (std::size_t i = 0; i < c.wedge_actuators.size(); ++i) {
    const std::string key = "wedge_actuators[" + std::to_string(i) + "]";
    out.push_back({key, std::make_unique<WedgeActuator>(c.wedge_actuators[i], where + "." + key)});
  }
  for (std::size_t i = 0; i < c.hydraulic_actuators.size(); ++i) {
    const std::string key = "hydraulic_actuators[" + std::to_string(i) + "]";
    out.push_back({key, std::make_unique<HydraulicActuator>(c.hydraulic_actuators[i])});
  }
  return out;
}

}  // namespace wedgeshift
