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
endif()
