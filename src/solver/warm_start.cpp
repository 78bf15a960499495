// See cfmpc/solver/warm_start.hpp.

#include "cfmpc/solver/warm_start.hpp"

namespace cfmpc {

void shiftHorizon(std::vector<Eigen::VectorXd>& xs, std::vector<Eigen::VectorXd>& us) {
  for (size_t t = 0; t + 1 < xs.size(); ++t)
    if (xs[t].size() == xs[t + 1].size()) xs[t] = xs[t + 1];
  for (size_t t = 0; t + 1 < us.size(); ++t)
    if (us[t].size() == us[t + 1].size()) us[t] = us[t + 1];
}

}  // namespace cfmpc
