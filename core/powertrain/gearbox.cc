#include "core/common/eigen.h"
#include "core/powertrain/gearbox.h"

#include "core/common/null_space.h"
#include "core/common/parameter_path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace wedgeshift {
namespace {

// Rank / null-space tolerance relative to the largest singular value of the constraint
// matrix. Entries are O(1..6) (K ≤ 5), so a genuine singular value is far above this.
constexpr double kRankTol = 1e-10;
// Entries of G below this (relative to its largest) are round-off of exact zeros: snap them
// so that the slip rows of locked clutches are exactly zero.
constexpr double kSnapTol = 1e-12;

// "<file>: key" at a file's root, "<file>: a.key" deeper (core/common/parameter_path.h); a
// bare key path ("gearbox", from Build()) just gets ".key". A file's root may be shown as
// "<file> (for powertrain.gearbox)" (io/yaml_archive.h).
std::string Key(const std::string& where, const std::string& sub) {
  if (where.empty()) return sub;
  const auto ends = [&](const char* tail) {
    const std::string t(tail);
    return where.size() > t.size() && where.compare(where.size() - t.size(), t.size(), t) == 0;
  };
  const bool file_root = ends(".yaml") || ends(".yml") || where.find(' ') != std::string::npos;
  return file_root || where.find(": ") != std::string::npos ? FieldWhere(where, sub)
                                                             : where + "." + sub;
}

GearAnalysis AnalyzeValidGear(const GearboxSpec& spec, const GearSpec& gear);

std::string Indexed(const std::string& where, const char* list, std::size_t i) {
  return Key(where, std::string(list) + "[" + std::to_string(i) + "]");
}

template <class Range, class NameOf>
std::string JoinNames(const Range& items, NameOf name_of) {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += ", ";
    out += name_of(item);
  }
  return out;
}

std::string MemberList(const GearboxSpec& spec) {
  return JoinNames(spec.members, [](const GearboxMember& m) { return m.name; });
}
std::string ClutchList(const GearboxSpec& spec) {
  return JoinNames(spec.clutches, [](const ClutchSpec& c) { return c.name; });
}
std::string LockedSet(const std::vector<std::string>& locked) {
  return "{" + JoinNames(locked, [](const std::string& s) { return s; }) + "}";
}

int FindMember(const GearboxSpec& spec, const std::string& name) {
  for (std::size_t i = 0; i < spec.members.size(); ++i)
    if (spec.members[i].name == name) return static_cast<int>(i);
  return -1;
}
int FindClutch(const GearboxSpec& spec, const std::string& name) {
  for (std::size_t i = 0; i < spec.clutches.size(); ++i)
    if (spec.clutches[i].name == name) return static_cast<int>(i);
  return -1;
}

void RequireMember(const GearboxSpec& spec, const std::string& key, const std::string& name) {
  if (FindMember(spec, name) < 0)
    throw InputError(key + ": unknown member '" + name + "' (members: " + MemberList(spec) + ")");
}

void RequireName(const std::string& key, const std::string& name) {
  if (name.empty()) throw InputError(key + ": empty name; give a non-empty name");
}

