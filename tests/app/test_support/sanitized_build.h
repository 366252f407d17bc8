#pragma once
// The statistical acceptance tests (ten seeded fits, twenty noise seeds) repeat one code path
// many times to measure a success rate; under the sanitizers (.ci/sanitize, 5-10x slower) that
// path is checked for memory and UB errors once by the single-fit tests next to them, and the
// rate itself is a Release concern. They skip there, saying so, rather than take a quarter of
// the CI budget. GCC and clang define these macros under -fsanitize=address / thread.
#include <gtest/gtest.h>

namespace wedgeshift::test_support {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizedBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif
#else
inline constexpr bool kSanitizedBuild = false;
#endif

}  // namespace wedgeshift::test_support

// In a TEST body: skip in a sanitizer build, naming the test that covers the same path there.
#define WEDGESHIFT_RATE_TEST_RELEASE_ONLY(covered_by)                                        \
  do {                                                                                       \
    if (::wedgeshift::test_support::kSanitizedBuild)                                         \
      GTEST_SKIP() << "a success-rate test, Release only; its code path runs under the "     \
                      "sanitizers in " covered_by;                                           \
  } while (0)
