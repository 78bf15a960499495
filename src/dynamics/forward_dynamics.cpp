// See cfmpc/dynamics/forward_dynamics.hpp.

#include "cfmpc/dynamics/forward_dynamics.hpp"

#include "cfmpc/dynamics/detail/recursions.hpp"

namespace cfmpc {

bool forwardDynamics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& tau,
                     PointForces forces) {
  assertArgumentSizes("forwardDynamics", {{"data", data.n, model.nq()},
                                          {"q", q.size(), model.nq()},
                                          {"v", v.size(), model.nv()},
                                          {"tau", tau.size(), model.nv()}});
  data.scratch.setZero();
  detail::rneaForward(model, data, q, v, data.scratch);
  detail::subtractPointForces(data, forces);
  for (int k = data.n; k >= 1; --k) {
    const auto K = static_cast<size_t>(k);
    data.subtree_force[K] = data.link_force[K];
    if (k < data.n) data.subtree_force[K] += data.subtree_force[K + 1];
    data.nonlinear_effects(k - 1) = data.motion_subspace[K].dot(data.subtree_force[K]);
  }
  detail::compositeInertiaPass(data);
  if (!choleskyFactor(data.M, data.mass_matrix_factor)) return false;
  data.ddq = tau - data.nonlinear_effects;
  choleskySolveInPlace(data.mass_matrix_factor, data.ddq);
  return true;
}

}  // namespace cfmpc
