#pragma once
// The scalar used for the model's automatic Jacobian: forward-mode AutoDiff with a
// derivative vector of run-time size but fixed capacity, so no heap allocation in the RHS.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "core/common/eigen.h"

namespace wedgeshift {

inline constexpr int kMaxStates = 40;
using DerivVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStates, 1>;
using AD = Eigen::AutoDiffScalar<DerivVector>;

// The scalar of the parametric sensitivities (issue 7): a distinct type, so that the models'
// parameters enter as AutoDiff only here (Par<SensAD>, core/common/parameter_seed.h) while the
// Jacobian's AD keeps them as plain doubles (the plain run's arithmetic, bit for bit).
// Directions: one per parameter, plus one for the event-time terms.
inline constexpr int kMaxSensDirections = 32;
using SensDerivVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSensDirections, 1>;
using SensAD = Eigen::AutoDiffScalar<SensDerivVector>;

}  // namespace wedgeshift
