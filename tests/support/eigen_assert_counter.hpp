#pragma once
// Include before anything that includes Eigen. Eigen's EIGEN_RUNTIME_NO_MALLOC check (and its size
// and index checks) are eigen_asserts, compiled out under NDEBUG; this redirects eigen_assert to a
// counter, so that the checks are live in any build type and a test can read how many failed.
// With EIGEN_RUNTIME_NO_MALLOC, an Eigen heap allocation while set_is_malloc_allowed(false) counts.

#include <atomic>

namespace cfmpc_test {
inline std::atomic<long> eigen_assertion_failures{0};
inline void eigenAssertionFailed() { eigen_assertion_failures.fetch_add(1); }
}  // namespace cfmpc_test

#define eigen_assert(condition)                           \
  do {                                                    \
    if (!(condition)) cfmpc_test::eigenAssertionFailed(); \
  } while (false)
