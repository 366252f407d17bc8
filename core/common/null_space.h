#pragma once
// An orthonormal basis of the null space of a constraint matrix: the gearbox's speed map
// (MODEL.md §5, ω = G q) and the generic driveline's reduced coordinates (issue 25) both come
// from it.
#include <Eigen/Dense>

#include "core/common/eigen.h"

namespace wedgeshift {

// Orthonormal basis of null(A) for A with n columns (n × (n − rank)); the identity when A has
// no rows. Singular values up to 1e-10 × max(1, σ_max) count as zero. The rank in *rank.
// Thread-safe; a basis already computed for the same A (bit for bit) and n is returned from a
// cache (null_space.cc).
Eigen::MatrixXd NullSpace(const Eigen::MatrixXd& A, int n, int* rank = nullptr);

}  // namespace wedgeshift
