// The compiled dense matrix and LU (core/sim/dense_linear_solver.h) against the library's
// SUNDenseMatrix / SUNLinSol_Dense: on random matrices of the sizes the simulator uses (10–30
// unknowns, and 1), with ties and zeros that exercise the pivot choice and the skipped updates,
// the factors, the pivots and the solutions must be bit-identical; every matrix operation CVLS
// calls likewise; a singular matrix is the same recoverable failure; the solution solves A x = b.
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/sim/dense_linear_solver.h"

namespace wedgeshift {
namespace {

class DenseSolver : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override { ASSERT_EQ(SUNContext_Create(nullptr, &ctx_), 0); }
  void TearDown() override { SUNContext_Free(&ctx_); }
  // A Newton-like matrix: I − γJ with J spanning many decades, a few exact zeros (skipped
  // updates, off the diagonal) and a negated row (pivot ties: the first largest must win).
  void Fill(SUNMatrix A, unsigned seed) {
    const int n = static_cast<int>(SM_ROWS_D(A));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        double v = u(rng) * std::pow(10.0, 4.0 * u(rng));
        if (i != j && (i * 7 + j * 3) % 5 == 0) v = 0.0;
        SM_ELEMENT_D(A, i, j) = v;
      }
    if (n > 3)
      for (int j = 0; j < n; ++j) SM_ELEMENT_D(A, 2, j) = SM_ELEMENT_D(A, 1, j) * -1.0;
    if (n > 3) SM_ELEMENT_D(A, 2, 0) += 1.0;  // keep it regular
  }
  SUNContext ctx_ = nullptr;
};

bool SameBits(const double* a, const double* b, int n) {
  return std::memcmp(a, b, sizeof(double) * n) == 0;
}

TEST_P(DenseSolver, FactorsPivotsAndSolutionsAreTheLibrarysBitForBit) {
  const int n = GetParam();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SUNMatrix A_lib = SUNDenseMatrix(n, n, ctx_);
    SUNMatrix A_our = NewCompiledDenseMatrix(n, n, ctx_);
    N_Vector x_lib = N_VNew_Serial(n, ctx_), x_our = N_VNew_Serial(n, ctx_);
    N_Vector b = N_VNew_Serial(n, ctx_);
    SUNLinearSolver S_lib = SUNLinSol_Dense(x_lib, A_lib, ctx_);
    SUNLinearSolver S_our = NewCompiledDenseSolver(x_our, A_our, ctx_);
    ASSERT_NE(S_our, nullptr);
    Fill(A_lib, seed);
    Fill(A_our, seed);
    std::vector<double> A0(SM_DATA_D(A_lib), SM_DATA_D(A_lib) + n * n);
    std::mt19937 rng(seed + 100);
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    for (int i = 0; i < n; ++i) NV_Ith_S(b, i) = u(rng);
    ASSERT_EQ(SUNLinSolSetup(S_lib, A_lib), SUNLS_SUCCESS);
    ASSERT_EQ(SUNLinSolSetup(S_our, A_our), SUNLS_SUCCESS);
    EXPECT_TRUE(SameBits(SM_DATA_D(A_lib), SM_DATA_D(A_our), n * n)) << "n " << n << " seed " << seed;
    const auto* p_lib = static_cast<SUNLinearSolverContent_Dense>(S_lib->content)->pivots;
    const auto* p_our = static_cast<SUNLinearSolverContent_Dense>(S_our->content)->pivots;
    for (int k = 0; k < n; ++k) EXPECT_EQ(p_lib[k], p_our[k]) << "pivot " << k;
    ASSERT_EQ(SUNLinSolSolve(S_lib, A_lib, x_lib, b, 0.0), SUNLS_SUCCESS);
    ASSERT_EQ(SUNLinSolSolve(S_our, A_our, x_our, b, 0.0), SUNLS_SUCCESS);
    EXPECT_TRUE(SameBits(NV_DATA_S(x_lib), NV_DATA_S(x_our), n)) << "n " << n << " seed " << seed;
    // And it is a solution: the residual of A x = b, relative to |A| |x| + |b|.
    for (int i = 0; i < n; ++i) {
      double r = -NV_Ith_S(b, i), scale = std::abs(NV_Ith_S(b, i));
      for (int j = 0; j < n; ++j) {
        r += A0[j * n + i] * NV_Ith_S(x_our, j);
        scale += std::abs(A0[j * n + i] * NV_Ith_S(x_our, j));
      }
      EXPECT_LE(std::abs(r), 1e-10 * scale) << "row " << i;
    }
    SUNLinSolFree(S_lib);
    SUNLinSolFree(S_our);
    N_VDestroy(x_lib);
    N_VDestroy(x_our);
    N_VDestroy(b);
    SUNMatDestroy(A_lib);
    SUNMatDestroy(A_our);
  }
}

