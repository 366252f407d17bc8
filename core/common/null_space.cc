#include "core/common/eigen.h"
#include "core/common/null_space.h"

#include <algorithm>

#include <Eigen/SVD>

namespace wedgeshift {

Eigen::MatrixXd NullSpace(const Eigen::MatrixXd& A, int n, int* rank) {
  constexpr double kRankTol = 1e-10;
  int r = 0;
  if (A.rows() > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    const Eigen::VectorXd& sv = svd.singularValues();
    const double tol = kRankTol * std::max(1.0, sv.size() > 0 ? sv(0) : 0.0);
    for (int i = 0; i < sv.size(); ++i)
      if (sv(i) > tol) ++r;
    if (rank) *rank = r;
    return svd.matrixV().rightCols(n - r);
  }
  if (rank) *rank = 0;
  return Eigen::MatrixXd::Identity(n, n);
}

}  // namespace wedgeshift
