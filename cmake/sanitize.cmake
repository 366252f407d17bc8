# Sanitizer and fuzzing builds. Applied to every target defined after this file is included,
# so new libraries and tests get them without their own CMake code.
#
#   -DWEDGESHIFT_SANITIZE=address,undefined   ASan + UBSan (GCC or clang), .ci/sanitize
#   -DWEDGESHIFT_SANITIZE=thread              TSan, for the concurrency tests, .ci/sanitize
#   -DWEDGESHIFT_FUZZ=ON                      libFuzzer targets in tests/fuzz (clang only;
#                                             implies address,undefined), .ci/fuzz
#
# Every report is fatal (-fno-sanitize-recover=all): the first one stops the process with a
# non-zero exit, so a test or a fuzz run cannot pass over it.
set(WEDGESHIFT_SANITIZE "" CACHE STRING
    "Sanitizers for every target: address,undefined | thread | empty (none)")
option(WEDGESHIFT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

if(WEDGESHIFT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WEDGESHIFT_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ in its own build folder (see .ci/fuzz)")
  endif()
  if(NOT WEDGESHIFT_SANITIZE)
    set(WEDGESHIFT_SANITIZE address,undefined)
  endif()
  # Coverage instrumentation for the libraries; the fuzz executables add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(WEDGESHIFT_SANITIZE)
  if(NOT WEDGESHIFT_SANITIZE MATCHES "^(address|undefined|address,undefined|undefined,address|thread)$")
    message(FATAL_ERROR "WEDGESHIFT_SANITIZE='${WEDGESHIFT_SANITIZE}': allowed values are "
                        "address,undefined, address, undefined, thread (or empty for none)")
  endif()
  add_compile_options(-fsanitize=${WEDGESHIFT_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${WEDGESHIFT_SANITIZE} -fno-sanitize-recover=all)
  # One Eigen configuration per binary. Eigen's Memory.h turns EIGEN_MALLOC_ALREADY_ALIGNED off
  # when __SANITIZE_ADDRESS__ is defined, so an ASan build of ours allocates and frees through
  # handmade_aligned_malloc/free (pointer shifted, offset stored in front). Debian's libceres.a
  # is built without ASan (glibc, LP64, 16-byte alignment: EIGEN_MALLOC_ALREADY_ALIGNED=1, plain
  # malloc/free). Eigen's non-inlined member templates are weak symbols in both, and the linker
  # keeps the first copy: libceres.a comes before libwedgeshift_core.a on the tool's link line,
  # so core's JacobiSVD<MatrixXd>::allocate (gearbox.cc NullSpace) was Ceres' (std::malloc)
  # while its inlined destructor called handmade_aligned_free -> "bad-free" under ASan. Eigen
  # allocates through malloc in every translation unit once this is set; ASan's malloc returns
  # 16-byte-aligned blocks on x86-64, and the ASan build keeps Eigen's assertions on, which
  # check that for every allocation (Memory.h, aligned_malloc). core/common/eigen.h checks
  # the configuration at compile time.
  if(WEDGESHIFT_SANITIZE MATCHES "address")
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()
