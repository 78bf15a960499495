// The soak (soak.hpp) for a simulated minute: the short version of `cfmpc_soak --minutes 10`, with
// the same checks, with seed 1 (docs/notes/soak.md has its presses and figures); RSS sampled every 5 s
// from 20 s on.

#include <gtest/gtest.h>

#include <iostream>

#include "soak.hpp"

namespace cfmpc::soak {
namespace {

TEST(Soak, HybridWithRandomPressesForAMinute) {
  SoakOptions options;
  options.scenario_file = CFMPC_SCENARIO_DIR "/hybrid.yaml";
  options.duration = 60.0;
  options.seed = 1;
  options.rss_start = 20.0;
  options.rss_every = 5.0;
  const SoakReport report = runSoak(options);
  std::cout << toText(report);
  EXPECT_NEAR(report.simulated, options.duration, 1e-6);
  EXPECT_GE(report.presses.size(), 2u);
  // 15 N is the barrier's λ_max on links 1..6 (hybrid.yaml); its C¹ form starts at 12 N and is a
  // penalty, not a constraint, so 1 N above it is allowed (docs/notes/soak.md has the figures).
  for (const std::string& failure : checkSoak(report, 15.0, 1.0, 256 * 1024)) ADD_FAILURE() << failure;
}

}  // namespace
}  // namespace cfmpc::soak
