#include "core/common/eigen.h"
#include "core/driveline/driveline_spec.h"

#include <cmath>
#include <set>
#include <sstream>

#include <Eigen/Dense>

#include "core/common/error.h"
#include "core/common/interp.h"
#include "core/common/null_space.h"
#include "core/common/parameter_path.h"
#include "core/driveline/driveline_kinematics.h"

namespace wedgeshift {
namespace {

std::string Num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

std::string Indexed(const std::string& where, const char* list, std::size_t i,
                    const char* key) {
  return FieldWhere(where, std::string(list) + "[" + std::to_string(i) + "]." + key);
}

}  // namespace

void FrictionLawSpec::Validate(const std::string& where) const {
  // A field of another law must keep its default (for C++ callers; in a file such a key is
  // already an error of the reader, see Serialize).
  const FrictionLawSpec d;
  auto only = [&](bool set, const char* key, const char* laws) {
    if (set)
      throw InputError(FieldWhere(where, key) + ": only with law: " + laws +
                       "; this clutch has law: " + law);
  };
  if (law != "coulomb") only(mu != d.mu, "mu", "coulomb");
  if (law != "hybrid") {
    only(mu_s != d.mu_s, "mu_s", "hybrid");
    only(mu_k != d.mu_k, "mu_k", "hybrid");
    only(varsigma != d.varsigma, "varsigma_s_per_rad", "hybrid");
  }
  if (law != "table") {
    only(table_w != d.table_w, "table_w_rad_s", "table");
    only(table_mu != d.table_mu, "table_mu", "table");
  }
  if (law == "hybrid") only(peak != d.peak, "peak", "coulomb or table");
  if (law == "table") {
    if (table_w.size() != table_mu.size())
      throw InputError(FieldWhere(where, "table_mu") + ": " + std::to_string(table_mu.size()) +
                       " values for " + std::to_string(table_w.size()) +
                       " table_w_rad_s points; allowed: one μ per point");
    if (table_w.size() > 1) ValidateTable1D(table_w, table_mu, FieldWhere(where, "table_w_rad_s"));
    if (table_w[0] != 0.0)
      throw InputError(FieldWhere(where, "table_w_rad_s") + ": starts at " + Num(table_w[0]) +
                       " rad/s; allowed: the first point at 0 (μ(0) sets the static capacity)");
  }
  if (law == "hybrid" && mu_s < mu_k)
    throw InputError(FieldWhere(where, "mu_s") + ": " + Num(mu_s) + " is below mu_k = " +
                     Num(mu_k) + "; allowed: mu_s >= mu_k (MODEL.md §3)");
}

double FrictionLawSpec::Mu0() const { return Mu<double>(0.0); }

int DrivelineConfig::MemberIndex(const std::string& name, const std::string& where) const {
  if (name == kGroundMember) return -1;
  for (std::size_t i = 0; i < members.size(); ++i)
    if (members[i].name == name) return static_cast<int>(i);
  std::string names;
  for (const DrivelineMember& m : members) names += (names.empty() ? "" : ", ") + m.name;
  throw InputError(where + ": unknown member '" + name + "'; allowed: " + names + ", " +
                   kGroundMember);
}

void DrivelineConfig::Validate(const std::string& where) const {
  if (members.empty())
    throw InputError(FieldWhere(where, "members") + ": empty; allowed: at least one member");
  std::set<std::string> names;
  for (std::size_t i = 0; i < members.size(); ++i) {
    const std::string& n = members[i].name;
    if (n.empty() || n == kGroundMember || !names.insert(n).second)
      throw InputError(Indexed(where, "members", i, "name") + ": '" + n +
                       "' is empty, 'ground' or used twice; allowed: a unique name");
  }
  auto member = [&](const std::string& name, const std::string& key, bool ground_ok) {
    const int m = MemberIndex(name, key);
    if (m < 0 && !ground_ok)
      throw InputError(key + ": 'ground' is not allowed here; allowed: a member");
    return m;
  };
  std::set<std::string> element_names;
  auto unique = [&](const std::string& n, const std::string& key) {
    if (n.empty() || !element_names.insert(n).second)
      throw InputError(key + ": '" + n + "' is empty or used twice among shafts, gears, "
                                         "planetary sets, clutches, engines, converters and "
                                         "vehicles; allowed: a unique name");
  };
  for (std::size_t i = 0; i < shafts.size(); ++i) {
    const DrivelineShaft& s = shafts[i];
    unique(s.name, Indexed(where, "shafts", i, "name"));
    const int a = member(s.a, Indexed(where, "shafts", i, "a"), false);
    const int b = member(s.b, Indexed(where, "shafts", i, "b"), true);
    if (a == b)
      throw InputError(Indexed(where, "shafts", i, "b") + ": the same member as a; allowed: "
                                                          "another member or ground");
  }
  for (std::size_t i = 0; i < gears.size(); ++i) {
    const DrivelineGear& g = gears[i];
    unique(g.name, Indexed(where, "gears", i, "name"));
    const int a = member(g.a, Indexed(where, "gears", i, "a"), false);
    const int b = member(g.b, Indexed(where, "gears", i, "b"), false);
    if (a == b)
      throw InputError(Indexed(where, "gears", i, "b") + ": the same member as a; allowed: "
                                                         "another member");
    if (g.ratio == 0.0)
      throw InputError(Indexed(where, "gears", i, "ratio") + ": 0; allowed: a non-zero ratio");
  }
  for (std::size_t i = 0; i < planetary_sets.size(); ++i) {
    const PlanetarySet& p = planetary_sets[i];
    unique(p.name, Indexed(where, "planetary_sets", i, "name"));
    const int s = member(p.sun, Indexed(where, "planetary_sets", i, "sun"), false);
    const int r = member(p.ring, Indexed(where, "planetary_sets", i, "ring"), false);
    const int c = member(p.carrier, Indexed(where, "planetary_sets", i, "carrier"), false);
    if (s == r || s == c || r == c)
      throw InputError(FieldWhere(where, "planetary_sets[" + std::to_string(i) + "]") +
                       ": sun, ring and carrier must be three different members");
  }
  for (std::size_t i = 0; i < clutches.size(); ++i) {
    const DrivelineClutch& c = clutches[i];
    unique(c.name, Indexed(where, "clutches", i, "name"));
    const int a = member(c.a, Indexed(where, "clutches", i, "a"), false);
    const int b = member(c.b, Indexed(where, "clutches", i, "b"), true);
    if (a == b)
      throw InputError(Indexed(where, "clutches", i, "b") + ": the same member as a; allowed: "
                                                            "another member or ground");
    c.friction.Validate(Indexed(where, "clutches", i, "friction"));
    c.fn.Validate(Indexed(where, "clutches", i, "fn"));
    if (c.friction.Mu0() < 0.0)
      throw InputError(Indexed(where, "clutches", i, "friction") +
                       ": μ(0) < 0; allowed: μ(0) >= 0");
  }
  for (std::size_t i = 0; i < torques.size(); ++i) {
    member(torques[i].member, Indexed(where, "torques", i, "member"), false);
    torques[i].torque.Validate(Indexed(where, "torques", i, "torque"));
  }
  for (std::size_t i = 0; i < engines.size(); ++i) {
    const DrivelineEngine& e = engines[i];
    unique(e.name, Indexed(where, "engines", i, "name"));
    member(e.member, Indexed(where, "engines", i, "member"), false);
    e.data.Validate(Indexed(where, "engines", i, "data"));
  }
  for (std::size_t i = 0; i < converters.size(); ++i) {
    const DrivelineConverter& c = converters[i];
    unique(c.name, Indexed(where, "converters", i, "name"));
    const int p = member(c.pump, Indexed(where, "converters", i, "pump"), false);
    const int t = member(c.turbine, Indexed(where, "converters", i, "turbine"), false);
    if (p == t)
      throw InputError(Indexed(where, "converters", i, "turbine") +
                       ": the same member as pump; allowed: another member");
    c.data.Validate(Indexed(where, "converters", i, "data"));
  }
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const DrivelineVehicle& v = vehicles[i];
    unique(v.name, Indexed(where, "vehicles", i, "name"));
    const int o = member(v.output, Indexed(where, "vehicles", i, "output"), false);
    const int m = member(v.member, Indexed(where, "vehicles", i, "member"), false);
    if (o == m)
      throw InputError(Indexed(where, "vehicles", i, "member") +
                       ": the same member as output; allowed: another member (the shaft k_v, "
                       "c_v lies between them)");
  }

