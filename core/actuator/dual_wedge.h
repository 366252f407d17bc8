#pragma once
// Electromechanical dual-wedge clutch actuator (paper §3, eqs 6–27; MODEL.md §2).
//
// One generalized coordinate, the wedge block rotation θ_wb (θ_m = n θ_wb, θ_wg = θ_wb, eqs
// 15–17). The dual wedge is symmetric about θ_wb = 0: θ_wb > 0 works Slope A (W = +1),
// θ_wb < 0 works Slope B (W = −1), and both push the block forward (eq 9 with |θ_wb|):
//
//     S_wb = W R_wb tan α θ_wb,   S_cp = S_wb − S_wb0 in contact             (eqs 9, 19)
//     F_n  = k_wp S_cp + c_wp Ṡ_cp        (spring pack, eq 18 without the m_cp S̈ term,
//                                           which is carried by J instead)
//     J θ̈_wb = n K_t I_m + T_fw − W R_wb tan α F_n + T_loss               (eqs 10, 24, 26)
//     J = J_wg + n²(J_ws + J_m) + J_wb + (m_wb + [contact] m_cp)(R_wb tan α)²   (eqs 25, 27)
//     T_fw = μ(ω_plate − θ̇_wb) R_cp F_n   (one interface, eq 23; not N, MODEL.md §2)
//   while the clutch is stuck (held), the block's interface with its stuck plate is a
//   friction contact with a stick state of its own (MODEL.md §3 revised):
//     block stuck:   θ̇_wb = 0 held as a constraint, T_fw = W R_wb tan α F_n − n K_t I_m
//                    (eq 24 with θ̈_wb = 0), valid while |T_fw| ≤ μ_s R_cp F_n;
//     block sliding: T_fw = μ(ω_w) R_cp F_n at ω_w = −θ̇_wb with the stick_slip law in the
//                    slide's direction b (b θ̇_wb ≥ 0), which opposes the motion: the
//                    interface dissipates, T_fw ω_w ≥ 0 at every instant.
//
// The model is piecewise smooth. The three non-smooth points are not stepped through: a
// DualWedgeMode fixes W, contact and the force branch, DualWedgeRoots() gives functions that
// cross zero at each switch, and NextDualWedgeMode() says what happens after a crossing
// (CONVENTIONS.md). Within one mode DualWedgeDynamics() is smooth in (θ_wb, θ̇_wb, I_cmd,
// ω_plate) except for the current clamp at ±I_max, whose corners depend on the input only.
//
// Modes:
//   open      (contact = false): the block moves alone, J = J_open, F_n = 0.
//   pushing   (contact, pushing): the plate rides on the block, F_n = k S_cp + c Ṡ_cp, used
//             unclipped inside the mode so the equations stay smooth; the force root marks
//             where it would go negative.
//   released  (contact, !pushing): k S_cp + c Ṡ_cp < 0, the block retracts faster than the
//             spring pack can return the plate. F_n is clipped to 0 and the plate is kept on
//             the block (its mass stays in J). Why: letting the plate separate needs two more
//             states (S_cp, Ṡ_cp) that the paper's one-coordinate model does not have, and the
//             branch only exists where c |Ṡ_cp| > k S_cp, i.e. within |Ṡ_cp| c/k of the kiss
//             point (c/k = 77 µs with Table 1: at 0.1 m/s that is the last 8 µm of S_cp), so
//             the plate's free motion it ignores is negligible; keeping the plate attached
//             also avoids an artificial velocity jump when it leaves. The plate leaves the
//             block at S_cp = 0 (it lands on its stop; the block keeps its rate).
//
// Optional losses (off by default, which reproduces the paper), MODEL.md §2 "not in the
// paper": worm-gear efficiency η and a Coulomb torque T_c_m at the motor, both smoothed with
// tanh(θ̇_wb / omega_loss) so they create no event:
//     T_loss = −[(1 − η) |n K_t I_m|_ε + n T_c_m] tanh(θ̇_wb / omega_loss)
// (|x|_ε = sqrt(x² + ε²) − ε with ε = n K_t · kLossCurrentScale). With η < 1 a motor that
// drives delivers η n K_t I at the wedge, one that is back-driven holds (2 − η) n K_t I: the
// ratio of currents up and down a constant load is (2 − η)/η (η ≈ 0.91 gives the paper's
// 20 %, §4). The Coulomb term gives a current hysteresis of ±T_c_m / K_t.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

