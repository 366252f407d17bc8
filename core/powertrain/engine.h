#pragma once
// Engine (paper Appendix (1), eq A.1): J_e ω̇_e = T_e(ω_e, α_th) − T_p. T_e is a speed ×
// throttle map; the paper's Fig. A.1 is not printed as numbers, so the data set
// (data/engine/gasoline_2p4l.yaml) is a documented, plausible 2.4 L gasoline map.
#include <string>
#include <vector>

#include "core/common/field.h"
#include "core/common/interp.h"

namespace wedgeshift {

struct EngineParams {
  double J_e = 0.137;                       // kg·m², Table 2
  std::vector<double> speed;                // rad/s, column axis of the map, increasing
  std::vector<double> throttle;             // fraction 0..1, row axis of the map, increasing
  std::vector<std::vector<double>> torque;  // N·m, torque[j][i] at (speed[i], throttle[j])

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Quantity{"J_e_kgm2", &J_e, kUnit, 0.001, 10.0,
                      "engine (+ pump) inertia J_e of eq A.1 (Table 2: 0.137)"});
    a->Visit(Series{"speed_rpm", &speed, kRpm, 0.0, 20000.0,
                    "engine-map speed axis, strictly increasing (Fig. A.1)", true, 2});
    a->Visit(Series{"throttle_pct", &throttle, kPercent, 0.0, 100.0,
                    "engine-map throttle axis α_th, strictly increasing (Fig. A.1)", true, 2});
    a->Visit(Grid{"torque_Nm", &torque, kUnit, -500.0, 2000.0,
                  "engine torque T_e(ω_e, α_th): one row per throttle_pct entry, one column "
                  "per speed_rpm entry; negative = engine braking (Fig. A.1, eq A.1)"});
  }
  // The map is a valid table: axes strictly increasing with ≥ 2 points, torque_Nm has one
  // row per throttle_pct and one column per speed_rpm.
  void Validate(const std::string& where) const;
};

// T_e(ω_e, α_th) (rad/s, fraction → N·m) by tensor-product monotone cubic interpolation
// (Pchip2D, core/common/interp.h): through every map point and C¹ inside the map, so CVODE
// does not cut its step at every map line it crosses (bilinear interpolation had a slope jump
// there); monotone in speed and throttle where the map is. Clamped at the map edges
// (constant beyond: below the first speed point the map's first column holds).
// row_slopes: the map rows' pchip knot slopes (EngineMapSlopes(p)), or null; the same value.
template <typename T>
T EngineTorque(const EngineParams& p, const T& omega_e, const T& throttle,
               const std::vector<std::vector<double>>* row_slopes = nullptr) {
  const T torque = Pchip2D(p.speed, p.throttle, p.torque, omega_e, throttle, row_slopes);
  return torque;
}

// The knot slopes of every throttle row of the map along speed (PchipKnotSlopes): computed
// once per run instead of at every evaluation (issue 24).
inline std::vector<std::vector<double>> EngineMapSlopes(const EngineParams& p) {
  std::vector<std::vector<double>> s;
  for (const auto& row : p.torque) s.push_back(PchipKnotSlopes(p.speed, row));
  return s;
}

}  // namespace wedgeshift
