// See cfmpc/dynamics/coriolis_transpose.hpp.

#include "cfmpc/dynamics/coriolis_transpose.hpp"

#include "cfmpc/dynamics/detail/recursions.hpp"

namespace cfmpc {

void coriolisTransposeTimesVelocity(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
  assertArgumentSizes("coriolisTransposeTimesVelocity", {{"data", data.n, model.nq()},
                                                         {"q", q.size(), model.nq()},
                                                         {"v", v.size(), model.nv()},
                                                         {"out", out.size(), model.nv()}});
  data.link_placement[0] = Transform{};
  data.link_velocity[0].setZero();
  for (int k = 1; k <= data.n; ++k) {
    const auto K = static_cast<size_t>(k);
    detail::jointStep(model.joint(k), data.link_placement[K - 1], q(k - 1), data.link_placement[K], data.motion_subspace[K]);
    data.link_velocity[K] = data.link_velocity[K - 1] + data.motion_subspace[K] * v(k - 1);
    data.motion_subspace_dot[K] = motionCross(data.link_velocity[K], data.motion_subspace[K]);
    data.link_inertia_world[K] = detail::worldInertia(model.link(k).inertia, data.link_placement[K]);
    data.link_momentum[K] = detail::inertiaTimes(data.link_inertia_world[K], data.link_velocity[K]);
  }
  // The momentum of the subtree from link i outwards, Σ_{k≥i} h_k, in one backward sweep.
  Vector6d subtree_momentum = Vector6d::Zero();
  for (int k = data.n; k >= 1; --k) {
    const auto K = static_cast<size_t>(k);
    subtree_momentum += data.link_momentum[K];
    out(k - 1) = data.motion_subspace_dot[K].dot(subtree_momentum);
  }
}

}  // namespace cfmpc
