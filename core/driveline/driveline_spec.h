#pragma once
// A driveline of free topology as data (issue 25): members (inertias with initial speeds),
// shafts (spring–damper between two members or a member and the ground), fixed-ratio gears,
// simple planetary sets (the gearbox's PlanetarySet, MODEL.md §5), clutches and brakes with a
// normal-force signal and a friction law, and external torque signals on members.
//
// Sign conventions (the gearbox's, core/powertrain/gearbox.h): a clutch's slip is
// ω_a − ω_b (ω_b = 0 for a brake, b = "ground"); its friction torque T has the sign of the slip
// while slipping and acts −T on a, +T on b, so the dissipated power T·slip ≥ 0. A shaft's
// torque c (φ_a − φ_b) + d (ω_a − ω_b) acts the same way. An external torque acts on its
// member in the positive sense of rotation.
#include <cmath>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/field.h"
#include "core/common/parameter_path.h"
#include "core/common/profile.h"
#include "core/driveline/driveline_shift.h"
#include "core/driveline/driveline_sources.h"
#include "core/powertrain/gearbox.h"
#include "core/sim/actuator_slots.h"

namespace wedgeshift {

// Name of the fixed frame: a clutch or shaft whose b is "ground" holds its member a.
inline constexpr const char* kGroundMember = "ground";

// Units of one signal: the key of its table column and of its offset/amplitude/height.
struct TorqueUnits {
  static constexpr const char* table = "torque_Nm";
  static constexpr const char* offset = "offset_Nm";
  static constexpr const char* amplitude = "amplitude_Nm";
  static constexpr const char* height = "height_Nm";
  static constexpr double min = -1e6, max = 1e6;
};
struct ForceUnits {
  static constexpr const char* table = "fn_N";
  static constexpr const char* offset = "offset_N";
  static constexpr const char* amplitude = "amplitude_N";
  static constexpr const char* height = "height_N";
  static constexpr double min = -1e7, max = 1e7;
};

// A prescribed input u(t) (MSL Blocks.Sources: Sine, Step, or a time table):
//   table: piecewise linear in time (core/common/profile.h), constant outside its times;
//   sine:  offset + amplitude sin(2π f (t − start) + phase) for t ≥ start, offset + amplitude
//          sin(phase) before (Modelica.Blocks.Sources.Sine, continuous form);
//   step:  offset for t < start, offset + height from t = start on (Blocks.Sources.Step).
template <class Units>
struct TimeSignal {
  std::string kind = "table";
  Profile table = Profile::Constant(0.0);
  double offset = 0.0, amplitude = 0.0, f = 0.0, phase = 0.0, height = 0.0, start = 0.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Choice{"kind", &kind, {"table", "sine", "step"},
                    "table (piecewise linear in time), sine or step (as MSL's Blocks.Sources)"});
    constexpr bool all = ListsAllKeys<Archive>::value;
    // A key of another kind is an error naming it (read as a NoKeys section, as Scenario
    // does for the sections of other kinds), not silently ignored.
    auto other = [&](const char* key, const char* doc) {
      if (!all) a->Visit(Nested<NoKeys>{key, &unused_, doc, false});
    };
    if (kind == "table" || all)
      a->Visit(ProfileField{"table", &table, Units::table, 1.0, Units::min, Units::max,
                            "kind table: the values over time, piecewise linear"});
    else
      other("table", "only with kind: table");
    if (kind != "table" || all) {
      a->Visit(Quantity{Units::offset, &offset, kUnit, Units::min, Units::max,
                        "kind sine or step: the value before the start (step) or the sine's "
                        "mean (sine)", false});
      a->Visit(Quantity{"start_time_s", &start, kUnit, -kProfileTimeMax, kProfileTimeMax,
                        "kind sine or step: when the sine starts or the step happens", false});
    } else {
      other(Units::offset, "only with kind: sine or step");
      other("start_time_s", "only with kind: sine or step");
    }
    if (kind == "sine" || all) {
      a->Visit(Quantity{Units::amplitude, &amplitude, kUnit, Units::min, Units::max,
                        "kind sine: amplitude"});
      a->Visit(Quantity{"f_Hz", &f, kUnit, 0.0, 1e6, "kind sine: frequency"});
      a->Visit(Quantity{"phase_rad", &phase, kUnit, -100.0, 100.0, "kind sine: phase", false});
    } else {
      other(Units::amplitude, "only with kind: sine");
      other("f_Hz", "only with kind: sine");
      other("phase_rad", "only with kind: sine");
    }
    if (kind == "step" || all)
      a->Visit(Quantity{Units::height, &height, kUnit, Units::min, Units::max,
                        "kind step: the jump at start_time_s"});
    else
      other(Units::height, "only with kind: step");
  }

  // A field of another kind must keep its default (for C++ callers; in a file such a key is
  // already an error of the reader, see Serialize).
  void Validate(const std::string& where) const {
    const TimeSignal d;
    auto only = [&](bool set, const char* key, const char* kinds) {
      if (set)
        throw InputError(FieldWhere(where, key) + ": only with kind: " + kinds +
                         "; this signal has kind: " + kind);
    };
    if (kind != "table") only(table.time != d.table.time || table.value != d.table.value,
                              "table", "table");
    if (kind == "table") {
      only(offset != d.offset, Units::offset, "sine or step");
      only(start != d.start, "start_time_s", "sine or step");
    }
    if (kind != "sine") {
      only(amplitude != d.amplitude, Units::amplitude, "sine");
      only(f != d.f, "f_Hz", "sine");
      only(phase != d.phase, "phase_rad", "sine");
    }
    if (kind != "step") only(height != d.height, Units::height, "step");
  }

  double operator()(double t) const {
    if (kind == "table") return table(t);
    if (kind == "step") return t < start ? offset : offset + height;
    const double arg = t < start ? phase : 2.0 * 3.14159265358979323846 * f * (t - start) + phase;
    return offset + amplitude * std::sin(arg);
  }
  // Where the signal is not smooth: table knots, the step, the sine's start (its slope jumps).
  std::vector<double> Breakpoints() const {
    if (kind == "table") return table.time.size() > 1 ? table.time : std::vector<double>{};
    return {start};
  }
  static TimeSignal Constant(double v) {
    TimeSignal s;
    s.table = Profile::Constant(v);
    return s;
  }

 private:
  NoKeys unused_;
};

