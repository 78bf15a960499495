#pragma once
// The plant a scenario runs on (`plant.engine`): the built-in simulator (sim/simulator.hpp) or the
// MuJoCo plant (mujoco/mujoco_plant.hpp), with the scenario's obstacles, human hands, feedback
// channel and model errors around the arm.

#include <memory>

#include "cfmpc/model/model.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/sim/plant.hpp"

namespace cfmpc {

// A plant of `model` (the scenario's robot), not yet reset to the scenario's initial state.
// Throws std::invalid_argument on settings the plant rejects (a contact too stiff for the built-in
// sub-step, a hand on a link the model has not, a URDF MuJoCo cannot read) and on the MuJoCo engine
// where cfmpc was built without it.
std::unique_ptr<Plant> makePlant(const Scenario& scenario, const Model& model);
// Whether this build has the MuJoCo plant.
bool mujocoPlantAvailable();

}  // namespace cfmpc
