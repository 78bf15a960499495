// cfmpc_scenario FILE [--no-contact-feedback] [--out DIR] [--set KEY=VALUE]...
// Runs a scenario file in closed loop on its plant (makePlant: the built-in simulator), writes
// log.csv, summary.json and plots into DIR (default ./out/<scenario name>, or
// ./out/<scenario name>_no_feedback), and prints the summary. Exit code 1 with the error on bad input.

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/scenario/scenario_runner.hpp"

namespace {

int usage(const char* program) {
  std::cerr << "usage: " << program << " FILE [--no-contact-feedback] [--out DIR] [--no-plots] [--set KEY=VALUE]...\n"
            << "  --no-contact-feedback  the OCP ignores contacts (the paper's comparison)\n"
            << "  --out DIR              where log.csv, summary.json and the plots go (default ./out/<name>)\n"
            << "  --no-plots             skip gnuplot\n"
            << "  --set KEY=VALUE        override a value of the file by its dotted key, e.g. obstacles.0.center.x=0.45\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file, out;
  std::vector<std::string> overrides;
  bool feedback = true, plots = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--no-contact-feedback") feedback = false;
    else if (arg == "--no-plots") plots = false;
    else if (arg == "--out" && i + 1 < argc) out = argv[++i];
    else if (arg == "--set" && i + 1 < argc) overrides.emplace_back(argv[++i]);
    else if (arg == "-h" || arg == "--help") return usage(argv[0]), 0;
    else if (!arg.empty() && arg[0] != '-' && file.empty()) file = arg;
    else {
      std::cerr << "error: unexpected argument '" << arg << "'\n";
      return usage(argv[0]);
    }
  }
  if (file.empty()) return usage(argv[0]);
  try {
    if (!feedback) overrides.emplace_back("controller.use_contact_feedback=false");
    const cfmpc::Scenario scenario = cfmpc::loadScenario(file, overrides);
    cfmpc::RunOptions options;
    options.output_directory = out.empty() ? "out/" + scenario.name + (feedback ? "" : "_no_feedback") : out;
    options.plots = plots;
    options.progress = &std::cerr;
    const cfmpc::ScenarioSummary summary = cfmpc::runScenario(scenario, options);
    std::cout << cfmpc::toText(summary) << "wrote " << options.output_directory << "/{log.csv, summary.json"
              << (plots ? ", *.png" : "") << "}\n";
    return summary.plant_failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
