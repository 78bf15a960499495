// See cfmpc/dynamics/rnea.hpp.

#include "cfmpc/dynamics/rnea.hpp"

#include "cfmpc/dynamics/detail/gravity.hpp"
#include "cfmpc/dynamics/detail/recursions.hpp"

namespace cfmpc {

const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a,
                            PointForces forces) {
  assertArgumentSizes("rnea", {{"data", data.n, model.nq()},
                               {"q", q.size(), model.nq()},
                               {"v", v.size(), model.nv()},
                               {"a", a.size(), model.nv()}});
  detail::rneaForward(model, data, q, v, a);
  detail::subtractPointForces(data, forces);
  for (int k = data.n; k >= 1; --k) {
    const auto K = static_cast<size_t>(k);
    data.subtree_force[K] = data.link_force[K];
    if (k < data.n) data.subtree_force[K] += data.subtree_force[K + 1];
    data.tau(k - 1) = data.motion_subspace[K].dot(data.subtree_force[K]);
  }
  return data.tau;
}

const Eigen::VectorXd& nonLinearEffects(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v, PointForces forces) {
  assertArgumentSizes("nonLinearEffects",
                      {{"data", data.n, model.nq()}, {"q", q.size(), model.nq()}, {"v", v.size(), model.nv()}});
  data.scratch.setZero();
  data.nonlinear_effects = rnea(model, data, q, v, data.scratch, forces);
  return data.nonlinear_effects;
}

const Eigen::VectorXd& gravityTorque(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  assertArgumentSizes("gravityTorque", {{"data", data.n, model.nq()}, {"q", q.size(), model.nq()}});
  forwardKinematics(model, data, q);
  detail::gravityPass(model, data, false);
  return data.gravity_torque;
}

const Eigen::VectorXd& gravityTorqueFromKinematics(const Model& model, Data& data) {
  assertArgumentSizes("gravityTorqueFromKinematics", {{"data", data.n, model.nq()}});
  detail::gravityPass(model, data, false);
  return data.gravity_torque;
}

}  // namespace cfmpc
