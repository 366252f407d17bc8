#pragma once
// Compiled vector kernels for CVODE's serial N_Vector.
//
// Why: the Debian build of SUNDIALS 6.4 (libsundials-dev) ships its serial N_Vector compiled
// without optimisation (every loop keeps its index and sum on the stack: see
// `gdb -batch -ex 'disassemble N_VWSqrSumLocal_Serial' /usr/lib/x86_64-linux-gnu/libsundials_cvodes.so.6`).
// Those loops were 40–55 % of a simulation's or a gradient's profile. A serial N_Vector's
// operations are a table of function pointers (SUNDIALS' own extension point), so this
// replaces the table's entries with the same operations compiled with the project's flags.
//
// Same arithmetic, element for element and in the same order, as nvector_serial.c (including
// N_VLinearSum's c·(x + y) and c·(x − y) forms when a = ±b), so results are bit-identical to the
// library's: tests/core/sim/serial_vector_ops_test.cc compares every operation on random data.
#include <nvector/nvector_serial.h>

// Hot loops compiled twice, for AVX2 and for the baseline x86-64 (SSE2), the loader picking
// the one the CPU runs (GCC function multi-versioning). Only for loops whose arithmetic order
// is written out (elementwise, or explicit partial sums): the compiler reassociates nothing and
// contracts no FMA (not in the avx2 target), so both give the same bits.
// Not under ThreadSanitizer: the clones' ifunc resolvers run while the program is being
// relocated, before the TSan runtime is up, and crash it (GCC defines __SANITIZE_THREAD__).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define WEDGESHIFT_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define WEDGESHIFT_VECTOR_CLONES
#endif

namespace wedgeshift {

// Installs the compiled operations (elementwise, reductions, fused and vector-array ones) in
// v's operation table. Call before v is cloned (CVodeInit clones it): clones copy the table.
void UseCompiledSerialOps(N_Vector v);

// A serial vector of `groups` blocks of `group_size` entries (the forward-sensitivity system
// [x; s_1; …; s_np], core/sim/sensitivity_integrator.cc), each block in two parts [0, head)
// and [head, group_size) (the ODE states and the quadratures), with the compiled operations
// and a WRMS norm that is the largest of the parts' own WRMS norms over the first
// `norm_groups` blocks:
//   ‖v‖ = max_{g < norm_groups, part P of g} sqrt(Σ_{i in P} (v_i w_i)² / |P|).
// With norm_groups = groups that is the test CVODES applies with CVodeSetSensErrCon and
// CVodeSetQuadErrCon true (the states, the quadratures and each sensitivity must each pass);
// with norm_groups = 1 the states' and quadratures' alone. Clones keep the layout.
N_Vector NewGroupedSerialVector(sunindextype groups, sunindextype group_size, sunindextype head,
                                int norm_groups, SUNContext ctx);

}  // namespace wedgeshift