#include "core/clutch/friction.h"
#include "core/common/error.h"
#include "core/common/field.h"
#include "core/common/interp.h"
#include "core/common/parameter_seed.h"

namespace wedgeshift {

// Current scale of the smooth |I| in the worm-efficiency loss (A). Small against I_max.
inline constexpr double kLossCurrentScale = 0.01;

struct DualWedgeParams {
  // Defaults: the consistent parameter set (Table 1 with J_m, J_ws read as g·m², MODEL.md §8),
  // data/actuators/dual_wedge_consistent.yaml.
  double c_wp = 100.0;        // N·s/m
  double J_m = 4e-7;          // kg·m²
  double J_wb = 0.0082;       // kg·m²
  double J_wg = 0.0036;       // kg·m²
  double J_ws = 3e-6;         // kg·m²
  double k_wp = 1.3e6;        // N/m
  double m_cp = 0.75;         // kg
  double m_wb = 0.87;         // kg
  double n = 164.0;           // worm ratio θ_ws/θ_wg (eq 15)
  double R_wb = 0.1;          // m
  double S_wb0 = 0.002;       // m
  double alpha = 10.0 * kDeg; // rad
  double K_t = 0.025;         // N·m/A (not printed; MODEL.md §8)
  double I_max = 4.0;         // A (paper §5: 4 A max)
  double R_m = 1.0;           // Ω (not printed; chosen)
  double eta_worm = 1.0;      // worm-gear efficiency, 1 = lossless (paper)
  double T_c_m = 0.0;         // N·m, Coulomb loss torque at the motor (paper: 0)
  double omega_loss = 0.01;   // rad/s at the wedge block, tanh speed scale of the losses
  ClutchParams clutch;        // the friction plate the wedge presses (μ law, R_cp, N)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Quantity{"c_wp_Ns_per_m", &c_wp, kUnit, 0.0, 1e5,
                      "spring-pack damping c_wp (Table 1; eq 18)"});
    a->Visit(Quantity{"J_m_kgm2", &J_m, kUnit, 0.0, 1.0,
                      "motor rotor inertia J_m (Table 1 prints 0.0004; eq 11, MODEL.md §8)"});
    a->Visit(Quantity{"J_wb_kgm2", &J_wb, kUnit, 0.0, 1.0,
                      "wedge block inertia J_wb (Table 1; eq 7)"});
    a->Visit(Quantity{"J_wg_kgm2", &J_wg, kUnit, 0.0, 1.0,
                      "worm gear inertia J_wg (Table 1; eq 14)"});
    a->Visit(Quantity{"J_ws_kgm2", &J_ws, kUnit, 0.0, 1.0,
                      "worm shaft inertia J_ws (Table 1 prints 0.0030; eq 13, MODEL.md §8)"});
    a->Visit(Quantity{"k_wp_N_per_m", &k_wp, kUnit, 1.0, 1e9,
                      "spring-pack (wave plate + return spring) stiffness k_wp (Table 1; eq 18)"});
    a->Visit(Quantity{"m_cp_kg", &m_cp, kUnit, 0.0, 100.0,
                      "clutch plate mass m_cp (Table 1; eqs 18, 25)"});
    a->Visit(Quantity{"m_wb_kg", &m_wb, kUnit, 0.0, 100.0,
                      "wedge block mass m_wb (Table 1; eq 6)"});
    a->Visit(Quantity{"n", &n, kUnit, 1.0, 10000.0,
                      "worm speed ratio n = θ_ws/θ_wg (Table 1; eq 15)"});
    a->Visit(Quantity{"R_wb_m", &R_wb, kUnit, 1e-3, 1.0,
                      "roller radius of the wedge block R_wb (Table 1; eq 9)"});
    a->Visit(Quantity{"S_wb0_m", &S_wb0, kUnit, 1e-6, 0.05,
                      "clearance between wedge block and plate when open S_wb0 (Table 1; eq 19)"});
    a->Visit(Quantity{"alpha_deg", &alpha, kDeg, 0.5, 45.0,
                      "wedge angle α (Table 1; eqs 4-5, 9)"});
    a->Visit(Quantity{"K_t_Nm_per_A", &K_t, kUnit, 1e-5, 10.0,
                      "motor torque constant K_t (eq 12; not printed, MODEL.md §8)"});
    a->Visit(Quantity{"I_max_A", &I_max, kUnit, 1e-3, 1000.0,
                      "motor current limit, |I_m| <= I_max (paper §5: 4 A)"});
    a->Visit(Quantity{"R_m_ohm", &R_m, kUnit, 0.0, 1000.0,
                      "motor winding resistance for P_elec = I(R_m I + K_t dθ_m/dt) (MODEL.md §2)"});
    a->Visit(Quantity{"eta_worm", &eta_worm, kUnit, 0.1, 1.0,
                      "worm-gear efficiency, 1 = lossless as in the paper (MODEL.md §2)", false});
    a->Visit(Quantity{"T_c_m_Nm", &T_c_m, kUnit, 0.0, 10.0,
                      "Coulomb loss torque at the motor, 0 as in the paper (MODEL.md §2)", false});
    a->Visit(Quantity{"omega_loss_rad_s", &omega_loss, kUnit, 1e-6, 100.0,
                      "wedge-block speed scale of tanh in the smoothed losses", false});
    a->Visit(Nested<ClutchParams>{"clutch", &clutch,
                                  "friction plate pressed by the wedge (eqs 20-23, MODEL.md §3)"});
  }

  // Cross-field checks; throws InputError naming `where` and the keys.
  void Validate(const std::string& where) const;
};

