// See cfmpc/dynamics/kinematics.hpp.

#include "cfmpc/dynamics/kinematics.hpp"

#include "cfmpc/dynamics/detail/recursions.hpp"

namespace cfmpc {

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  assertArgumentSizes("forwardKinematics", {{"data", data.n, model.nq()}, {"q", q.size(), model.nq()}});
  data.link_placement[0] = Transform{};
  for (int k = 1; k <= data.n; ++k)
    detail::jointStep(model.joint(k), data.link_placement[static_cast<size_t>(k - 1)], q(k - 1),
                      data.link_placement[static_cast<size_t>(k)], data.motion_subspace[static_cast<size_t>(k)]);
}

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& v) {
  assertArgumentSizes("forwardKinematics", {{"v", v.size(), model.nv()}});
  forwardKinematics(model, data, q);
  data.link_velocity[0].setZero();
  for (int k = 1; k <= data.n; ++k) {
    const auto K = static_cast<size_t>(k);
    data.link_velocity[K] = data.link_velocity[K - 1] + data.motion_subspace[K] * v(k - 1);
  }
}

}  // namespace cfmpc
