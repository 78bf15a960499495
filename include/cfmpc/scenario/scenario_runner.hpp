#pragma once
// Runs a scenario in closed loop (paper Fig. 5, a Plant as the robot):
//   measure (q, v) and the contact feedback → Controller::update → apply u₀ (or u₀ + K₀(x − x₀),
//   Controller::computePolicyTorque) for one control period → step the plant,
// and reduces it to the figures of §IV (scenario_metrics.hpp, scenario_summary.hpp). Optionally it
// writes log.csv (scenario_log.hpp), summary.json and gnuplot plots (scenario_plots.hpp) into a
// directory.
//
//   ScenarioSummary s = runScenario(loadScenario("obstacle.yaml"));           // the built-in simulator
//   ScenarioSummary s = runScenario(scenario, plant, options);                // any Plant

#include <functional>
#include <iosfwd>
#include <string>

#include "cfmpc/scenario/period_record.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/scenario/scenario_summary.hpp"
#include "cfmpc/sim/plant.hpp"

namespace cfmpc {

struct RunOptions {
  std::string output_directory;      // empty: write nothing
  bool plots = true;                 // draw PNGs with gnuplot (when writing)
  std::ostream* progress = nullptr;  // a line per simulated second, if set
  // Called every control period before the plant steps (recording states for benchmarks, soak
  // checks); may be empty.
  std::function<void(const PeriodRecord&)> observer;
};

// Runs `scenario` on `plant`, which is reset to the scenario's initial state first; the controller
// works on the plant's model. Throws std::invalid_argument on settings the library rejects (the
// model, the controller, the initial state) and std::runtime_error if the output directory cannot
// be written.
ScenarioSummary runScenario(const Scenario& scenario, Plant& plant, const RunOptions& options = {});
// The same on the scenario's own plant (makePlant, scenario_plant.hpp) of its model.
ScenarioSummary runScenario(const Scenario& scenario, const RunOptions& options = {});

}  // namespace cfmpc
