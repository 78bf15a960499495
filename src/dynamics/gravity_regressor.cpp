// See cfmpc/dynamics/gravity_regressor.hpp.

#include "cfmpc/dynamics/gravity_regressor.hpp"

#include "cfmpc/dynamics/argument_size.hpp"
#include "cfmpc/spatial/cross.hpp"

namespace cfmpc {

void gravityRegressor(const Model& model, const Data& data, const std::vector<int>& links,
                      Eigen::Ref<Eigen::MatrixXd> regressor) {
  assertArgumentSizes("gravityRegressor", {{"data", data.n, model.nq()},
                                           {"regressor (rows)", regressor.rows(), model.nv()},
                                           {"regressor (columns)", regressor.cols(), 4 * static_cast<Eigen::Index>(links.size())}});
  const Eigen::Vector3d& g = model.gravity();
  regressor.setZero();
  for (size_t i = 0; i < links.size(); ++i) {
    const int k = links[i];
    const Transform& pose = data.link_placement[static_cast<size_t>(k)];
    auto Y = regressor.middleCols(4 * static_cast<Eigen::Index>(i), 4);
    // One revolute or prismatic joint per degree of freedom: joint j moves links j..n.
    for (int j = 1; j <= k; ++j) {
      const Vector6d& S = data.motion_subspace[static_cast<size_t>(j)];
      const Eigen::Vector3d omega = S.tail<3>();
      Y(j - 1, 0) = -g.dot(pointVelocityOf(S, pose.translation));
      Y.row(j - 1).tail<3>() = -(pose.rotation.transpose() * g.cross(omega)).transpose();
    }
  }
}

}  // namespace cfmpc
