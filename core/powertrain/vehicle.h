#pragma once
// Vehicle (paper Appendix (4), eqs A.29–A.31; MODEL.md §4), on the gearbox-output side:
//   J_v θ̈_v = k_v(θ_out − θ_v) + c_v(ω_out − ω_v) − T_L,
//   T_L = (½ ρ c_air A_v (ω_v R_tr/i_d)² + μ_R m_v g) R_tr/i_d,
//   T_v = k_v(θ_out − θ_v) + c_v(ω_out − ω_v)   (the shift-quality signal, eq A.31).
// Data: Table 2 (data/vehicle/table2.yaml).
#include <cmath>

#include "core/common/field.h"
#include "core/common/parameter_seed.h"

namespace wedgeshift {

struct VehicleParams {
  double J_v = 11.3;     // kg·m², equivalent vehicle inertia at the gearbox output (Table 2)
  double k_v = 15000.0;  // N·m/rad, equivalent shaft stiffness (Table 2)
  double c_v = 150.0;    // N·m·s/rad, equivalent shaft damping (Table 2)
  double m_v = 1705.0;   // kg (Table 2)
  double A_v = 2.0;      // m², frontal area (Table 2)
  double c_air = 0.3;    // drag coefficient (Table 2)
  double rho = 1.2;      // kg/m³ (Table 2)
  double mu_R = 0.015;   // rolling-resistance coefficient (Table 2)
  double R_tr = 0.314;   // m, tyre radius (Table 2)
  double i_d = 3.87;     // final-drive ratio (Table 2)
  double g = 9.81;       // m/s² (Table 2)
  // Not in the paper: output-shaft speed scale of the tanh that takes rolling resistance
  // through zero speed (0.1 rad/s ≈ 8 mm/s ≈ 0.03 km/h), so a vehicle at rest is not pushed
  // backwards. Its effective damping μ_R m_v g (R_tr/i_d)²/ω_ε ≈ 200 N·m·s/rad against
  // J_v = 11.3 kg·m² gives a 0.06 s time constant near rest: not stiff.
  double omega_eps = 0.1;  // rad/s

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Quantity{"J_v_kgm2", &J_v, kUnit, 0.01, 1000.0,
                      "vehicle inertia at the gearbox output J_v (eq A.29, Table 2: 11.3)"});
    a->Visit(Quantity{"k_v_Nm_per_rad", &k_v, kUnit, 10.0, 1.0e7,
                      "equivalent shaft stiffness k_v (eq A.29, Table 2: 15000)"});
    a->Visit(Quantity{"c_v_Nms_per_rad", &c_v, kUnit, 0.0, 1.0e5,
                      "equivalent shaft damping c_v (eq A.29, Table 2: 150)"});
    a->Visit(Quantity{"m_v_kg", &m_v, kUnit, 10.0, 1.0e5,
                      "vehicle mass m_v (eq A.30, Table 2: 1705)"});
    a->Visit(Quantity{"A_v_m2", &A_v, kUnit, 0.0, 20.0,
                      "frontal area A_v (eq A.30, Table 2: 2)"});
    a->Visit(Quantity{"c_air", &c_air, kUnit, 0.0, 2.0,
                      "aerodynamic drag coefficient c_air (eq A.30, Table 2: 0.3)"});
    a->Visit(Quantity{"rho_kg_per_m3", &rho, kUnit, 0.0, 2.0,
                      "air density ρ (eq A.30, Table 2: 1.2)"});
    a->Visit(Quantity{"mu_R", &mu_R, kUnit, 0.0, 0.5,
                      "rolling-resistance coefficient μ_R (eq A.30, Table 2: 0.015)"});
    a->Visit(Quantity{"R_tr_m", &R_tr, kUnit, 0.05, 2.0,
                      "tyre radius R_tr (eq A.30, Table 2: 0.314)"});
    a->Visit(Quantity{"i_d", &i_d, kUnit, 0.5, 20.0,
                      "final-drive ratio i_d (eq A.30, Table 2: 3.87)"});
    a->Visit(Quantity{"g_m_per_s2", &g, kUnit, 1.0, 30.0,
                      "gravitational acceleration g (eq A.30, Table 2: 9.81)"});
    a->Visit(Quantity{"omega_eps_rad_s", &omega_eps, kUnit, 1.0e-4, 10.0,
                      "speed scale of tanh(ω_v/ω_ε) taking rolling resistance through rest "
                      "(not in the paper; default 0.1)",
                      /*required=*/false});
  }
};

// Road load T_L at the gearbox output for output-side vehicle speed ω_v (rad/s), eq A.30 made
// odd: aero ∝ v|v| and rolling resistance μ_R m_v g tanh(ω_v/ω_ε), so T_L opposes the motion
// in both directions and vanishes at rest. For ω_v ≫ ω_ε it is eq A.30 as printed.
template <typename T>
T RoadLoadTorque(const VehicleParams& p, const T& omega_v) {
  using std::abs;
  using std::tanh;
  // Parameters through Par<T> (issue 7): plain doubles except in a sensitivity evaluation.
  // ParScalar, not auto: an AutoDiff quotient of temporaries would dangle (T = SensAD).
  const ParScalar<T> r = Par<T>(p.R_tr) / Par<T>(p.i_d);  // m/rad, output-shaft angle → road distance
  const T v = r * omega_v;
  const T abs_v = abs(v);
  const T aero = (0.5 * Par<T>(p.rho) * Par<T>(p.c_air) * Par<T>(p.A_v)) * v * abs_v;
  const T x = omega_v / Par<T>(p.omega_eps);
  const T rolling = (Par<T>(p.mu_R) * Par<T>(p.m_v) * Par<T>(p.g)) * tanh(x);
  const T T_L = (aero + rolling) * r;
  return T_L;
}

// Output (towing) torque T_v = k_v (θ_out − θ_v) + c_v (ω_out − ω_v), eq A.31, from the shaft
// twist θ_out − θ_v (rad) and its rate (rad/s).
template <typename T>
T ShaftTorque(const VehicleParams& p, const T& twist, const T& omega_out_minus_omega_v) {
  const T T_v = Par<T>(p.k_v) * twist + Par<T>(p.c_v) * omega_out_minus_omega_v;
  return T_v;
}

// Road speed in km/h for output-side speed ω_v (rad/s): v = ω_v R_tr / i_d.
inline double VehicleSpeed_kmh(const VehicleParams& p, double omega_v) {
  return omega_v * p.R_tr / p.i_d * 3.6;
}

}  // namespace wedgeshift
