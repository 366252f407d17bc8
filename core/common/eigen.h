#pragma once
// Eigen, with the one memory configuration every binary of the toolkit must share. Every file
// that includes an Eigen or a Ceres header includes this one too (.ci/layering checks it), so
// a translation unit built differently fails here, at compile time, in whichever library it is.
//
// Why: the tool and the Python module link Debian's static libceres.a, whose Eigen
// instantiations are weak symbols that can stand in for ours at link time (see
// cmake/sanitize.cmake). That is only sound when both sides use the same Eigen layout and
// allocator: libceres.a is compiled for baseline x86-64 (SSE2: 16-byte maximum alignment, no
// AVX) with glibc's malloc taken as aligned (EIGEN_MALLOC_ALREADY_ALIGNED=1; its
// JacobiSVD::allocate calls plain malloc/free). An object of ours that differs (-march=native
// or -mavx2 gives 32 bytes; ASan without the definition in cmake/sanitize.cmake switches to
// Eigen's handmade aligned allocator) would free Ceres' blocks with the wrong allocator or
// misread fixed-size members of core's structs (core/, calib/ and every user of their headers).
#include <Eigen/Core>

static_assert(EIGEN_MAX_ALIGN_BYTES == 16,
              "wedgeshift: Eigen's maximum alignment must be 16 bytes as in Debian's "
              "libceres.a (baseline x86-64); build without -march/-mavx flags that enable AVX");
static_assert(EIGEN_MALLOC_ALREADY_ALIGNED == 1,
              "wedgeshift: Eigen must allocate with plain malloc as Debian's libceres.a does; "
              "sanitizer builds define EIGEN_MALLOC_ALREADY_ALIGNED=1 (cmake/sanitize.cmake)");
