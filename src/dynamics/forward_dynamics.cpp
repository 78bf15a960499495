// See cfmpc/dynamics/forward_dynamics.hpp.

#include "cfmpc/dynamics/forward_dynamics.hpp"

#include "cfmpc/dynamics/detail/recursions.hpp"

namespace cfmpc {

namespace {

// forwardDynamics once the placements and S in data are current.
bool forwardDynamicsPastKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& v,
                                   const Eigen::Ref<const Eigen::VectorXd>& tau, PointForces forces) {
  data.scratch.setZero();
  detail::rneaForwardFromKinematics(model, data, v, data.scratch);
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

}  // namespace

bool forwardDynamics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& tau,
                     PointForces forces) {
  assertArgumentSizes("forwardDynamics", {{"data", data.n, model.nq()},
                                          {"q", q.size(), model.nq()},
                                          {"v", v.size(), model.nv()},
                                          {"tau", tau.size(), model.nv()}});
  forwardKinematics(model, data, q);
  return forwardDynamicsPastKinematics(model, data, v, tau, forces);
}

bool forwardDynamicsFromKinematics(const Model& model, Data& data, const Data& kinematics,
                                   const Eigen::Ref<const Eigen::VectorXd>& v,
                                   const Eigen::Ref<const Eigen::VectorXd>& tau, PointForces forces) {
  assertArgumentSizes("forwardDynamicsFromKinematics", {{"data", data.n, model.nq()},
                                                        {"kinematics", kinematics.n, model.nq()},
                                                        {"v", v.size(), model.nv()},
                                                        {"tau", tau.size(), model.nv()}});
  if (&kinematics != &data) {
    for (size_t k = 0; k < data.link_placement.size(); ++k) {
      data.link_placement[k] = kinematics.link_placement[k];
      data.motion_subspace[k] = kinematics.motion_subspace[k];
    }
  }
  return forwardDynamicsPastKinematics(model, data, v, tau, forces);
}

}  // namespace cfmpc
