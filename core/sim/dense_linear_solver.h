#pragma once
// A compiled dense matrix and LU solver behind CVODE's SUNMatrix / SUNLinearSolver interfaces.
//
// Why: the Debian build of SUNDIALS 6.4 is compiled without optimisation (see
// core/sim/serial_vector_ops.h); its dense LU (SUNDlsMat_denseGETRF/GETRS) and the matrix
// operations CVLS calls every Newton setup (SUNMatCopy, SUNMatScaleAddI, SUNMatZero) keep every
// index on the stack. As with the N_Vector, both objects are the library's own
// (SUNDenseMatrix, SUNLinSol_Dense: same content layout, so SUNDenseMatrix_Data and the
// Jacobian callbacks are unchanged) with their operation tables' entries replaced by the same
// operations compiled with the project's flags.
//
// Same arithmetic, element for element and in the same order, as sundials_dense.c (LU with
// partial row pivoting, the first largest |a_ik| as pivot, multipliers scaled by 1/a_kk, column-
// oriented updates skipping a zero a_kj) and sunmatrix_dense.c: the factors, the pivots and every
// solution are bit-identical to the library's (tests/core/sim/dense_linear_solver_test.cc).
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

namespace wedgeshift {

// A dense M × N SUNMatrix (SUNDenseMatrix content) with compiled zero, copy, scale-add-I,
// scale-add and matvec; its clones (CVLS's saved Jacobian) get them too. nullptr on failure.
SUNMatrix NewCompiledDenseMatrix(sunindextype M, sunindextype N, SUNContext ctx);

// SUNLinSol_Dense(y, A) with a compiled LU setup and solve. nullptr if the library refuses
// (A not square dense, y not serial).
SUNLinearSolver NewCompiledDenseSolver(N_Vector y, SUNMatrix A, SUNContext ctx);

// The kernels themselves, on a column-major n × n array (column j at a + j·n), for other
// drivers of the same factorisation (the sensitivity integrator's block solver).
// LU in place, pivots p[k]: 0 on success, else k + 1 for a zero pivot in column k.
sunindextype DenseLuFactor(double* a, sunindextype n, sunindextype* p);
// b ← A⁻¹ b from the factors of DenseLuFactor.
void DenseLuSolve(const double* a, sunindextype n, const sunindextype* p, double* b);

}  // namespace wedgeshift
