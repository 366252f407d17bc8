#pragma once
// The reduced dynamics of a driveline with a given set of stuck clutches (issue 25), by the
// null space of the active constraint rows as the gearbox does (MODEL.md §5):
//
//   rows A: every gear (ω_a − r ω_b = 0), every planetary set (ω_S + K ω_R − (1+K) ω_C = 0),
//           every stuck clutch (ω_a − ω_b = 0, or ω_a = 0 for a brake);
//   ω = G q with G an orthonormal basis of null(A) (DOF = columns of G);
//   M ω̇ = τ + Aᵀ λ,  A ω̇ = 0   ⇒   ω̇ = P τ,  P = G (Gᵀ M G)⁻¹ Gᵀ.
//
// Reactions. The stuck clutches' torques come from Aᵀλ = M ω̇ − τ. When the rows are dependent
// (an over-constrained stuck set: e.g. three clutches in a loop, or a clutch that locks what
// the gears already lock) λ is not unique. The documented choice: the gears' and planetary
// sets' reactions are whatever they need to be, and among all clutch reactions that balance
// the system the one of least Euclidean norm is taken (the clutches share a redundant
// reaction equally). With Q = I − A_gᵀ (A_gᵀ)⁺, the projector that removes what the gear rows
// can carry: T_c = −(Q A_cᵀ)⁺ Q (M P − I) τ (T in the friction sign: −T on a, +T on b). So a
// stuck set is never an error.
#include <vector>

#include "core/common/eigen.h"
#include "core/driveline/driveline_spec.h"

namespace wedgeshift {

class DrivelineKinematics {
 public:
  // `stuck[k]` for every clutch k of `config` (spec order). The config must be validated.
  static DrivelineKinematics Build(const DrivelineConfig& config, const std::vector<bool>& stuck);

  int dof() const { return static_cast<int>(G_.cols()); }
  int num_rows() const { return static_cast<int>(A_.rows()); }
  int rank() const { return rank_; }
  // Rows that add no constraint (num_rows − rank): > 0 for an over-constrained stuck set.
  int redundant_rows() const { return num_rows() - rank_; }
  const Eigen::MatrixXd& speed_map() const { return G_; }       // ω = G q (n × dof)
  const Eigen::MatrixXd& acceleration_map() const { return P_; } // ω̇ = P τ (n × n)
  // T_stuck = reaction_map · τ: the friction-sign torque of every stuck clutch, in the order
  // of stuck_clutches() (k × n).
  const Eigen::MatrixXd& reaction_map() const { return L_; }
  const std::vector<int>& stuck_clutches() const { return stuck_index_; }
  // ω projected onto the constraints, keeping the generalized momentum Gᵀ M ω (a lock
  // conserves angular momentum): ω ← P M ω (n × n).
  const Eigen::MatrixXd& projection() const { return PM_; }
  // The constraint rows (gear rows first, then the stuck clutches in stuck_clutches() order).
  const Eigen::MatrixXd& rows() const { return A_; }

 private:
  Eigen::MatrixXd A_, G_, P_, L_, PM_;
  std::vector<int> stuck_index_;
  int rank_ = 0;
};

// Slip row of clutch k: slip = row · ω (e_a − e_b, or e_a for a brake).
Eigen::RowVectorXd ClutchSlipRow(const DrivelineConfig& config, int k);
// The always-active rows of the gears and planetary sets.
Eigen::MatrixXd GearRows(const DrivelineConfig& config);

}  // namespace wedgeshift
