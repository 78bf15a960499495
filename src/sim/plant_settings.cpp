// See cfmpc/sim/plant_settings.hpp.

#include "cfmpc/sim/plant_settings.hpp"

#include <cmath>
#include <stdexcept>

namespace cfmpc {

void PlantSettings::validate(const Model& model, const std::string& where) const {
  if (!(std::isfinite(control_period) && control_period > 0.0))
    throw std::invalid_argument(where + ": control_period = " + std::to_string(control_period) +
                                ", expected finite and > 0 s");
  if (sub_steps < 1 || sub_steps > kMaximumSubSteps)
    throw std::invalid_argument(where + ": sub_steps = " + std::to_string(sub_steps) + ", expected 1.." +
                                std::to_string(kMaximumSubSteps));
  model_errors.validate(model, where + ".model_errors");
}

}  // namespace cfmpc
