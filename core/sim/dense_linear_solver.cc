#include "core/sim/dense_linear_solver.h"

#include <cmath>

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/sim/serial_vector_ops.h"

namespace wedgeshift {
namespace {

using Real = sunrealtype;
using Index = sunindextype;

// ---- SUNMatrix operations (sunmatrix_dense.c's loops, compiled) ----

WEDGESHIFT_VECTOR_CLONES
int MatZero(SUNMatrix A) {
  Real* __restrict a = SM_DATA_D(A);
  for (Index i = 0, n = SM_LDATA_D(A); i < n; ++i) a[i] = 0.0;
  return SUNMAT_SUCCESS;
}

bool SameShape(SUNMatrix A, SUNMatrix B) {
  return SUNMatGetID(A) == SUNMATRIX_DENSE && SUNMatGetID(B) == SUNMATRIX_DENSE &&
         SM_ROWS_D(A) == SM_ROWS_D(B) && SM_COLUMNS_D(A) == SM_COLUMNS_D(B);
}

WEDGESHIFT_VECTOR_CLONES
int MatCopy(SUNMatrix A, SUNMatrix B) {  // B = A
  if (!SameShape(A, B)) return SUNMAT_ILL_INPUT;
  const Index M = SM_ROWS_D(A), N = SM_COLUMNS_D(A);
  for (Index j = 0; j < N; ++j) {
    const Real* __restrict a = SM_COLUMN_D(A, j);
    Real* __restrict b = SM_COLUMN_D(B, j);
    for (Index i = 0; i < M; ++i) b[i] = a[i];
  }
  return SUNMAT_SUCCESS;
}

// A = c A + I (CVLS's Newton matrix I − γJ from the saved J): the diagonal as the library
// rounds it, (c a_jj) + 1.
WEDGESHIFT_VECTOR_CLONES
int MatScaleAddI(Real c, SUNMatrix A) {
  const Index M = SM_ROWS_D(A), N = SM_COLUMNS_D(A);
  for (Index j = 0; j < N; ++j) {
    Real* __restrict a = SM_COLUMN_D(A, j);
    for (Index i = 0; i < M; ++i) a[i] *= c;
    if (j < M) a[j] += 1.0;
  }
  return SUNMAT_SUCCESS;
}

WEDGESHIFT_VECTOR_CLONES
int MatScaleAdd(Real c, SUNMatrix A, SUNMatrix B) {  // A = c A + B
  if (!SameShape(A, B)) return SUNMAT_ILL_INPUT;
  const Index M = SM_ROWS_D(A), N = SM_COLUMNS_D(A);
  for (Index j = 0; j < N; ++j) {
    Real* __restrict a = SM_COLUMN_D(A, j);
    const Real* __restrict b = SM_COLUMN_D(B, j);
    for (Index i = 0; i < M; ++i) a[i] = c * a[i] + b[i];
  }
  return SUNMAT_SUCCESS;
}

WEDGESHIFT_VECTOR_CLONES
int MatVec(SUNMatrix A, N_Vector x, N_Vector y) {
  const Real* __restrict xd = N_VGetArrayPointer(x);
  Real* __restrict yd = N_VGetArrayPointer(y);
  if (xd == nullptr || yd == nullptr || xd == yd) return SUNMAT_MEM_FAIL;
  const Index M = SM_ROWS_D(A), N = SM_COLUMNS_D(A);
  for (Index i = 0; i < M; ++i) yd[i] = 0.0;
  for (Index j = 0; j < N; ++j) {
    const Real* __restrict col = SM_COLUMN_D(A, j);
    const Real xj = xd[j];
    for (Index i = 0; i < M; ++i) yd[i] += col[i] * xj;
  }
  return SUNMAT_SUCCESS;
}

void InstallMatrixOps(SUNMatrix A);

// CVLS clones A for its saved Jacobian: the clone must carry the compiled table too (the
// library's clone builds a fresh SUNDenseMatrix with the library's).
SUNMatrix MatClone(SUNMatrix A) {
  SUNMatrix B = SUNDenseMatrix(SM_ROWS_D(A), SM_COLUMNS_D(A), A->sunctx);
  if (B) InstallMatrixOps(B);
  return B;
}

void InstallMatrixOps(SUNMatrix A) {
  A->ops->clone = MatClone;
  A->ops->zero = MatZero;
  A->ops->copy = MatCopy;
  A->ops->scaleaddi = MatScaleAddI;
  A->ops->scaleadd = MatScaleAdd;
  A->ops->matvec = MatVec;
}

// ---- SUNLinearSolver operations (sunlinsol_dense.c around the compiled kernels) ----

Index* Pivots(SUNLinearSolver S) {
  return static_cast<SUNLinearSolverContent_Dense>(S->content)->pivots;
}

int LsSetup(SUNLinearSolver S, SUNMatrix A) {
  if (A == nullptr || S == nullptr) return SUNLS_MEM_NULL;
  auto* content = static_cast<SUNLinearSolverContent_Dense>(S->content);
  if (SUNMatGetID(A) != SUNMATRIX_DENSE || SM_ROWS_D(A) != SM_COLUMNS_D(A) ||
      SM_ROWS_D(A) != content->N) {
    content->last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  content->last_flag = DenseLuFactor(SM_DATA_D(A), SM_ROWS_D(A), content->pivots);
  // A zero pivot: recoverable, CVODE retries with a smaller step (as the library's).
  return content->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

int LsSolve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, Real /*tol*/) {
  if (A == nullptr || S == nullptr || x == nullptr || b == nullptr) return SUNLS_MEM_NULL;
  N_VScale(1.0, b, x);  // x = b (the library's copy; the compiled N_Vector op where installed)
  double* xd = N_VGetArrayPointer(x);
  if (xd == nullptr) return SUNLS_MEM_FAIL;
  DenseLuSolve(SM_DATA_D(A), SM_ROWS_D(A), Pivots(S), xd);
  static_cast<SUNLinearSolverContent_Dense>(S->content)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

// Row update of one column j (a_ij −= a_kj · l_ik, i > k): the inner loop of both kernels'
// elimination, written once so the compiler vectorises it.
WEDGESHIFT_VECTOR_CLONES
void Axpy(Real* __restrict y, const Real* __restrict x, Real a, Index from, Index to) {
  for (Index i = from; i < to; ++i) y[i] -= a * x[i];
}

}  // namespace

// sundials_dense.c's SUNDlsMat_denseGETRF on a square column-major array.
sunindextype DenseLuFactor(double* a, sunindextype n, sunindextype* p) {
  for (Index k = 0; k < n; ++k) {
    Real* col_k = a + k * n;
    // The pivot: the first row with the largest |a_ik|, i ≥ k.
    Index l = k;
    for (Index i = k + 1; i < n; ++i)
      if (std::abs(col_k[i]) > std::abs(col_k[l])) l = i;
    p[k] = l;
    if (col_k[l] == 0.0) return k + 1;
    if (l != k)
      for (Index j = 0; j < n; ++j) {
        Real* col_j = a + j * n;
        const Real t = col_j[l];
        col_j[l] = col_j[k];
        col_j[k] = t;
      }
    const Real mult = 1.0 / col_k[k];
    for (Index i = k + 1; i < n; ++i) col_k[i] *= mult;
    for (Index j = k + 1; j < n; ++j) {
      Real* col_j = a + j * n;
      const Real a_kj = col_j[k];
      if (a_kj != 0.0) Axpy(col_j, col_k, a_kj, k + 1, n);
    }
  }
  return 0;
}

// sundials_dense.c's SUNDlsMat_denseGETRS.
void DenseLuSolve(const double* a, sunindextype n, const sunindextype* p, double* b) {
  for (Index k = 0; k < n; ++k) {
    const Index pk = p[k];
    if (pk != k) {
      const Real t = b[k];
      b[k] = b[pk];
      b[pk] = t;
    }
  }
  for (Index k = 0; k + 1 < n; ++k) Axpy(b, a + k * n, b[k], k + 1, n);  // L y = b
  for (Index k = n - 1; k > 0; --k) {                                  // U x = y
    b[k] /= a[k * n + k];
    Axpy(b, a + k * n, b[k], 0, k);
  }
  b[0] /= a[0];
}

SUNMatrix NewCompiledDenseMatrix(sunindextype M, sunindextype N, SUNContext ctx) {
  SUNMatrix A = SUNDenseMatrix(M, N, ctx);
  if (A) InstallMatrixOps(A);
  return A;
}

SUNLinearSolver NewCompiledDenseSolver(N_Vector y, SUNMatrix A, SUNContext ctx) {
  SUNLinearSolver S = SUNLinSol_Dense(y, A, ctx);
  if (!S) return nullptr;
  S->ops->setup = LsSetup;
  S->ops->solve = LsSolve;
  return S;
}

}  // namespace wedgeshift
