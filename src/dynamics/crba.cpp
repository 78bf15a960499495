// See cfmpc/dynamics/crba.hpp.

#include "cfmpc/dynamics/crba.hpp"

#include "cfmpc/dynamics/detail/recursions.hpp"

namespace cfmpc {

const Eigen::MatrixXd& crba(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  assertArgumentSizes("crba", {{"data", data.n, model.nq()}, {"q", q.size(), model.nq()}});
  forwardKinematics(model, data, q);
  for (int k = 1; k <= data.n; ++k) {
    const auto K = static_cast<size_t>(k);
    data.link_inertia_world[K] = detail::worldInertia(model.link(k).inertia, data.link_placement[K]);
  }
  detail::compositeInertiaPass(data);
  return data.M;
}

}  // namespace cfmpc
