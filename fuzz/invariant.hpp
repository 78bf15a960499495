#pragma once
// What a fuzz target does when an invariant breaks: say which, then abort, so that libFuzzer keeps
// the input as a crash and a replay run (fuzz/replay_main.cpp) exits non-zero.

#include <cstdio>
#include <cstdlib>
#include <string>

namespace cfmpc::fuzz {

[[noreturn]] inline void violated(const std::string& what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what.c_str());
  std::abort();
}

inline void require(bool holds, const std::string& what) {
  if (!holds) violated(what);
}

}  // namespace cfmpc::fuzz