using TorqueSignal = TimeSignal<TorqueUnits>;
using ForceSignal = TimeSignal<ForceUnits>;

// A rigid rotating body.
struct DrivelineMember {
  std::string name;
  double J = 1.0;     // kg·m²
  double w0 = 0.0;    // rad/s, initial speed
  double phi0 = 0.0;  // rad, initial angle (only shafts read angles)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "member name (not 'ground')"});
    a->Visit(Quantity{"J_kgm2", &J, kUnit, 0.0, 1e4,
                      "inertia about the axis (0 allowed where a constraint carries the member)"});
    a->Visit(Quantity{"w0_rad_s", &w0, kUnit, -1e5, 1e5, "initial speed", false});
    a->Visit(Quantity{"phi0_rad", &phi0, kUnit, -1e6, 1e6, "initial angle", false});
  }
};

// A torsional spring–damper: torque c (φ_a − φ_b − φ_rel0) + d (ω_a − ω_b), −on a, +on b.
struct DrivelineShaft {
  std::string name, a, b;
  double c = 0.0;        // N·m/rad
  double d = 0.0;        // N·m·s/rad
  double phi_rel0 = 0.0; // rad, unstretched relative angle

  template <class Archive>
  void Serialize(Archive* ar) {
    ar->Visit(Text{"name", &name, "shaft name"});
    ar->Visit(Text{"a", &a, "member on side a"});
    ar->Visit(Text{"b", &b, "member on side b, or 'ground'"});
    ar->Visit(Quantity{"c_Nm_per_rad", &c, kUnit, 0.0, 1e9, "torsional stiffness", false});
    ar->Visit(Quantity{"d_Nms_per_rad", &d, kUnit, 0.0, 1e7, "torsional damping", false});
    ar->Visit(Quantity{"phi_rel0_rad", &phi_rel0, kUnit, -1e6, 1e6,
                       "relative angle φ_a − φ_b at which the spring is unstretched", false});
  }
};

