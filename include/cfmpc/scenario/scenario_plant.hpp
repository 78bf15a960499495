#pragma once
// The plant a scenario runs on. Today the built-in simulator (sim/simulator.hpp): the scenario's
// obstacles, its human hands and its SimulatorSettings around the arm; a MuJoCo plant will be
// chosen here too (issue 14).

#include <memory>

#include "cfmpc/model/model.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/sim/plant.hpp"

namespace cfmpc {

// A plant of `model` (the scenario's robot), not yet reset to the scenario's initial state.
// Throws std::invalid_argument on settings the simulator rejects (a contact too stiff for the
// sub-step, a hand on a link the model has not).
std::unique_ptr<Plant> makePlant(const Scenario& scenario, const Model& model);

}  // namespace cfmpc
