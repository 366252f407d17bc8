#pragma once
// The actuators of a powertrain config, one per actuated clutch, in the order their states,
// roots and signals take: every dual-wedge slot, then every hydraulic slot. The one place
// that knows the actuator kinds (core/sim/clutch_actuator.h).
#include <memory>
#include <string>
#include <vector>

#include "core/sim/clutch_actuator.h"
#include "core/sim/scenario.h"

namespace wedgeshift {

struct NamedActuator {
  std::string key;  // its config key, e.g. "wedge_actuators[0]" (for errors)
  std::unique_ptr<ClutchActuator> actuator;
};

// Throws InputError naming the slot for an invalid one (where: the config's prefix).
std::vector<NamedActuator> MakeClutchActuators(const PowertrainConfig& config,
                                               const std::string& where);

}  // namespace wedgeshift