// A fixed-ratio gear pair: ω_a = ratio · ω_b (negative ratio: external mesh, direction reverses).
struct DrivelineGear {
  std::string name, a, b;
  double ratio = 1.0;

  template <class Archive>
  void Serialize(Archive* ar) {
    ar->Visit(Text{"name", &name, "gear name"});
    ar->Visit(Text{"a", &a, "member a (ω_a = ratio · ω_b)"});
    ar->Visit(Text{"b", &b, "member b"});
    ar->Visit(Quantity{"ratio", &ratio, kUnit, -1e3, 1e3, "speed ratio ω_a / ω_b (not 0)"});
  }
};

// The friction law of a clutch, hybrid stick/slip in every case: while stuck the torque is the
// reaction the constraint needs, up to the static capacity peak · μ(0) · cgeo · F_n; while
// slipping T = sign(slip) μ(|slip|) cgeo F_n.
//   coulomb: μ constant;
//   hybrid:  μ(ω) = μ_k [1 + (μ_s/μ_k − 1) e^(−ς|ω|)] (MODEL.md §3, the slip law with explicit
//            stick states), static capacity μ_s (peak 1: torque-continuous at break-away);
//   table:   μ(|ω|) linear in the table, extrapolated from the last two points
//            (MSL Rotational.Components.Clutch's mu_pos, LinearSegments, LastTwoPoints).
struct FrictionLawSpec {
  std::string law = "coulomb";
  double mu = 0.5;
  double mu_s = 0.14, mu_k = 0.12, varsigma = 6.0;
  std::vector<double> table_w = {0.0}, table_mu = {0.5};
  double peak = 1.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Choice{"law", &law, {"coulomb", "hybrid", "table"},
                    "coulomb (constant μ), hybrid (MODEL.md §3 slip law) or table (μ over "
                    "|slip|, as MSL's mu_pos)"});
    constexpr bool all = ListsAllKeys<Archive>::value;
    // A key of another law is an error naming it (see TimeSignal::Serialize).
    auto other = [&](const char* key, const char* doc) {
      if (!all) a->Visit(Nested<NoKeys>{key, &unused_, doc, false});
    };
    if (law == "coulomb" || all)
      a->Visit(Quantity{"mu", &mu, kUnit, 0.0, 10.0, "law coulomb: sliding friction coefficient"});
    else
      other("mu", "only with law: coulomb");
    if (law == "hybrid" || all) {
      a->Visit(Quantity{"mu_s", &mu_s, kUnit, 0.0, 10.0,
                        "law hybrid: static (peak) coefficient μ_s = μ(0)"});
      a->Visit(Quantity{"mu_k", &mu_k, kUnit, 1e-6, 10.0, "law hybrid: kinetic coefficient μ_k"});
      a->Visit(Quantity{"varsigma_s_per_rad", &varsigma, kUnit, 0.0, 1000.0,
                        "law hybrid: Stribeck decay ς"});
    } else {
      other("mu_s", "only with law: hybrid");
      other("mu_k", "only with law: hybrid");
      other("varsigma_s_per_rad", "only with law: hybrid");
    }
    if (law == "table" || all) {
      a->Visit(Series{"table_w_rad_s", &table_w, kUnit, 0.0, 1e6,
                      "law table: |slip| axis, strictly increasing from 0 (MSL's mu_pos[:, 1])"});
      a->Visit(Series{"table_mu", &table_mu, kUnit, 0.0, 10.0,
                      "law table: friction coefficient at each table_w_rad_s (mu_pos[:, 2])"});
    } else {
      other("table_w_rad_s", "only with law: table");
      other("table_mu", "only with law: table");
    }
    if (law != "hybrid" || all)
      a->Visit(Quantity{"peak", &peak, kUnit, 1.0, 100.0,
                        "law coulomb or table: static capacity = peak · μ(0) (MSL's peak)",
                        false});
    else
      other("peak", "only with law: coulomb or table (hybrid: the capacity is mu_s)");
  }
  void Validate(const std::string& where) const;

  // μ at |slip| = w ≥ 0 (T may be an AutoDiff scalar).
  template <typename T>
  T Mu(const T& w) const;
  // μ(0): the kinetic torque at zero slip is μ(0) cgeo F_n.
  double Mu0() const;
  // The static capacity factor: peak · μ(0) (hybrid: μ_s).
  double StaticMu() const { return law == "hybrid" ? mu_s : peak * Mu0(); }

 private:
  NoKeys unused_;
};