  std::set<std::string> locked_names;
  for (std::size_t i = 0; i < locked.size(); ++i) {
    const std::string key = FieldWhere(where, "locked[" + std::to_string(i) + "]");
    std::size_t k = 0;
    while (k < clutches.size() && clutches[k].name != locked[i]) ++k;
    if (k == clutches.size())
      throw InputError(key + ": unknown clutch '" + locked[i] + "'; allowed: a clutch name");
    if (!locked_names.insert(locked[i]).second)
      throw InputError(key + ": '" + locked[i] + "' listed twice; allowed: each clutch once");
    const ForceSignal d;
    const ForceSignal& fn = clutches[k].fn;
    if (fn.kind != d.kind || fn.table.time != d.table.time || fn.table.value != d.table.value)
      throw InputError(Indexed(where, "clutches", k, "fn") + ": clutch '" + locked[i] +
                       "' is locked (never slips); allowed: no fn for a locked clutch");
  }

  // Every actuator slot (hydraulic pistons, dual wedges): its clutch exists, is not locked and
  // has no second actuator, and leaves fn, friction and cgeo_m to the actuator's data.
  std::set<std::string> actuated;
  const auto check_slot = [&](const char* list, std::size_t i, const std::string& clutch,
                              const auto& hardware) {
    const std::string slot = FieldWhere(where, std::string(list) + "[" + std::to_string(i) + "]");
    const std::string key = FieldWhere(slot, "clutch");
    std::size_t k = 0;
    while (k < clutches.size() && clutches[k].name != clutch) ++k;
    if (k == clutches.size())
      throw InputError(key + ": unknown clutch '" + clutch + "'; allowed: a clutch name");
    if (!actuated.insert(clutch).second)
      throw InputError(key + ": clutch '" + clutch + "' has a second actuator; allowed: one "
                                                     "actuator per clutch");
    if (locked_names.count(clutch))
      throw InputError(key + ": clutch '" + clutch + "' is locked; allowed: a clutch that "
                                                     "may slip");
    const DrivelineClutch d;
    const DrivelineClutch& c = clutches[k];
    const std::string set_by =
        "' takes it from " + FieldWhere(slot, "hardware") + "; allowed: leave it out";
    if (c.fn.kind != d.fn.kind || c.fn.table.time != d.fn.table.time ||
        c.fn.table.value != d.fn.table.value)
      throw InputError(Indexed(where, "clutches", k, "fn") + ": clutch '" + c.name + set_by);
    const FrictionLawSpec f;
    if (c.cgeo != d.cgeo || c.friction.law != f.law || c.friction.mu != f.mu ||
        c.friction.peak != f.peak)
      throw InputError(Indexed(where, "clutches", k, "friction") + " / cgeo_m: clutch '" +
                       c.name + set_by);
    hardware.Validate(FieldWhere(slot, "hardware"));
    if (hardware.clutch.smooth())
      throw InputError(FieldWhere(slot, "hardware.clutch.friction_law") +
                       ": smooth; allowed: stick_slip (a driveline has stick states)");
  };
  for (std::size_t i = 0; i < hydraulic_actuators.size(); ++i)
    check_slot("hydraulic_actuators", i, hydraulic_actuators[i].clutch,
               hydraulic_actuators[i].hardware);
  for (std::size_t i = 0; i < wedge_actuators.size(); ++i) {
    check_slot("wedge_actuators", i, wedge_actuators[i].clutch, wedge_actuators[i].hardware);
    wedge_actuators[i].Validate(FieldWhere(where, "wedge_actuators[" + std::to_string(i) + "]"));
  }

