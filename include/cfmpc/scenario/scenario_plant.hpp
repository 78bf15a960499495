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
// The scenario with its load-data determination measured (scenario.gravity_calibration, on a plant
// of its own from the initial state, in a free workspace: without the world's obstacles and hands): the samples in disturbance.gravity.calibration and, where the
// estimate is enabled, in the proprioceptive channel's gravity settings, so that the plant built
// from the result carries them. Without calibration poses, or with the estimate off, the scenario as
// it is. Throws what makePlant and measureGravityCalibration throw, naming the file.
Scenario calibrateScenario(const Scenario& scenario, const Model& model);
// Whether this build has the MuJoCo plant.
bool mujocoPlantAvailable();

}  // namespace cfmpc
