// See cfmpc/core/action_model.hpp.

#include "cfmpc/core/action_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cfmpc {

void ActionModel::setControlLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (lower.size() != nu_ || upper.size() != nu_)
    throw std::invalid_argument("control limits: expected size " + std::to_string(nu_) + ", got " +
                                std::to_string(lower.size()) + " and " + std::to_string(upper.size()));
  for (int i = 0; i < nu_; ++i)
    if (std::isnan(lower(i)) || std::isnan(upper(i)) || lower(i) > upper(i))
      throw std::invalid_argument("control limits: empty or NaN bound on control " + std::to_string(i) + ": [" +
                                  std::to_string(lower(i)) + ", " + std::to_string(upper(i)) + "]");
  control_lower_ = lower;
  control_upper_ = upper;
}

}  // namespace cfmpc