struct DrivelineClutch {
  std::string name, a, b;
  double cgeo = 1.0;  // m: torque per unit μ F_n (N R_cp for N interfaces at radius R_cp)
  ForceSignal fn = ForceSignal::Constant(0.0);
  FrictionLawSpec friction;

  template <class Archive>
  void Serialize(Archive* ar) {
    ar->Visit(Text{"name", &name, "clutch name"});
    ar->Visit(Text{"a", &a, "member on side a; slip = ω_a − ω_b"});
    ar->Visit(Text{"b", &b, "member on side b, or 'ground' for a brake (ω_b = 0)"});
    ar->Visit(Quantity{"cgeo_m", &cgeo, kUnit, 1e-6, 100.0,
                       "geometry constant: T = μ cgeo F_n (N R_cp; MSL's cgeo)", false});
    ar->Visit(Nested<ForceSignal>{"fn", &fn,
                                  "normal force F_n(t); the clutch is free where F_n ≤ 0 "
                                  "(default 0: always free; none for a locked clutch)",
                                  false});
    ar->Visit(Nested<FrictionLawSpec>{"friction", &friction,
                                      "friction law (hybrid stick/slip; default coulomb, "
                                      "mu 0.5; not read for a locked clutch)",
                                      false});
  }
  bool is_brake() const { return b == kGroundMember; }
};

// An external torque on a member (a source or a load).
struct DrivelineTorque {
  std::string member;
  TorqueSignal torque = TorqueSignal::Constant(0.0);

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"member", &member, "member the torque acts on (positive: with the rotation)"});
    a->Visit(Nested<TorqueSignal>{"torque", &torque, "the torque τ(t)"});
  }
};

