#pragma once
// The size checks at the dynamics entry points: q, v, a or τ and outputs against the model's nq and
// nv, and the Data against the model it was built for, once per call (Pinocchio checks each
// algorithm's arguments so, PINOCCHIO_CHECK_ARGUMENT_SIZE). The algorithms run in the real-time
// path, which neither throws nor allocates, and a wrong size there is a programming error, so the
// check is an assertion: without NDEBUG (debug and sanitizer builds) a mismatch prints
// argumentSizeError's message and aborts; with NDEBUG it compiles away.

#include <Eigen/Core>
#include <initializer_list>
#include <string>

namespace cfmpc {

struct ArgumentSize {
  const char* argument;   // its name in the message: "q", "tau", "J (columns)"
  Eigen::Index actual;    // its size
  Eigen::Index expected;  // the size the model gives it
};

// The first argument whose size is not the expected one, as "rnea: v has size 6, expected 7";
// empty if every size matches. Allocates only on a mismatch.
std::string argumentSizeError(const char* function, std::initializer_list<ArgumentSize> arguments);

namespace detail {
// Prints argumentSizeError's message to stderr and aborts.
[[noreturn]] void abortOnArgumentSize(const char* function, std::initializer_list<ArgumentSize> arguments);
}  // namespace detail

// Without NDEBUG: aborts with argumentSizeError's message if an argument has the wrong size.
inline void assertArgumentSizes(const char* function, std::initializer_list<ArgumentSize> arguments) {
#ifndef NDEBUG
  for (const ArgumentSize& a : arguments)
    if (a.actual != a.expected) detail::abortOnArgumentSize(function, arguments);
#else
  static_cast<void>(function);
  static_cast<void>(arguments);
#endif
}

}  // namespace cfmpc
