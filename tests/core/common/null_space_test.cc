// NullSpace (core/common/null_space.h): the basis the gearbox and the driveline reduce with.
#include "core/common/null_space.h"

#include <gtest/gtest.h>

namespace wedgeshift {
namespace {

TEST(NullSpace, OrthonormalBasisOfTheKernelAndItsRank) {
  // A planetary row (1 + K) ω_c − ω_r − K ω_s = 0 (K = 2) and a brake on the ring: one DOF.
  Eigen::MatrixXd A(2, 3);
  A << 3, -1, -2,
       0, 1, 0;
  int rank = -1;
  const Eigen::MatrixXd G = NullSpace(A, 3, &rank);
  EXPECT_EQ(rank, 2);
  ASSERT_EQ(G.rows(), 3);
  ASSERT_EQ(G.cols(), 1);
  EXPECT_LT((A * G).norm(), 1e-14);
  EXPECT_NEAR(G.col(0).norm(), 1.0, 1e-14);
  EXPECT_NEAR(G(0) / G(2), 2.0 / 3.0, 1e-14);  // ω_c = K/(1 + K) ω_s with the ring held
}

TEST(NullSpace, RedundantRowsDoNotCountAndNoRowsLeaveEveryMotion) {
  Eigen::MatrixXd A(3, 3);
  A << 1, -1, 0,
       0, 1, -1,
       1, 0, -1;  // the sum of the first two: rank 2
  int rank = -1;
  const Eigen::MatrixXd G = NullSpace(A, 3, &rank);
  EXPECT_EQ(rank, 2);
  ASSERT_EQ(G.cols(), 1);
  EXPECT_LT((A * G).norm(), 1e-14);
  const Eigen::MatrixXd I = NullSpace(Eigen::MatrixXd(0, 4), 4, &rank);
  EXPECT_EQ(rank, 0);
  EXPECT_TRUE(I.isApprox(Eigen::MatrixXd::Identity(4, 4)));
}

}  // namespace
}  // namespace wedgeshift
