#pragma once
// The generic gearbox of MODEL.md §5: members (shafts), simple single-pinion planetary sets,
// fixed links, clutches and brakes, all as data. The locked clutches pick the constraint rows
// A ω = 0; the null space of A gives the free speeds (ω_members = G q), the slip map, the
// reduced inertia and, by virtual work (the transposes), every torque map, so kinematics and
// torques can never disagree (MODEL.md §5: the printed A.13 contradicts A.7). Nothing of the
// paper's per-shift matrices A–D (eqs A.9–A.28) is hard-coded; they are what Build() derives.
#include <string>
#include <vector>

#include "core/common/eigen.h"
#include "core/common/error.h"
#include "core/common/field.h"

namespace wedgeshift {

// Name a clutch's `b` uses for the transmission case: the clutch is then a brake.
inline constexpr const char* kCaseMember = "case";

// A rotating member (sun, ring, carrier or shaft). The paper's members are massless (A.7).
struct GearboxMember {
  std::string name;
  double J = 0.0;  // kg·m², inertia about the axis

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "member name (MODEL.md §5 table: S1, R1, C1, ...)"});
    a->Visit(Quantity{"J_kgm2", &J, kUnit, 0.0, 10.0,
                      "member inertia; the paper's members are massless (Appendix A.7)",
                      /*required=*/false});
  }
  void Validate(const std::string& where) const;
};

// One simple (single-pinion) planetary set: ω_S + K ω_R − (1+K) ω_C = 0 (MODEL.md §5; the
// printed A.13 is the double-pinion form). Torques T_S : T_R : T_C = 1 : K : −(1+K) follow by
// virtual work.
struct PlanetarySet {
  std::string name;
  double K = 2.0;  // ring teeth / sun teeth
  std::string sun, ring, carrier;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "planetary set name"});
    a->Visit(Quantity{"K", &K, kUnit, 1.2, 5.0,
                      "ring/sun teeth ratio K_i (MODEL.md §5; 6T40: 2.2422, 2.1701, 2.9370)"});
    a->Visit(Text{"sun", &sun, "member that is this set's sun gear"});
    a->Visit(Text{"ring", &ring, "member that is this set's ring gear"});
    a->Visit(Text{"carrier", &carrier, "member that is this set's carrier"});
  }
  void Validate(const std::string& where) const;
};

// Two members that are one shaft: ω_a = ω_b (A.14: R3–C1, C3–R2, C2–R1).
struct FixedLink {
  std::string a, b;

  template <class Archive>
  void Serialize(Archive* ar) {
    ar->Visit(Text{"a", &a, "first member of the rigid link"});
    ar->Visit(Text{"b", &b, "second member of the rigid link"});
  }
  void Validate(const std::string& where) const;
};

// A friction clutch between members a and b, or a brake (b == "case") holding a.
// Slip = ω_a − ω_b (ω_b = 0 for a brake). Friction torque T (same sign as slip) acts −T on a
// and +T on b, so the dissipated power T·slip ≥ 0.
struct ClutchSpec {
  std::string name, a, b;

  template <class Archive>
  void Serialize(Archive* ar) {
    ar->Visit(Text{"name", &name, "clutch name (C1234, CB1R, CB26, C35R, C456)"});
    ar->Visit(Text{"a", &a, "member on side a; slip = ω_a − ω_b"});
    ar->Visit(Text{"b", &b, "member on side b, or 'case' for a brake (ω_b = 0)"});
  }
  void Validate(const std::string& where) const;
  bool is_brake() const { return b == kCaseMember; }
};

// A gear: the clutches locked in it (two each in the 6T40, MODEL.md §5).
struct GearSpec {
  std::string name;
  std::vector<std::string> locked;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "gear name (1..6, R)"});
    a->Visit(TextList{"locked", &locked, "clutches locked in this gear (MODEL.md §5)"});
  }
  void Validate(const std::string& where) const;
};

struct GearboxSpec {
  std::vector<GearboxMember> members;
  std::vector<PlanetarySet> sets;
  std::vector<FixedLink> fixed_links;
  std::vector<ClutchSpec> clutches;
  std::vector<GearSpec> gears;
  std::string input, output;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NestedList<GearboxMember>{"members", &members, "rotating members (MODEL.md §5)"});
    a->Visit(NestedList<PlanetarySet>{"planetary_sets", &sets,
                                      "simple planetary sets (MODEL.md §5, A.7)"});
    a->Visit(NestedList<FixedLink>{"fixed_links", &fixed_links,
                                   "members that are one shaft (A.14)", /*required=*/false});
    a->Visit(NestedList<ClutchSpec>{"clutches", &clutches, "clutches and brakes (MODEL.md §5)"});
    a->Visit(NestedList<GearSpec>{"gears", &gears, "locked clutches of each gear (MODEL.md §5)"});
    a->Visit(Text{"input_member", &input, "member driven by the turbine (6T40: S2)"});
    a->Visit(Text{"output_member", &output, "member driving the output shaft (6T40: C1)"});
  }
  // Unique names (members, sets, clutches, gears); every referenced member and clutch
  // exists; no member named 'case'; every gear leaves DOF 1 with a static equilibrium
  // (AnalyzeGear), the gears a run does not use too, the error naming gears[i].locked.
  void Validate(const std::string& where) const;
};

