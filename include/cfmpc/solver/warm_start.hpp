#pragma once
// Receding-horizon warm start: after applying u_0 for one control period, the next problem starts
// where node 1 was, so the guess is the last solution moved one node earlier, with the final state
// and control repeated to fill the new last node.

#include <Eigen/Core>
#include <vector>

namespace cfmpc {

// xs_t ← xs_t+1 (t < T), us_t ← us_t+1 (t < T−1); xs_T and us_T−1 keep their values. Copies into
// existing storage, so no allocation. A node whose control size differs from its successor's keeps
// its own control.
void shiftHorizon(std::vector<Eigen::VectorXd>& xs, std::vector<Eigen::VectorXd>& us);

}  // namespace cfmpc