  if (shift.active()) {
    const std::string sw = FieldWhere(where, "shift");
    const auto clutch = [&](const std::string& name, const char* key) {
      std::size_t k = 0;
      while (k < clutches.size() && clutches[k].name != name) ++k;
      if (k == clutches.size())
        throw InputError(FieldWhere(sw, key) + ": unknown clutch '" + name +
                         "'; allowed: a clutch name");
      if (locked_names.count(name))
        throw InputError(FieldWhere(sw, key) + ": clutch '" + name +
                         "' is locked; allowed: a clutch that may slip");
    };
    clutch(shift.oncoming, "oncoming");
    if (!shift.offgoing.empty()) clutch(shift.offgoing, "offgoing");
    if (shift.offgoing == shift.oncoming)
      throw InputError(FieldWhere(sw, "offgoing") + ": the same clutch as oncoming; allowed: "
                                                    "another clutch");
    std::size_t v = 0;
    while (v < vehicles.size() && vehicles[v].name != shift.vehicle) ++v;
    if (v == vehicles.size())
      throw InputError(FieldWhere(sw, "vehicle") + ": unknown vehicle '" + shift.vehicle +
                       "'; allowed: a name under vehicles");
    member(shift.input, FieldWhere(sw, "input"), false);
    member(shift.output, FieldWhere(sw, "output"), false);
    shift.ValidateCalibration(sw, [&](const std::string& c) { return actuated.count(c) > 0; });
  }