struct DrivelineConfig {
  std::vector<DrivelineMember> members;
  std::vector<DrivelineShaft> shafts;
  std::vector<DrivelineGear> gears;
  std::vector<PlanetarySet> planetary_sets;
  std::vector<DrivelineClutch> clutches;
  std::vector<DrivelineTorque> torques;
  std::vector<DrivelineEngine> engines;
  std::vector<DrivelineConverter> converters;
  std::vector<DrivelineVehicle> vehicles;
  // Clutches held rigidly for the whole run (a gear's clutches, as the powertrain's `locked`):
  // always stuck, their reactions reported, never a break-away; their fn and friction are
  // not read (fn must be left out).
  std::vector<std::string> locked;
  // Hydraulic pistons pressing clutches (the powertrain's slot format, core/sim/actuator_slots.h):
  // the piston's F_n (core/actuator/hydraulic.h) replaces the clutch's fn, and its clutch data
  // (hardware.clutch: μ_s, μ_k, ς, N, R_cp) is the clutch's friction (law hybrid,
  // cgeo = N R_cp), so the clutch's own fn, friction and cgeo_m are left out.
  std::vector<HydraulicActuatorSlot> hydraulic_actuators;
  // Dual-wedge actuators pressing clutches (the powertrain's slots: hardware, orientation, the
  // current profile, the block's initial state): the actuator's F_n (core/actuator/
  // dual_wedge.h) replaces the clutch's fn, its clutch data the friction, as for a piston.
  std::vector<WedgeActuatorSlot> wedge_actuators;
  // The shift the run measures (driveline_shift.h): the shift metrics over its window.
  DrivelineShift shift;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NestedList<DrivelineMember>{"members", &members, "rigid rotating bodies"});
    a->Visit(NestedList<DrivelineShaft>{"shafts", &shafts, "spring-dampers", false});
    a->Visit(NestedList<DrivelineGear>{"gears", &gears, "fixed-ratio gear pairs", false});
    a->Visit(NestedList<PlanetarySet>{"planetary_sets", &planetary_sets,
                                      "simple planetary sets (MODEL.md §5)", false});
    a->Visit(NestedList<DrivelineClutch>{"clutches", &clutches, "clutches and brakes", false});
    a->Visit(NestedList<DrivelineTorque>{"torques", &torques, "external torques", false});
    a->Visit(NestedList<DrivelineEngine>{"engines", &engines,
                                         "engine maps on members (A.1)", false});
    a->Visit(NestedList<DrivelineConverter>{"converters", &converters,
                                            "torque converters between two members (A.2-A.4)",
                                            false});
    a->Visit(NestedList<DrivelineVehicle>{"vehicles", &vehicles,
                                          "output shaft and road load (A.29-A.31)", false});
    a->Visit(TextList{"locked", &locked,
                      "clutches held rigidly (always stuck, never break away; no fn)", false});
    a->Visit(NestedList<HydraulicActuatorSlot>{"hydraulic_actuators", &hydraulic_actuators,
                                               "hydraulic pistons giving a clutch's F_n "
                                               "(the powertrain's slots)", false});
    a->Visit(NestedList<WedgeActuatorSlot>{"wedge_actuators", &wedge_actuators,
                                           "dual-wedge actuators giving a clutch's F_n "
                                           "(the powertrain's slots; current profile)", false});
    a->Visit(Nested<DrivelineShift>{"shift", &shift,
                                    "the shift the run measures: its shift.* metrics "
                                    "(docs/driveline.md)", false});
  }
  bool IsLocked(int k) const;
  // Index of the actuator on clutch k (pistons first, then wedges), −1 if none.
  int ActuatorOf(int k) const;
  // The clutch data of actuator i (hydraulic pistons first, then the dual wedges).
  const ClutchParams& ActuatorClutch(int i) const;
  // Names unique and not 'ground'; every referenced member exists; gear ratios not 0; table
  // laws well formed; the components' references and data valid; the free system (no clutch stuck)
  // has a positive definite reduced inertia (every motion the gears leave has inertia); the
  // initial speeds satisfy the gear and planetary constraints.
  void Validate(const std::string& where) const;
  // The driveline the model integrates: every component's inertia added to its member
  // (driveline_sources.h) and every vehicle's output shaft appended to `shafts` under the
  // vehicle's name. The components themselves stay (they give the torques).
  DrivelineConfig WithComponentElements() const;
  int MemberIndex(const std::string& name, const std::string& where) const;  // −1: ground
};

template <typename T>
T FrictionLawSpec::Mu(const T& w) const {
  using std::exp;
  if (law == "coulomb") return T(mu) + 0.0 * w;
  if (law == "hybrid") return mu_k * (1.0 + (mu_s / mu_k - 1.0) * exp(-varsigma * w));
  const std::size_t n = table_w.size();
  if (n == 1) return T(table_mu[0]) + 0.0 * w;
  const double wv = ValueOf(w);
  std::size_t i = 0;
  while (i + 2 < n && wv > table_w[i + 1]) ++i;  // last interval extrapolates (LastTwoPoints)
  const double s = (table_mu[i + 1] - table_mu[i]) / (table_w[i + 1] - table_w[i]);
  return T(table_mu[i]) + s * (w - table_w[i]);
}

}  // namespace wedgeshift