TEST_P(DenseSolver, MatrixOperationsAreTheLibrarysBitForBit) {
  const int n = GetParam();
  SUNMatrix A_lib = SUNDenseMatrix(n, n, ctx_), A_our = NewCompiledDenseMatrix(n, n, ctx_);
  Fill(A_lib, 3);
  Fill(A_our, 3);
  // The clone (CVLS's saved Jacobian) carries the compiled operations.
  SUNMatrix C_lib = SUNMatClone(A_lib), C_our = SUNMatClone(A_our);
  EXPECT_EQ(C_our->ops->copy, A_our->ops->copy);
  EXPECT_NE(C_our->ops->copy, C_lib->ops->copy);
  ASSERT_EQ(SUNMatCopy(A_lib, C_lib), SUNMAT_SUCCESS);
  ASSERT_EQ(SUNMatCopy(A_our, C_our), SUNMAT_SUCCESS);
  EXPECT_TRUE(SameBits(SM_DATA_D(C_lib), SM_DATA_D(C_our), n * n));
  ASSERT_EQ(SUNMatScaleAddI(-0.0123456789, A_lib), SUNMAT_SUCCESS);
  ASSERT_EQ(SUNMatScaleAddI(-0.0123456789, A_our), SUNMAT_SUCCESS);
  EXPECT_TRUE(SameBits(SM_DATA_D(A_lib), SM_DATA_D(A_our), n * n));
  ASSERT_EQ(SUNMatScaleAdd(1.7, A_lib, C_lib), SUNMAT_SUCCESS);
  ASSERT_EQ(SUNMatScaleAdd(1.7, A_our, C_our), SUNMAT_SUCCESS);
  EXPECT_TRUE(SameBits(SM_DATA_D(A_lib), SM_DATA_D(A_our), n * n));
  N_Vector x = N_VNew_Serial(n, ctx_), y_lib = N_VNew_Serial(n, ctx_), y_our = N_VNew_Serial(n, ctx_);
  for (int i = 0; i < n; ++i) NV_Ith_S(x, i) = std::sin(1.0 + i);
  ASSERT_EQ(SUNMatMatvec(A_lib, x, y_lib), SUNMAT_SUCCESS);
  ASSERT_EQ(SUNMatMatvec(A_our, x, y_our), SUNMAT_SUCCESS);
  EXPECT_TRUE(SameBits(NV_DATA_S(y_lib), NV_DATA_S(y_our), n));
  ASSERT_EQ(SUNMatZero(C_our), SUNMAT_SUCCESS);
  for (int i = 0; i < n * n; ++i) EXPECT_EQ(SM_DATA_D(C_our)[i], 0.0);
  N_VDestroy(x);
  N_VDestroy(y_lib);
  N_VDestroy(y_our);
  SUNMatDestroy(C_lib);
  SUNMatDestroy(C_our);
  SUNMatDestroy(A_lib);
  SUNMatDestroy(A_our);
}

TEST_P(DenseSolver, ASingularMatrixIsTheLibrarysRecoverableFailure) {
  const int n = GetParam();
  SUNMatrix A_lib = SUNDenseMatrix(n, n, ctx_), A_our = NewCompiledDenseMatrix(n, n, ctx_);
  Fill(A_lib, 5);
  Fill(A_our, 5);
  const int zero_col = n / 2;
  for (int i = 0; i < n; ++i) SM_ELEMENT_D(A_lib, i, zero_col) = SM_ELEMENT_D(A_our, i, zero_col) = 0.0;
  N_Vector y = N_VNew_Serial(n, ctx_);
  SUNLinearSolver S_lib = SUNLinSol_Dense(y, A_lib, ctx_), S_our = NewCompiledDenseSolver(y, A_our, ctx_);
  EXPECT_EQ(SUNLinSolSetup(S_lib, A_lib), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolSetup(S_our, A_our), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolLastFlag(S_lib), SUNLinSolLastFlag(S_our));  // the column, 1-based
  SUNLinSolFree(S_lib);
  SUNLinSolFree(S_our);
  N_VDestroy(y);
  SUNMatDestroy(A_lib);
  SUNMatDestroy(A_our);
}

INSTANTIATE_TEST_SUITE_P(Sizes, DenseSolver, ::testing::Values(1, 2, 5, 10, 11, 17, 30));

}  // namespace
}  // namespace wedgeshift