// Index of a member / clutch by name; throws InputError listing the names.
int MemberIndex(const GearboxSpec& spec, const std::string& name);
int ClutchIndex(const GearboxSpec& spec, const std::string& name);
const GearSpec& FindGear(const GearboxSpec& spec, const std::string& name);

// Kinematics and torque maps of the gearbox with a given set of rigidly locked clutches.
class GearboxKinematics {
 public:
  // Validates the spec. Throws InputError: unknown clutch; over-constrained (DOF 0, or the
  // input or output member held at zero speed); under-constrained (DOF > 2, or a free motion
  // with no inertia: Gᵀ(diag J + unit inertia at input and output)G not positive definite).
  // Messages name the locked set and the DOF.
  static GearboxKinematics Build(const GearboxSpec& spec, const std::vector<std::string>& locked);
  // The same without spec.Validate(): for a spec already validated (Validate itself analyses
  // every gear with it).
  static GearboxKinematics BuildUnchecked(const GearboxSpec& spec,
                                          const std::vector<std::string>& locked);

  int dof() const { return static_cast<int>(G_.cols()); }  // 1 or 2
  const std::vector<std::string>& locked() const { return locked_; }
  // Generalized coordinates q are member speeds: q0 = ω_input; for DOF 2, q1 = ω_output if it
  // is independent of ω_input, else the first member (spec order) that is.
  const std::vector<std::string>& coordinate_members() const { return coordinate_members_; }
  const std::vector<int>& coordinate_member_indices() const { return coordinate_indices_; }
  // ω_members = G q, (n_members × dof), members in spec order.
  const Eigen::MatrixXd& member_speed_map() const { return G_; }
  Eigen::RowVectorXd input_row() const { return G_.row(input_); }    // ω_in = row · q
  Eigen::RowVectorXd output_row() const { return G_.row(output_); }  // ω_out = row · q
  // Slip of every clutch (spec order) = S q, (n_clutches × dof); rows of locked clutches are 0.
  const Eigen::MatrixXd& clutch_slip_map() const { return S_; }
  // Gᵀ diag(J_members) G: kinetic energy ½ qᵀ M q of the members (turbine/vehicle not included).
  Eigen::MatrixXd member_inertia() const;
  // Generalized force of a torque tau applied on member m: G.row(m)ᵀ tau (virtual work).
  Eigen::VectorXd MemberTorqueForce(int member, double tau) const;
  // Generalized force of friction torque T_k of clutch k (sign of slip; −T_k on a, +T_k on b):
  // −S.row(k)ᵀ T_k, so the power qᵀ·force = −T_k·slip_k ≤ 0 when T_k has the slip's sign.
  Eigen::VectorXd ClutchTorqueForce(int clutch, double T) const;

 private:
  std::vector<std::string> locked_;
  std::vector<std::string> coordinate_members_;
  std::vector<int> coordinate_indices_;
  Eigen::MatrixXd G_, S_;
  Eigen::VectorXd J_;
  int input_ = 0, output_ = 0;
};

// Static analysis of one gear (DOF 1, massless members: member J are ignored).
struct GearAnalysis {
  std::string gear;
  double ratio = 0.0;                          // ω_in / ω_out
  std::vector<double> slip_per_input_speed;    // every clutch (spec order): slip / ω_in
  // Each locked clutch (in the gear's `locked` order): torque it puts on its member a per unit
  // input torque (Lagrange multiplier of its constraint row ω_a − ω_b = 0).
  std::vector<double> locked_torque_per_input_torque;
  double output_torque_per_input_torque = 0.0;  // = ratio (power balance)
};

// Throws InputError if the gear does not leave exactly one DOF, or its equilibrium has no
// unique output torque.
GearAnalysis AnalyzeGear(const GearboxSpec& spec, const GearSpec& gear);
// The same for a spec that has already passed GearboxSpec::Validate (a model's, which
// GearboxKinematics::Build validated): AnalyzeGear validates the whole spec first, which
// analyses every gear, and a run's shift metrics ask for two ratios (issue 24: twice 12 gears
// per simulation).
GearAnalysis AnalyzeGearOfValidSpec(const GearboxSpec& spec, const GearSpec& gear);
std::vector<GearAnalysis> AnalyzeAllGears(const GearboxSpec& spec);

}  // namespace wedgeshift