// R_wb tan α: axial travel of the block per radian of θ_wb (eq 9), m/rad. The T versions
// read the parameters through Par<T> (core/common/parameter_seed.h): with T = AD they carry
// the derivatives with respect to the seeded parameters.
// tan α of a plain parameter value, once per value (issue 24: a constant of the parameter set
// that the right-hand side needs three times an evaluation): a one-entry memo per thread, keyed
// on the bits of α, so a new α (an optimiser's step) is simply a miss and the value is
// std::tan's, bit for bit.
inline double TanOfWedgeAngle(double alpha) {
  thread_local std::uint64_t key = 0;  // the bits of +0.0, whose tangent is +0.0
  thread_local double value = 0.0;
  std::uint64_t bits;
  std::memcpy(&bits, &alpha, sizeof bits);
  if (bits != key) {
    value = std::tan(alpha);
    key = bits;
  }
  return value;
}

template <typename T>
ParScalar<T> WedgeLeverT(const DualWedgeParams& p) {
  if constexpr (std::is_same_v<ParScalar<T>, double>) {
    return Par<T>(p.R_wb) * TanOfWedgeAngle(p.alpha);
  } else {
    using std::tan;
    return Par<T>(p.R_wb) * tan(Par<T>(p.alpha));
  }
}
inline double WedgeLever(const DualWedgeParams& p) { return WedgeLeverT<double>(p); }

// J_open (eq 27) or J_contact (eq 25, with R_wb in the m_cp term, MODEL.md §2), kg·m².
template <typename T>
ParScalar<T> ReflectedInertiaT(const DualWedgeParams& p, bool contact) {
  using P = ParScalar<T>;
  const P lever = WedgeLeverT<T>(p);
  const P m = contact ? P(Par<T>(p.m_wb) + Par<T>(p.m_cp)) : Par<T>(p.m_wb);
  const P n = Par<T>(p.n);
  return Par<T>(p.J_wg) + n * n * (Par<T>(p.J_ws) + Par<T>(p.J_m)) + Par<T>(p.J_wb) +
         m * lever * lever;
}
double ReflectedInertia(const DualWedgeParams& p, bool contact);

struct DualWedgeMode {
  int W = +1;            // slope: +1 Slope A (θ_wb > 0), −1 Slope B (θ_wb < 0), eq 8
  bool contact = false;  // S_wb >= S_wb0 (eq 19)
  bool pushing = true;   // in contact: F_n = k S_cp + c Ṡ_cp > 0 branch (see header comment)
  // The block's contact with the plate while the clutch is held (header comment); read only
  // when DualWedgeDynamics is told the clutch is held.
  bool block_stuck = true;
  int block_dir = +1;    // b: the direction of θ̇_wb while the block slides
};

