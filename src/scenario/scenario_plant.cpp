// The plant of a scenario (see scenario_plant.hpp).

#include "cfmpc/scenario/scenario_plant.hpp"

#include <stdexcept>
#include <utility>
#include <vector>

#include "cfmpc/scenario/gravity_calibration.hpp"
#include "cfmpc/sim/environment.hpp"
#include "cfmpc/sim/human_hand.hpp"
#include "cfmpc/sim/simulator.hpp"
#ifdef CFMPC_HAVE_MUJOCO
#include "cfmpc/mujoco/mujoco_plant.hpp"
#endif

namespace cfmpc {

bool mujocoPlantAvailable() {
#ifdef CFMPC_HAVE_MUJOCO
  return true;
#else
  return false;
#endif
}

std::unique_ptr<Plant> makePlant(const Scenario& scenario, const Model& model) {
  std::vector<HumanHand> hands;
  for (const ScenarioHand& h : scenario.hands) {
    hands.emplace_back(model, h.link, h.radius, h.material, h.path, h.interpolation);
    if (h.relative_to_link) hands.back().setRelativeToLink(h.point_in_link, h.anchor_time);
  }
  if (scenario.plant_engine == PlantEngine::Mujoco) {
#ifdef CFMPC_HAVE_MUJOCO
    MujocoPlantSettings settings;
    settings.plant = scenario.plant;
    settings.impedance = scenario.mujoco_impedance;
    settings.noslip_iterations = scenario.mujoco_noslip_iterations;
    return std::make_unique<MujocoPlant>(model, scenario.model_path, Environment(scenario.obstacles), std::move(hands),
                                         settings);
#else
    throw std::invalid_argument(scenario.file + ": plant.engine: mujoco, but this cfmpc was built without MuJoCo "
                                "(install libmujoco-dev and configure again)");
#endif
  }
  SimulatorSettings settings;
  settings.plant = scenario.plant;
  return std::make_unique<Simulator>(model, Environment(scenario.obstacles), std::move(hands), settings);
}

Scenario calibrateScenario(const Scenario& scenario, const Model& model) {
  if (!scenario.disturbance_estimation || scenario.gravity_calibration.poses.empty()) return scenario;
  Scenario out = scenario;
  // Where the tool is mounted, not in the task's world: neither its obstacles nor its people are
  // there (a hand anchored to a link would follow it anywhere, and a box a few centimetres off its
  // drawing would stand in the poses' way). The samples are the arm's and its tool's alone.
  Scenario free = scenario;
  free.hands.clear();
  free.obstacles.clear();
  const std::unique_ptr<Plant> plant = makePlant(free, model);
  plant->reset(scenario.initial_q, scenario.initial_v);
  try {
    out.disturbance.gravity.calibration = measureGravityCalibration(*plant, scenario.gravity_calibration);
  } catch (const std::exception& e) {
    throw std::runtime_error(scenario.file + ": disturbance.calibration: " + e.what());
  }
  if (!out.plant.feedback.proprioceptive.gravity.links.empty())
    out.plant.feedback.proprioceptive.gravity.calibration = out.disturbance.gravity.calibration;
  return out;
}

}  // namespace cfmpc
