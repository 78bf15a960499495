// See cfmpc/dynamics/argument_size.hpp.

#include "cfmpc/dynamics/argument_size.hpp"

#include <cstdio>
#include <cstdlib>

namespace cfmpc {

std::string argumentSizeError(const char* function, std::initializer_list<ArgumentSize> arguments) {
  for (const ArgumentSize& a : arguments)
    if (a.actual != a.expected)
      return std::string(function) + ": " + a.argument + " has size " + std::to_string(a.actual) + ", expected " +
             std::to_string(a.expected);
  return {};
}

namespace detail {

void abortOnArgumentSize(const char* function, std::initializer_list<ArgumentSize> arguments) {
  std::fprintf(stderr, "cfmpc: %s\n", argumentSizeError(function, arguments).c_str());
  std::abort();
}

}  // namespace detail

}  // namespace cfmpc