  // Every motion the gears and the locked clutches leave must have inertia (the components'
  // included): then every stuck subset has too.
  const DrivelineConfig full = WithComponentElements();
  Eigen::MatrixXd A = GearRows(*this);
  const int n_gear_rows = static_cast<int>(A.rows());
  for (int k = 0; k < static_cast<int>(clutches.size()); ++k)
    if (IsLocked(k)) {
      A.conservativeResize(A.rows() + 1, Eigen::NoChange);
      A.row(A.rows() - 1) = ClutchSlipRow(*this, k);
    }
  const int n = static_cast<int>(members.size());
  const Eigen::MatrixXd G = NullSpace(A, n);
  Eigen::VectorXd J(n), w0(n);
  for (int i = 0; i < n; ++i) {
    J(i) = full.members[i].J;
    w0(i) = full.members[i].w0;
  }
  if (G.cols() == 0)
    throw InputError(FieldWhere(where, "gears") + ": the gears, planetary sets and locked "
                                                  "clutches lock every member (0 degrees of "
                                                  "freedom); allowed: constraints that leave "
                                                  "a motion");
  const Eigen::MatrixXd Mr = G.transpose() * J.asDiagonal() * G;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Mr);
  if (eig.eigenvalues().minCoeff() <= 1e-12 * std::max(1.0, J.maxCoeff()))
    throw InputError(FieldWhere(where, "members") +
                     ": a motion the gears allow has no inertia (members with J_kgm2 = 0 that "
                     "no constraint ties to a member with inertia); allowed: J_kgm2 > 0 on "
                     "every free member");
  if (n_gear_rows > 0) {
    // The gear rows only: the locked clutches' rows are met by the initial projection.
    const Eigen::VectorXd r = A.topRows(n_gear_rows) * w0;
    for (int i = 0; i < r.size(); ++i)
      if (std::abs(r(i)) > 1e-9 * std::max(1.0, w0.cwiseAbs().maxCoeff())) {
        const int ng = static_cast<int>(gears.size());
        const std::string key =
            i < ng ? Indexed(where, "gears", i, "ratio")
                   : FieldWhere(where, "planetary_sets[" + std::to_string(i - ng) + "]");
        throw InputError(key + ": the members' initial speeds w0_rad_s break this constraint "
                               "(residual " + Num(r(i)) +
                         " rad/s); allowed: initial speeds that satisfy every gear and "
                         "planetary set");
      }
  }
}

bool DrivelineConfig::IsLocked(int k) const {
  for (const std::string& name : locked)
    if (name == clutches[k].name) return true;
  return false;
}

int DrivelineConfig::ActuatorOf(int k) const {
  const int nh = static_cast<int>(hydraulic_actuators.size());
  for (int i = 0; i < nh; ++i)
    if (hydraulic_actuators[i].clutch == clutches[k].name) return i;
  for (std::size_t i = 0; i < wedge_actuators.size(); ++i)
    if (wedge_actuators[i].clutch == clutches[k].name) return nh + static_cast<int>(i);
  return -1;
}

const ClutchParams& DrivelineConfig::ActuatorClutch(int i) const {
  const int nh = static_cast<int>(hydraulic_actuators.size());
  return i < nh ? hydraulic_actuators[i].hardware.clutch : wedge_actuators[i - nh].hardware.clutch;
}

DrivelineConfig DrivelineConfig::WithComponentElements() const {
  DrivelineConfig c = *this;
  // An actuator's clutch data (a piston's, a dual wedge's) is its clutch's friction: the slip
  // law of MODEL.md §3 (the powertrain's stick_slip), T = μ N R_cp F_n (eq 20).
  for (std::size_t k = 0; k < c.clutches.size(); ++k) {
    const int i = ActuatorOf(static_cast<int>(k));
    if (i < 0) continue;
    const ClutchParams& p = ActuatorClutch(i);
    FrictionLawSpec& f = c.clutches[k].friction;
    f.law = "hybrid";
    f.mu_s = p.mu_s;
    f.mu_k = p.mu_k;
    f.varsigma = p.varsigma;
    c.clutches[k].cgeo = p.N * p.R_cp;
  }
  auto add_J = [&](const std::string& name, double J) {
    for (DrivelineMember& m : c.members)
      if (m.name == name) m.J += J;
  };
  for (const DrivelineEngine& e : engines) add_J(e.member, e.data.J_e);
  for (const DrivelineConverter& cv : converters) add_J(cv.turbine, cv.data.J_t);
  for (const DrivelineVehicle& v : vehicles) {
    add_J(v.member, v.data.J_v);
    DrivelineShaft s;  // eq A.31: T_v = k_v (θ_out − θ_v) + c_v (ω_out − ω_v), −on out, +on v
    s.name = v.name;
    s.a = v.output;
    s.b = v.member;
    s.c = v.data.k_v;
    s.d = v.data.c_v;
    c.shafts.push_back(s);
  }
  return c;
}

}  // namespace wedgeshift
