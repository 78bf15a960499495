// The plant of a scenario (see scenario_plant.hpp).

#include "cfmpc/scenario/scenario_plant.hpp"

#include <utility>
#include <vector>

#include "cfmpc/sim/environment.hpp"
#include "cfmpc/sim/human_hand.hpp"
#include "cfmpc/sim/simulator.hpp"

namespace cfmpc {

std::unique_ptr<Plant> makePlant(const Scenario& scenario, const Model& model) {
  std::vector<HumanHand> hands;
  for (const ScenarioHand& h : scenario.hands) {
    hands.emplace_back(model, h.link, h.radius, h.material, h.path, h.interpolation);
    if (h.relative_to_link) hands.back().setRelativeToLink(h.point_in_link, h.anchor_time);
  }
  return std::make_unique<Simulator>(model, Environment(scenario.obstacles), std::move(hands), scenario.simulator);
}

}  // namespace cfmpc
