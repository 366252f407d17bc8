#include "core/common/eigen.h"
#include "core/driveline/driveline_kinematics.h"

#include <Eigen/Dense>

#include "core/common/error.h"
#include "core/common/null_space.h"

namespace wedgeshift {
namespace {

// Rank threshold relative to the largest singular value. Rows have entries O(1..|ratio|).
constexpr double kRankTol = 1e-10;

int Index(const DrivelineConfig& c, const std::string& name) {
  return c.MemberIndex(name, "driveline");
}

// Moore–Penrose pseudo-inverse by complete orthogonal decomposition (least-norm solutions).
Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& B) {
  if (B.rows() == 0 || B.cols() == 0) return Eigen::MatrixXd::Zero(B.cols(), B.rows());
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(B);
  cod.setThreshold(kRankTol);
  return cod.pseudoInverse();
}

}  // namespace

Eigen::RowVectorXd ClutchSlipRow(const DrivelineConfig& config, int k) {
  const DrivelineClutch& c = config.clutches[k];
  Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(static_cast<int>(config.members.size()));
  r(Index(config, c.a)) += 1.0;
  const int b = Index(config, c.b);
  if (b >= 0) r(b) -= 1.0;
  return r;
}

Eigen::MatrixXd GearRows(const DrivelineConfig& config) {
  const int n = static_cast<int>(config.members.size());
  const int rows = static_cast<int>(config.gears.size() + config.planetary_sets.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, n);
  int r = 0;
  for (const DrivelineGear& g : config.gears) {
    A(r, Index(config, g.a)) += 1.0;
    A(r, Index(config, g.b)) -= g.ratio;
    ++r;
  }
  for (const PlanetarySet& p : config.planetary_sets) {
    A(r, Index(config, p.sun)) += 1.0;
    A(r, Index(config, p.ring)) += p.K;
    A(r, Index(config, p.carrier)) -= 1.0 + p.K;
    ++r;
  }
  return A;
}

DrivelineKinematics DrivelineKinematics::Build(const DrivelineConfig& config,
                                               const std::vector<bool>& stuck) {
  DrivelineKinematics k;
  const int n = static_cast<int>(config.members.size());
  const Eigen::MatrixXd Ag = GearRows(config);
  for (int c = 0; c < static_cast<int>(config.clutches.size()); ++c)
    if (stuck[c]) k.stuck_index_.push_back(c);
  const int ns = static_cast<int>(k.stuck_index_.size());
  Eigen::MatrixXd Ac(ns, n);
  for (int i = 0; i < ns; ++i) Ac.row(i) = ClutchSlipRow(config, k.stuck_index_[i]);
  k.A_.resize(Ag.rows() + ns, n);
  k.A_ << Ag, Ac;
  k.G_ = NullSpace(k.A_, n, &k.rank_);

  Eigen::VectorXd J(n);
  for (int i = 0; i < n; ++i) J(i) = config.members[i].J;
  const Eigen::MatrixXd M = J.asDiagonal();
  if (k.G_.cols() == 0) {
    k.P_ = Eigen::MatrixXd::Zero(n, n);
  } else {
    const Eigen::MatrixXd Mr = k.G_.transpose() * M * k.G_;
    Eigen::LLT<Eigen::MatrixXd> llt(Mr);
    if (llt.info() != Eigen::Success)
      throw SimulationError("driveline: a stuck set leaves a motion without inertia");
    k.P_ = k.G_ * llt.solve(k.G_.transpose());
  }
  k.PM_ = k.P_ * M;
  // Aᵀλ = M ω̇ − τ = (M P − I) τ. Least-norm clutch reactions, gear reactions free.
  const Eigen::MatrixXd residual = M * k.P_ - Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd AgT = Ag.transpose();
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  if (Ag.rows() > 0) Q -= AgT * PseudoInverse(AgT);
  // λ_c acts +λ on a, −λ on b (Aᵀλ); the friction-sign torque is T = −λ.
  k.L_ = -(PseudoInverse(Q * Ac.transpose()) * Q * residual);
  return k;
}

}  // namespace wedgeshift
