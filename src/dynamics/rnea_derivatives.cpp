// See cfmpc/dynamics/rnea_derivatives.hpp.

#include "cfmpc/dynamics/rnea_derivatives.hpp"

#include "cfmpc/dynamics/detail/gravity.hpp"
#include "cfmpc/dynamics/detail/recursions.hpp"
#include "cfmpc/dynamics/detail/rnea_derivatives_backward.hpp"

namespace cfmpc {

void rneaDerivatives(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a,
                     PointForces forces) {
  assertArgumentSizes("rneaDerivatives", {{"data", data.n, model.nq()},
                                          {"q", q.size(), model.nq()},
                                          {"v", v.size(), model.nv()},
                                          {"a", a.size(), model.nv()}});
  detail::rneaForward(model, data, q, v, a);
  detail::subtractPointForces(data, forces);
  detail::rneaDerivativesBackward(data, forces, false);
}

void gravityTorqueDerivatives(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  assertArgumentSizes("gravityTorqueDerivatives", {{"data", data.n, model.nq()}, {"q", q.size(), model.nq()}});
  forwardKinematics(model, data, q);
  detail::gravityPass(model, data, true);
}

void gravityTorqueDerivativesFromKinematics(const Model& model, Data& data) {
  assertArgumentSizes("gravityTorqueDerivativesFromKinematics", {{"data", data.n, model.nq()}});
  detail::gravityPass(model, data, true);
}

}  // namespace cfmpc