// Mode of a state, for the start of a run. W = sign(θ_wb) (sign(θ̇_wb) at θ_wb = 0, +1 if
// both are 0: the slope is then fixed by the slope root, or at the latest at contact); contact when S_wb >= S_wb0, except exactly at S_wb = S_wb0 while leaving;
// pushing when k S_cp + c Ṡ_cp >= 0.
DualWedgeMode InitialDualWedgeMode(const DualWedgeParams& p, double theta_wb,
                                   double theta_wb_dot);

// Root functions, one per switch:
//   0  θ_wb                            slope neutral (only crossed when open)
//   1  R_wb tan α |θ_wb| − S_wb0       contact, zero at S_wb = S_wb0 on either slope (|θ_wb|
//                                       rather than W θ_wb so a missed slope root, e.g. one that
//                                       is exactly zero at the initial time, cannot hide the
//                                       contact; a root function need only be continuous)
//   2  k S_cp + c Ṡ_cp                 force sign, in contact; 1 (never crosses) when open
// The caller must re-initialise its sign tracking after each mode change (the force root
// jumps when the contact changes).
inline constexpr int kDualWedgeRoots = 3;
inline constexpr int kDualWedgeRootSlope = 0;
inline constexpr int kDualWedgeRootContact = 1;
inline constexpr int kDualWedgeRootForce = 2;
void DualWedgeRoots(const DualWedgeParams& p, const DualWedgeMode& mode, double theta_wb,
                    double theta_wb_dot, double* g);
// The same functions for any scalar (T = AD: their state and parameter gradients, for the
// event-time sensitivity dτ/dp = −(g_x s + g_p)/(g_x f), Galán et al. 1999).
template <typename T>
void DualWedgeRootsT(const DualWedgeParams& p, const DualWedgeMode& mode, const T& theta_wb,
                     const T& theta_wb_dot, T* g) {
  using std::abs;
  const ParScalar<T> lever = WedgeLeverT<T>(p);
  const double W = mode.W >= 0 ? 1.0 : -1.0;
  g[kDualWedgeRootSlope] = theta_wb;
  g[kDualWedgeRootContact] = lever * abs(theta_wb) - Par<T>(p.S_wb0);
  if (mode.contact) {
    g[kDualWedgeRootForce] = Par<T>(p.k_wp) * (W * lever * theta_wb - Par<T>(p.S_wb0)) +
                             Par<T>(p.c_wp) * W * lever * theta_wb_dot;
  } else {
    g[kDualWedgeRootForce] = 0.0 * theta_wb + 1.0;
  }
}

// Next mode after root `index` crossed in `direction` (+1 rising, −1 falling). Writes the new
// rate into *theta_wb_dot:
//   slope (open): W = direction, rate unchanged.
//   contact rising (open): W = sign(θ_wb) (repairs a missed slope root); plastic impact, the plate mass m_cp joins the block with momentum
//     about the θ_wb axis conserved: J_open θ̇⁻ = J_contact θ̇⁺; mode pushing.
//   contact falling (in contact): open; the plate lands on its stop, the block keeps its rate.
//   force (in contact): pushing = (direction > 0), rate unchanged.
// Any other combination (a root that cannot cross in that mode) returns the mode unchanged.
// The reset map is written once for any scalar: with T = AD the new rate carries R_x and R_p
// (the plastic impact's J_open/J_contact depends on m_cp, α, n, ...).
template <typename T>
DualWedgeMode NextDualWedgeModeT(const DualWedgeParams& p, const DualWedgeMode& mode, int index,
                                 int direction, double theta_wb, T* theta_wb_dot) {
  DualWedgeMode next = mode;
  switch (index) {
    case kDualWedgeRootSlope:
      if (!mode.contact) next.W = direction >= 0 ? +1 : -1;
      break;
    case kDualWedgeRootContact:
      if (!mode.contact && direction > 0) {
        // Plastic impact (eqs 19, 25 vs 27): the plate mass joins the block.
        *theta_wb_dot *= ReflectedInertiaT<T>(p, false) / ReflectedInertiaT<T>(p, true);
        next.contact = true;
        next.W = theta_wb >= 0.0 ? +1 : -1;
        next.pushing = next.W * ValueOf(*theta_wb_dot) >= 0.0;
      } else if (mode.contact && direction < 0) {
        next.contact = false;
        next.pushing = true;
      }
      break;
    case kDualWedgeRootForce:
      if (mode.contact) next.pushing = direction > 0;
      break;
    default:
      break;
  }
  return next;
}
inline DualWedgeMode NextDualWedgeMode(const DualWedgeParams& p, const DualWedgeMode& mode,
                                       int index, int direction, double theta_wb,
                                       double* theta_wb_dot) {
  return NextDualWedgeModeT<double>(p, mode, index, direction, theta_wb, theta_wb_dot);
}

