// See cfmpc/ocp/cost.hpp.

#include "cfmpc/ocp/cost.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace cfmpc {

Cost::Cost(std::string name, double weight, int residual_size)
    : name_(std::move(name)), weight_(weight), nr_(residual_size) {
  checkWeight(weight);
}

void Cost::setWeight(double weight) {
  checkWeight(weight);
  weight_ = weight;
}

void Cost::checkWeight(double weight) const {
  if (!(weight >= 0.0) || !std::isfinite(weight))
    throw std::invalid_argument("cost '" + name_ + "': weight must be finite and ≥ 0, got " + std::to_string(weight));
}

}  // namespace cfmpc
