// cfmpc_soak [--minutes M] [--seed S] [--ramp R] [--scenario FILE]: the soak of soak.hpp (default 10
// simulated minutes of hybrid.yaml, seed 1, presses reaching full depth in R = 2 s). Prints the
// figures; exits 1 if a check fails, 2 on bad arguments.

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "soak.hpp"

int main(int argc, char** argv) {
  cfmpc::soak::SoakOptions options;
  options.scenario_file = CFMPC_SCENARIO_DIR "/hybrid.yaml";
  double minutes = 10.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--minutes" && has_value) minutes = std::atof(argv[++i]);
    else if (arg == "--seed" && has_value) options.seed = static_cast<unsigned>(std::strtoul(argv[++i], nullptr, 10));
    else if (arg == "--scenario" && has_value) options.scenario_file = argv[++i];
    else if (arg == "--ramp" && has_value) options.press_ramp = std::atof(argv[++i]);
    else {
      std::cerr << "usage: cfmpc_soak [--minutes M] [--seed S] [--ramp R] [--scenario FILE]\n";
      return 2;
    }
  }
  if (!(minutes > 0.0) || !(options.press_ramp > 0.0)) {
    std::cerr << "cfmpc_soak: --minutes and --ramp must be > 0\n";
    return 2;
  }
  options.duration = 60.0 * minutes;
  options.progress = &std::cout;
  const cfmpc::soak::SoakReport report = cfmpc::soak::runSoak(options);
  std::cout << cfmpc::soak::toText(report);
  const auto failures = cfmpc::soak::checkSoak(report, 15.0, 1.0, 256 * 1024);
  for (const std::string& f : failures) std::cout << "FAIL: " << f << "\n";
  std::cout << (failures.empty() ? "soak passed\n" : "soak FAILED\n");
  return failures.empty() ? 0 : 1;
}
