#include "core/actuator/dual_wedge.h"

#include <cmath>

#include "core/common/parameter_path.h"

namespace wedgeshift {

void DualWedgeParams::Validate(const std::string& where) const {
  // The motor must be able to overcome its own Coulomb loss, or the block never moves.
  if (T_c_m >= K_t * I_max)
    throw InputError(where + ": T_c_m_Nm (" + FormatRounded(T_c_m) +
                     ") must be below K_t_Nm_per_A * I_max_A (" +
                     FormatRounded(K_t * I_max) +
                     " N·m): the motor could never overcome its Coulomb loss");
  // Eq 27 divides by J_open: all inertias may be 0 by range, not all together.
  if (!(ReflectedInertia(*this, false) > 0.0))
    throw InputError(where + ": J_wg_kgm2 + n^2 (J_ws_kgm2 + J_m_kgm2) + J_wb_kgm2 + "
                     "m_wb_kg (R_wb_m tan alpha)^2 must be > 0 (eq 27)");
  clutch.Validate(FieldWhere(where, "clutch"));
}

double ReflectedInertia(const DualWedgeParams& p, bool contact) {
  return ReflectedInertiaT<double>(p, contact);
}

DualWedgeMode InitialDualWedgeMode(const DualWedgeParams& p, double theta_wb,
                                   double theta_wb_dot) {
  DualWedgeMode m;
  if (theta_wb > 0.0) m.W = +1;
  else if (theta_wb < 0.0) m.W = -1;
  else m.W = theta_wb_dot >= 0.0 ? +1 : -1;
  const double lever = WedgeLever(p);
  const double S_wb = lever * std::abs(theta_wb);
  const double S_dot = m.W * lever * theta_wb_dot;
  // Exactly at the kiss point while retracting the plate is leaving: open.
  m.contact = S_wb > p.S_wb0 || (S_wb == p.S_wb0 && S_dot >= 0.0);
  m.pushing = true;
  if (m.contact) m.pushing = p.k_wp * (S_wb - p.S_wb0) + p.c_wp * S_dot >= 0.0;
  return m;
}

void DualWedgeRoots(const DualWedgeParams& p, const DualWedgeMode& mode, double theta_wb,
                    double theta_wb_dot, double* g) {
  const double lever = WedgeLever(p);
  const double W = mode.W >= 0 ? 1.0 : -1.0;
  g[kDualWedgeRootSlope] = theta_wb;
  // |θ_wb|, not the mode's W θ_wb: the contact is then found even if the slope root was missed
  // (an integrator deactivates a root that is exactly zero at its initial time, e.g. a start
  // at θ_wb = θ̇_wb = 0); NextDualWedgeMode takes W from sign(θ_wb) at contact.
  g[kDualWedgeRootContact] = lever * std::abs(theta_wb) - p.S_wb0;
  if (mode.contact) {
    g[kDualWedgeRootForce] =
        p.k_wp * (W * lever * theta_wb - p.S_wb0) + p.c_wp * W * lever * theta_wb_dot;
  } else {
    g[kDualWedgeRootForce] = 1.0;
  }
}

double SpringEnergy(const DualWedgeParams& p, double theta_wb) {
  const double S_cp = WedgeLever(p) * std::abs(theta_wb) - p.S_wb0;
  return S_cp > 0.0 ? 0.5 * p.k_wp * S_cp * S_cp : 0.0;
}

double KineticEnergy(const DualWedgeParams& p, const DualWedgeMode& mode, double theta_wb_dot) {
  return 0.5 * ReflectedInertia(p, mode.contact) * theta_wb_dot * theta_wb_dot;
}

}  // namespace wedgeshift
