#pragma once
// The torque the motors can apply: each joint's command clamped to [−τ_max, τ_max], τ_max the
// URDF's effort limit (Model::effortLimit). The one clamp that the OCP's box (eq. 2), the
// controller's commands and safe fallback, the real-time runner and the plants all share.

#include <Eigen/Core>

#include "cfmpc/model/model.hpp"

namespace cfmpc {

// `torque` and `clamped` (both nv) may be the same vector. No allocation.
inline void clampToEffortLimits(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& torque,
                                Eigen::Ref<Eigen::VectorXd> clamped) {
  clamped = torque.cwiseMax(-model.effortLimit()).cwiseMin(model.effortLimit());
}

}  // namespace cfmpc