template <typename T>
struct DualWedgeSignals {
  T theta_wb_ddot;        // rad/s²
  T F_n;                  // N, normal force on the plate (eq 18)
  T T_fw;                 // N·m, friction torque of the plate on the block (eq 23)
  T S_wb;                 // m, axial block position W R_wb tan α θ_wb (eq 9)
  T S_wb_dot;             // m/s
  T S_cp;                 // m, plate travel (0 when open, eq 19)
  T I_m;                  // A, clamped current
  T T_motor;              // N·m, n K_t I_m at the wedge block
  T P_elec;               // W, I_m (R_m I_m + K_t n θ̇_wb)
  T P_motor_mech;         // W, n K_t I_m θ̇_wb
  T P_spring_damping;     // W, c Ṡ_cp² (pushing mode only)
  T P_friction_on_block;  // W, T_fw θ̇_wb
  T P_interface_loss;     // W, T_fw (ω_plate − θ̇_wb) ≥ 0: the wedge interface dissipates
                          // (eq 23 while slipping; the held hybrid, MODEL.md §3, while held)
  T T_fw_capacity;        // N·m, μ_s R_cp F_n: the static capacity of the one interface
  T P_worm_loss;          // W, −T_loss θ̇_wb >= 0 (worm efficiency + motor Coulomb)
};

