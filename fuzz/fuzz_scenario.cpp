// Bytes → loadScenarioFromString. The bytes up to the first NUL are the YAML file; the lines after
// it are --set overrides. Any input either becomes a Scenario within the loader's bounds, or is
// refused with std::invalid_argument whose message starts with the source name (scenario.hpp). A
// crash, undefined behaviour, a leak or any other exception is a bug.
//
// The source stands in examples/scenarios/, so that the corpus's `model: ../../models/lwr4plus.urdf`
// resolves as in the shipped files; a fuzzed `model` can name any path, which the loader must refuse
// or read boundedly.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfmpc/scenario/scenario.hpp"
#include "invariant.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  using cfmpc::fuzz::require;
  const std::string input(reinterpret_cast<const char*>(bytes), size);
  const std::size_t nul = input.find('\0');
  const std::string yaml = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string::npos) {
    std::istringstream lines(input.substr(nul + 1));
    for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  }
  const std::string source = CFMPC_FUZZ_SCENARIO_DIR "/fuzz.yaml";
  try {
    const cfmpc::Scenario s = cfmpc::loadScenarioFromString(yaml, source, overrides);
    require(s.duration > 0.0 && s.duration <= 3600.0, "duration within (0, 3600] s");
    require(s.controller.ocp.horizon >= 1 && s.controller.ocp.horizon <= 1000, "horizon within 1..1000");
    require(s.controller.solver.max_iterations >= 1 && s.controller.solver.max_iterations <= 1000,
            "solver_iterations within 1..1000");
    require(s.plant.sub_steps >= 1 && s.plant.sub_steps <= 1000, "sub_steps within 1..1000");
    require(s.log_every >= 1, "log_every >= 1");
    require(s.initial_q.size() == s.initial_v.size() && s.initial_q.allFinite() && s.initial_v.allFinite(),
            "a finite initial state of one size");
    require(!s.reference.empty(), "at least one reference segment");
  } catch (const std::invalid_argument& e) {
    require(std::string(e.what()).rfind(source, 0) == 0, std::string("the message names the source: ") + e.what());
  } catch (const std::exception& e) {
    cfmpc::fuzz::violated(std::string("an exception other than std::invalid_argument: ") + e.what());
  } catch (...) {
    cfmpc::fuzz::violated("a non-standard exception");
  }
  return 0;
}
