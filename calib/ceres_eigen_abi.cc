// calib/ links Debian's static libceres.a, whose Eigen instantiations (weak symbols) can stand
// in for ours at link time (see cmake/sanitize.cmake). That is only sound when both sides use
// the same Eigen memory layout and allocator: libceres.a is compiled for baseline x86-64
// (SSE2: 16-byte maximum alignment, no AVX) with glibc's malloc taken as aligned
// (EIGEN_MALLOC_ALREADY_ALIGNED=1; its JacobiSVD::allocate calls plain malloc/free). A build of
// ours that differs (-march=native with AVX gives 32 bytes; ASan without the definition in
// cmake/sanitize.cmake switches to Eigen's handmade aligned allocator) would free Ceres'
// blocks with the wrong allocator or misread fixed-size objects, so it fails here instead.
#include <Eigen/Core>

static_assert(EIGEN_MAX_ALIGN_BYTES == 16,
              "calib/: Eigen's maximum alignment must be 16 bytes as in Debian's libceres.a "
              "(baseline x86-64); build without -march flags that enable AVX");
static_assert(EIGEN_MALLOC_ALREADY_ALIGNED == 1,
              "calib/: Eigen must allocate with plain malloc as Debian's libceres.a does; "
              "sanitizer builds define EIGEN_MALLOC_ALREADY_ALIGNED=1 (cmake/sanitize.cmake)");
