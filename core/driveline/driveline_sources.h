#pragma once
// Sources and loads of a driveline (issue 25) that call the powertrain's own models, never a
// second copy of them:
//   engine:    τ = T_e(ω, α_th(t)) on its member, the map of eq A.1 (core/powertrain/engine.h);
//   converter: −T_p on the pump member, +T_t on the turbine member, eqs A.2–A.4 on all four
//              quadrants (core/powertrain/torque_converter.h);
//   vehicle:   the compliant output shaft T_v = k_v (φ_out − φ_v) + c_v (ω_out − ω_v) of eq A.31
//              between the gearbox-output member and the vehicle member, and the road load
//              −T_L(ω_v) of eq A.30 on the vehicle member (core/powertrain/vehicle.h).
// Each component's data file carries an inertia (J_e, J_t, J_v): it is added to the member the
// component names (engine: its member; converter: the turbine; vehicle: the vehicle member),
// so the data is used as it is for the `powertrain` kind and the member's own J_kgm2 is only
// what comes on top (0 for a member that is nothing but the component).
#include <string>

#include "core/common/field.h"
#include "core/common/profile.h"
#include "core/powertrain/engine.h"
#include "core/powertrain/torque_converter.h"
#include "core/powertrain/vehicle.h"

namespace wedgeshift {

struct DrivelineEngine {
  std::string name, member;
  EngineParams data;
  Profile throttle = Profile::Constant(0.0);  // fraction 0..1

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "engine name"});
    a->Visit(Text{"member", &member, "member the crankshaft is (J_e_kgm2 is added to it)"});
    a->Visit(Nested<EngineParams>{"data", &data, "engine map (A.1), e.g. ../engine/x.yaml"});
    a->Visit(ProfileField{"throttle", &throttle, "throttle_pct", kPercent, 0.0, 100.0,
                          "throttle opening α_th(t)"});
  }
};

struct DrivelineConverter {
  std::string name, pump, turbine;
  TorqueConverterParams data;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "converter name"});
    a->Visit(Text{"pump", &pump, "member driving the pump (ω_p; it carries −T_p)"});
    a->Visit(Text{"turbine", &turbine,
                  "member on the turbine (ω_t; it carries +T_t, J_t_kgm2 is added to it)"});
    a->Visit(Nested<TorqueConverterParams>{"data", &data,
                                           "converter tables (A.2-A.4), e.g. ../converter/x.yaml"});
  }
};

struct DrivelineVehicle {
  std::string name, output, member;
  VehicleParams data;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "vehicle name (also the name of its output shaft)"});
    a->Visit(Text{"output", &output, "gearbox-output member (θ_out of eq A.29)"});
    a->Visit(Text{"member", &member,
                  "vehicle member (θ_v; J_v_kgm2 is added to it, the road load acts on it)"});
    a->Visit(Nested<VehicleParams>{"data", &data,
                                   "vehicle and shaft (A.29-A.31), e.g. ../vehicle/x.yaml"});
  }
};

}  // namespace wedgeshift