// Throws if two items share a name; `list` is the YAML key of the list.
template <class Item>
void RequireUniqueNames(const std::vector<Item>& items, const std::string& where,
                        const char* list, const char* what) {
  for (std::size_t i = 0; i < items.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (items[i].name == items[j].name)
        throw InputError(Indexed(where, list, i) + ".name: duplicate " + what + " name '" +
                         items[i].name + "' (also " + list + "[" + std::to_string(j) +
                         "]); names must be unique");
}

// Constraint rows A ω = 0 (members in spec order): planetary kinematics (MODEL.md §5),
// fixed links (A.14), then the locked clutches in `locked` order. Rows of the locked clutches
// are returned in *clutch_rows so their multipliers can be read off (AnalyzeGear).
Eigen::MatrixXd ConstraintMatrix(const GearboxSpec& spec, const std::vector<int>& locked,
                                 std::vector<int>* clutch_rows) {
  const int n = static_cast<int>(spec.members.size());
  const int rows =
      static_cast<int>(spec.sets.size() + spec.fixed_links.size() + locked.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, n);
  int r = 0;
  for (const PlanetarySet& s : spec.sets) {
    // ω_S + K ω_R − (1+K) ω_C = 0 (single pinion).
    A(r, FindMember(spec, s.sun)) += 1.0;
    A(r, FindMember(spec, s.ring)) += s.K;
    A(r, FindMember(spec, s.carrier)) += -(1.0 + s.K);
    ++r;
  }
  for (const FixedLink& l : spec.fixed_links) {
    A(r, FindMember(spec, l.a)) += 1.0;
    A(r, FindMember(spec, l.b)) -= 1.0;
    ++r;
  }
  if (clutch_rows) clutch_rows->clear();
  for (int k : locked) {
    const ClutchSpec& c = spec.clutches[k];
    // Row = ∂slip/∂ω, so its multiplier is the torque the clutch puts on member a.
    A(r, FindMember(spec, c.a)) += 1.0;
    if (!c.is_brake()) A(r, FindMember(spec, c.b)) -= 1.0;
    if (clutch_rows) clutch_rows->push_back(r);
    ++r;
  }
  return A;
}

void Snap(Eigen::MatrixXd* M) {
  const double scale = std::max(1.0, M->cwiseAbs().maxCoeff());
  for (int i = 0; i < M->rows(); ++i)
    for (int j = 0; j < M->cols(); ++j)
      if (std::abs((*M)(i, j)) < kSnapTol * scale) (*M)(i, j) = 0.0;
}

std::vector<int> ResolveLocked(const GearboxSpec& spec, const std::vector<std::string>& locked,
                               const std::string& what) {
  std::vector<int> idx;
  for (std::size_t i = 0; i < locked.size(); ++i) {
    const int k = FindClutch(spec, locked[i]);
    if (k < 0)
      throw InputError(what + ": unknown clutch '" + locked[i] + "' (clutches: " +
                       ClutchList(spec) + ")");
    for (std::size_t j = 0; j < i; ++j)
      if (locked[j] == locked[i])
        throw InputError(what + ": clutch '" + locked[i] + "' is listed twice");
    idx.push_back(k);
  }
  return idx;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Validation

void GearboxMember::Validate(const std::string& where) const {
  RequireName(Key(where, "name"), name);
  if (name == kCaseMember)
    throw InputError(Key(where, "name") + ": 'case' is reserved for the transmission case "
                     "(a clutch with b: case is a brake); rename the member");
  if (!(J >= 0.0 && J <= 10.0))
    throw InputError(Key(where, "J_kgm2") + ": " + std::to_string(J) +
                     " outside [0, 10] kg·m²");
}

void PlanetarySet::Validate(const std::string& where) const {
  RequireName(Key(where, "name"), name);
  if (!(K >= 1.2 && K <= 5.0))
    throw InputError(Key(where, "K") + ": " + std::to_string(K) +
                     " outside [1.2, 5] (ring/sun teeth ratio of a simple planetary set)");
  RequireName(Key(where, "sun"), sun);
  RequireName(Key(where, "ring"), ring);
  RequireName(Key(where, "carrier"), carrier);
  if (sun == ring || sun == carrier || ring == carrier)
    throw InputError(Key(where, "sun") + "/ring/carrier: '" + sun + "', '" + ring + "', '" +
                     carrier + "' must be three different members (use fixed_links to join "
                     "members of different sets)");
}

void FixedLink::Validate(const std::string& where) const {
  RequireName(Key(where, "a"), a);
  RequireName(Key(where, "b"), b);
  if (a == b) throw InputError(Key(where, "b") + ": links member '" + a + "' to itself");
  if (a == kCaseMember || b == kCaseMember)
    throw InputError(Key(where, a == kCaseMember ? "a" : "b") +
                     ": a fixed link joins two members; to hold a member use a clutch with "
                     "b: case (a brake)");
}

void ClutchSpec::Validate(const std::string& where) const {
  RequireName(Key(where, "name"), name);
  RequireName(Key(where, "a"), a);
  RequireName(Key(where, "b"), b);
  if (a == kCaseMember)
    throw InputError(Key(where, "a") + ": side a must be a member; put 'case' in b for a brake");
  if (a == b) throw InputError(Key(where, "b") + ": clutch joins member '" + a + "' to itself");
}

void GearSpec::Validate(const std::string& where) const {
  RequireName(Key(where, "name"), name);
  for (std::size_t i = 0; i < locked.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (locked[i] == locked[j])
        throw InputError(Key(where, "locked") + ": clutch '" + locked[i] + "' is listed twice");
}

void GearboxSpec::Validate(const std::string& where) const {
  if (members.empty()) throw InputError(Key(where, "members") + ": no members; list at least two");
  for (std::size_t i = 0; i < members.size(); ++i) members[i].Validate(Indexed(where, "members", i));
  RequireUniqueNames(members, where, "members", "member");
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const std::string w = Indexed(where, "planetary_sets", i);
    sets[i].Validate(w);
    RequireMember(*this, w + ".sun", sets[i].sun);
    RequireMember(*this, w + ".ring", sets[i].ring);
    RequireMember(*this, w + ".carrier", sets[i].carrier);
  }
  RequireUniqueNames(sets, where, "planetary_sets", "planetary set");
  for (std::size_t i = 0; i < fixed_links.size(); ++i) {
    const std::string w = Indexed(where, "fixed_links", i);
    fixed_links[i].Validate(w);
    RequireMember(*this, w + ".a", fixed_links[i].a);
    RequireMember(*this, w + ".b", fixed_links[i].b);
  }
  for (std::size_t i = 0; i < clutches.size(); ++i) {
    const std::string w = Indexed(where, "clutches", i);
    clutches[i].Validate(w);
    RequireMember(*this, w + ".a", clutches[i].a);
    if (!clutches[i].is_brake()) RequireMember(*this, w + ".b", clutches[i].b);
  }
  RequireUniqueNames(clutches, where, "clutches", "clutch");
  for (std::size_t i = 0; i < gears.size(); ++i) {
    const std::string w = Indexed(where, "gears", i);
    gears[i].Validate(w);
    for (std::size_t j = 0; j < gears[i].locked.size(); ++j)
      if (FindClutch(*this, gears[i].locked[j]) < 0)
        throw InputError(w + ".locked[" + std::to_string(j) + "]: unknown clutch '" +
                         gears[i].locked[j] + "' (clutches: " + ClutchList(*this) + ")");
  }
  RequireUniqueNames(gears, where, "gears", "gear");
  RequireName(Key(where, "input_member"), input);
  RequireName(Key(where, "output_member"), output);
  RequireMember(*this, Key(where, "input_member"), input);
  RequireMember(*this, Key(where, "output_member"), output);
  if (input == output)
    throw InputError(Key(where, "output_member") + ": '" + output +
                     "' is also the input member; input and output must differ");
  // Every gear must be a gear (DOF 1, a unique output torque), also those a run does not
  // use: a gearbox file is data for every shift an optimiser or a study may pick.
  for (std::size_t i = 0; i < gears.size(); ++i) {
    try {
      (void)AnalyzeValidGear(*this, gears[i]);
    } catch (const InputError& e) {
      throw InputError(Key(where, "gears[" + std::to_string(i) + "].locked") + ": " + e.what());
    }
  }
}

int MemberIndex(const GearboxSpec& spec, const std::string& name) {
  const int i = FindMember(spec, name);
  if (i < 0) throw InputError("unknown member '" + name + "' (members: " + MemberList(spec) + ")");
  return i;
}

int ClutchIndex(const GearboxSpec& spec, const std::string& name) {
  const int i = FindClutch(spec, name);
  if (i < 0) throw InputError("unknown clutch '" + name + "' (clutches: " + ClutchList(spec) + ")");
  return i;
}

const GearSpec& FindGear(const GearboxSpec& spec, const std::string& name) {
  for (const GearSpec& g : spec.gears)
    if (g.name == name) return g;
  throw InputError("unknown gear '" + name + "' (gears: " +
                   JoinNames(spec.gears, [](const GearSpec& g) { return g.name; }) + ")");
}

// ---------------------------------------------------------------------------------------------
// Kinematics

GearboxKinematics GearboxKinematics::Build(const GearboxSpec& spec,
                                           const std::vector<std::string>& locked) {
  spec.Validate("gearbox");
  return BuildUnchecked(spec, locked);
}

GearboxKinematics GearboxKinematics::BuildUnchecked(const GearboxSpec& spec,
                                                    const std::vector<std::string>& locked) {
  const std::string what = "gearbox with locked " + LockedSet(locked);
  const std::vector<int> locked_idx = ResolveLocked(spec, locked, what);
  const int n = static_cast<int>(spec.members.size());
  const int in = FindMember(spec, spec.input), out = FindMember(spec, spec.output);

  const Eigen::MatrixXd A = ConstraintMatrix(spec, locked_idx, nullptr);
  const Eigen::MatrixXd N = NullSpace(A, n);
  const int dof = static_cast<int>(N.cols());

  if (dof == 0)
    throw InputError(what + ": over-constrained (DOF 0): nothing can turn; a gear leaves "
                     "DOF 1 and a shift DOF 2, so lock fewer clutches");
  // N is orthonormal, so a row norm below the tolerance means that member is held.
  const double tol = 1e-9;
  if (N.row(in).norm() < tol || N.row(out).norm() < tol)
    throw InputError(what + ": over-constrained (DOF " + std::to_string(dof) + "): the " +
                     (N.row(in).norm() < tol ? "input member '" + spec.input
                                             : "output member '" + spec.output) +
                     "' is held at zero speed (tie-up); lock fewer clutches");
  if (dof > 2)
    throw InputError(what + ": under-constrained (DOF " + std::to_string(dof) +
                     "): at most DOF 2 (a shift) is supported, DOF 1 is a gear; lock more "
                     "clutches");

  GearboxKinematics k;
  k.locked_ = locked;
  k.input_ = in;
  k.output_ = out;
  k.coordinate_indices_ = {in};
  if (dof == 1) {
    k.G_ = N / N(in, 0);
  } else {
    // q1: the output if independent of the input, else the first such member (spec order).
    std::vector<int> candidates = {out};
    for (int m = 0; m < n; ++m)
      if (m != in && m != out) candidates.push_back(m);
    int chosen = -1;
    Eigen::Matrix2d P;
    for (int m : candidates) {
      P.row(0) = N.row(in);
      P.row(1) = N.row(m);
      if (std::abs(P.determinant()) > tol * N.row(in).norm() * N.row(m).norm() &&
          N.row(m).norm() > tol) {
        chosen = m;
        break;
      }
    }
    // Rank N = 2 and row `in` is non-zero, so some other row is independent of it.
    if (chosen < 0) throw std::logic_error("GearboxKinematics: no second coordinate found");
    k.coordinate_indices_.push_back(chosen);
    k.G_ = N * P.inverse();
  }
  Snap(&k.G_);
  // The coordinate rows are the identity by construction; make them exact.
  for (int c = 0; c < dof; ++c) {
    k.G_.row(k.coordinate_indices_[c]).setZero();
    k.G_(k.coordinate_indices_[c], c) = 1.0;
  }
  for (int idx : k.coordinate_indices_) k.coordinate_members_.push_back(spec.members[idx].name);

  const int nc = static_cast<int>(spec.clutches.size());
  k.S_ = Eigen::MatrixXd::Zero(nc, dof);
  for (int c = 0; c < nc; ++c) {
    k.S_.row(c) = k.G_.row(FindMember(spec, spec.clutches[c].a));
    if (!spec.clutches[c].is_brake()) k.S_.row(c) -= k.G_.row(FindMember(spec, spec.clutches[c].b));
  }
  Snap(&k.S_);

  k.J_.resize(n);
  for (int m = 0; m < n; ++m) k.J_(m) = spec.members[m].J;

  // Every free motion must carry inertia: unit placeholders stand for the turbine (input) and
  // the vehicle (output), which the powertrain adds; the rest must come from member J.
  Eigen::VectorXd Jp = k.J_;
  Jp(in) += 1.0;
  Jp(out) += 1.0;
  const Eigen::MatrixXd Mp = k.G_.transpose() * Jp.asDiagonal() * k.G_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Mp);
  const double lmax = eig.eigenvalues().maxCoeff(), lmin = eig.eigenvalues().minCoeff();
  if (!(lmin > kRankTol * lmax)) {
    const Eigen::VectorXd w = k.G_ * eig.eigenvectors().col(0);
    std::string moving;
    for (int m = 0; m < n; ++m)
      if (std::abs(w(m)) > 1e-9 * w.cwiseAbs().maxCoeff()) {
        if (!moving.empty()) moving += ", ";
        moving += spec.members[m].name;
      }
    throw InputError(what + ": under-constrained (DOF " + std::to_string(dof) +
                     "): a free motion with input and output at rest moves only massless "
                     "members (" + moving + "); give one of them J_kgm2 > 0 or lock a clutch");
  }
  return k;
}

Eigen::MatrixXd GearboxKinematics::member_inertia() const {
  return G_.transpose() * J_.asDiagonal() * G_;
}

Eigen::VectorXd GearboxKinematics::MemberTorqueForce(int member, double tau) const {
  if (member < 0 || member >= G_.rows())
    throw std::out_of_range("GearboxKinematics::MemberTorqueForce: member index out of range");
  return G_.row(member).transpose() * tau;
}

Eigen::VectorXd GearboxKinematics::ClutchTorqueForce(int clutch, double T) const {
  if (clutch < 0 || clutch >= S_.rows())
    throw std::out_of_range("GearboxKinematics::ClutchTorqueForce: clutch index out of range");
  return -S_.row(clutch).transpose() * T;
}

// ---------------------------------------------------------------------------------------------
// Static analysis of a gear

GearAnalysis AnalyzeGear(const GearboxSpec& spec, const GearSpec& gear) {
  spec.Validate("gearbox");
  return AnalyzeValidGear(spec, gear);
}

GearAnalysis AnalyzeGearOfValidSpec(const GearboxSpec& spec, const GearSpec& gear) {
  return AnalyzeValidGear(spec, gear);
}

namespace {
GearAnalysis AnalyzeValidGear(const GearboxSpec& spec, const GearSpec& gear) {
  const std::string what = "gear '" + gear.name + "'";
  GearboxKinematics kin;
  try {
    kin = GearboxKinematics::BuildUnchecked(spec, gear.locked);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
  if (kin.dof() != 1)
    throw InputError(what + ": locked " + LockedSet(gear.locked) + " leaves DOF " +
                     std::to_string(kin.dof()) + "; a gear must leave DOF 1");

  GearAnalysis r;
  r.gear = gear.name;
  const double w_out = kin.output_row()(0);  // per unit ω_in; non-zero (Build checked)
  r.ratio = 1.0 / w_out;
  const Eigen::MatrixXd& S = kin.clutch_slip_map();
  for (int c = 0; c < S.rows(); ++c) r.slip_per_input_speed.push_back(S(c, 0));

  // Equilibrium of the massless members with multipliers: τ_ext + Aᵀλ = 0, τ_ext = T_in on
  // the input, −T_out on the output; T_in = 1. Unknowns x = [λ; T_out]. With independent
  // constraint rows the system is square; with redundant rows (e.g. a clutch locked in
  // parallel with a fixed link) λ is not unique and the minimum-norm split is returned,
  // while T_out is unique whenever DOF = 1.
  const std::vector<int> locked_idx = ResolveLocked(spec, gear.locked, what);
  std::vector<int> rows;
  const Eigen::MatrixXd A = ConstraintMatrix(spec, locked_idx, &rows);
  const int n = static_cast<int>(spec.members.size());
  const int m = static_cast<int>(A.rows());
  const int in = FindMember(spec, spec.input), out = FindMember(spec, spec.output);
  Eigen::MatrixXd B(n, m + 1);
  B.leftCols(m) = A.transpose();
  B.col(m).setZero();
  B(out, m) = -1.0;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  rhs(in) = -1.0;
  const Eigen::VectorXd x = B.completeOrthogonalDecomposition().solve(rhs);
  if (!((B * x - rhs).norm() < 1e-9 * std::max(1.0, x.norm())))
    throw InputError(what + ": no static equilibrium for locked " + LockedSet(gear.locked));
  for (int row : rows) r.locked_torque_per_input_torque.push_back(x(row));
  r.output_torque_per_input_torque = x(m);
  return r;
}
}  // namespace

std::vector<GearAnalysis> AnalyzeAllGears(const GearboxSpec& spec) {
  spec.Validate("gearbox");
  std::vector<GearAnalysis> out;
  for (const GearSpec& g : spec.gears) out.push_back(AnalyzeValidGear(spec, g));
  return out;
}

}  // namespace wedgeshift