// Right-hand side in one mode. omega_plate is the plate speed in the actuator's frame (the
// driveline slip times the actuator's orientation sign, MODEL.md §2).
// Balance: P_motor_mech + P_friction_on_block − P_worm_loss
//            = d/dt(KineticEnergy + SpringEnergy) + P_spring_damping   (open and pushing).
//
// held: the clutch is stuck (MODEL.md §3): its plate does not move (ω_plate = 0) and the
// block's interface with it follows mode.block_stuck / mode.block_dir (header comment).
// false: the clutch slips and eq 23 applies.
template <typename T>
DualWedgeSignals<T> DualWedgeDynamics(const DualWedgeParams& p, const DualWedgeMode& mode,
                                      const T& theta_wb, const T& theta_wb_dot, const T& I_cmd,
                                      const T& omega_plate, bool held = false) {
  using std::sqrt;
  using std::tanh;
  // Parameters through Par<T>: doubles (the fields: unchanged arithmetic) except with
  // T = SensAD (core/common/parameter_seed.h).
  using P = ParScalar<T>;
  const P lever = WedgeLeverT<T>(p);
  const P n = Par<T>(p.n), K_t = Par<T>(p.K_t), I_max = Par<T>(p.I_max);
  const P k_wp = Par<T>(p.k_wp), c_wp = Par<T>(p.c_wp);
  const double W = mode.W >= 0 ? 1.0 : -1.0;
  DualWedgeSignals<T> s;

  // Current limit (paper §5). The corner is at a time fixed by the input, not the state.
  const double I_val = ValueOf(I_cmd);
  if (I_val > p.I_max) {
    s.I_m = 0.0 * I_cmd + I_max;
  } else if (I_val < -p.I_max) {
    s.I_m = 0.0 * I_cmd - I_max;
  } else {
    s.I_m = I_cmd;
  }
  const T theta_m_dot = n * theta_wb_dot;
  s.T_motor = (n * K_t) * s.I_m;
  s.P_elec = s.I_m * (Par<T>(p.R_m) * s.I_m + K_t * theta_m_dot);
  s.P_motor_mech = s.T_motor * theta_wb_dot;

  // Eq 9 with the mode's slope (smooth inside the mode, = |θ_wb| R_wb tan α on its branch).
  s.S_wb = (W * lever) * theta_wb;
  s.S_wb_dot = (W * lever) * theta_wb_dot;

  if (mode.contact) {
    s.S_cp = s.S_wb - Par<T>(p.S_wb0);
    if (mode.pushing) {
      // Eq 18 spring pack; unclipped inside the mode, the force root ends the branch.
      s.F_n = k_wp * s.S_cp + c_wp * s.S_wb_dot;
      s.P_spring_damping = c_wp * s.S_wb_dot * s.S_wb_dot;
    } else {
      s.F_n = 0.0 * theta_wb;
      s.P_spring_damping = 0.0 * theta_wb;
    }
  } else {
    s.S_cp = 0.0 * theta_wb;
    s.F_n = 0.0 * theta_wb;
    s.P_spring_damping = 0.0 * theta_wb;
  }

  const T omega_w = omega_plate - theta_wb_dot;
  s.T_fw_capacity = (Par<T>(p.clutch.mu_s) * Par<T>(p.clutch.R_cp)) * s.F_n;
  const bool pressed = mode.contact && mode.pushing;
  const bool block_stuck = held && pressed && mode.block_stuck;

  // Optional losses (header comment); exactly zero when off so the paper is reproduced.
  T T_loss = 0.0 * theta_wb;
  if (p.eta_worm < 1.0 || p.T_c_m > 0.0) {
    const double eps = p.n * p.K_t * kLossCurrentScale;  // a smoothing scale, not physics
    const T Tm2 = s.T_motor * s.T_motor;
    const T abs_Tm = sqrt(Tm2 + eps * eps) - eps;
    const T dir = tanh(theta_wb_dot / Par<T>(p.omega_loss));
    const T mag = (1.0 - Par<T>(p.eta_worm)) * abs_Tm + n * Par<T>(p.T_c_m);
    T_loss = -mag * dir;
  }
  s.P_worm_loss = -T_loss * theta_wb_dot;

  const P J = ReflectedInertiaT<T>(p, mode.contact);
  const T wedge = (W * lever) * s.F_n;
  if (block_stuck) {
    // Stuck to the held plate: θ̈_wb = 0 is the constraint, T_fw what the balance needs
    // (eq 24 with θ̈_wb = 0; θ̇_wb = 0, so T_loss = 0 and Ṡ_cp = 0).
    s.T_fw = wedge - s.T_motor - T_loss;
    s.theta_wb_ddot = 0.0 * theta_wb;
  } else {
    if (held && pressed) {
      // Sliding on the held plate: the slip law at ω_w = −θ̇_wb (the plate is at rest; its
      // speed is not read, so the slip held at zero does not enter) in the slide's direction.
      const int d_w = -mode.block_dir;  // ω_w = −θ̇_wb slips opposite to the block
      const T w_held = -theta_wb_dot;
      s.T_fw = SlipFrictionCoefficient(p.clutch, w_held, d_w) * Par<T>(p.clutch.R_cp) * s.F_n;
    } else if (pressed) {
      s.T_fw = WedgeInterfaceTorque(p.clutch, omega_w, s.F_n);  // eq 23
    } else {
      s.T_fw = 0.0 * theta_wb;
    }
    const T net = s.T_motor + s.T_fw - wedge + T_loss;
    s.theta_wb_ddot = net / J;
  }
  s.P_friction_on_block = s.T_fw * theta_wb_dot;
  s.P_interface_loss = s.T_fw * omega_w;
  return s;
}

// ½ k_wp S_cp², S_cp = max(0, |θ_wb| R_wb tan α − S_wb0), J.
double SpringEnergy(const DualWedgeParams& p, double theta_wb);
// ½ J(mode.contact) θ̇_wb², J.
double KineticEnergy(const DualWedgeParams& p, const DualWedgeMode& mode, double theta_wb_dot);

}  // namespace wedgeshift
