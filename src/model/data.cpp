// See cfmpc/model/data.hpp.

#include "cfmpc/model/data.hpp"

namespace cfmpc {

Data::Data(const Model& model)
    : n(model.nq()),
      link_placement(static_cast<size_t>(model.numLinks())),
      motion_subspace(static_cast<size_t>(model.numLinks()), Vector6d::Zero()),
      motion_subspace_dot(static_cast<size_t>(model.numLinks()), Vector6d::Zero()),
      motion_subspace_ddot(static_cast<size_t>(model.numLinks()), Vector6d::Zero()),
      link_velocity(static_cast<size_t>(model.numLinks()), Vector6d::Zero()),
      link_acceleration(static_cast<size_t>(model.numLinks()), Vector6d::Zero()),
      link_inertia_world(static_cast<size_t>(model.numLinks())),
      link_momentum(static_cast<size_t>(model.numLinks()), Vector6d::Zero()),
      link_force(static_cast<size_t>(model.numLinks()), Vector6d::Zero()),
      subtree_force(static_cast<size_t>(model.numLinks()), Vector6d::Zero()),
      subtree_inertia(static_cast<size_t>(model.numLinks())),
      subtree_coriolis(static_cast<size_t>(model.numLinks()), Matrix6d::Zero()),
      subtree_point_force_rotation(static_cast<size_t>(model.numLinks()), Eigen::Matrix<double, 6, 3>::Zero()),
      inertia_times_axis(static_cast<size_t>(model.numLinks()), Vector6d::Zero()),
      coriolis_t_times_axis(static_cast<size_t>(model.numLinks()), Vector6d::Zero()),
      point_force_rotation_t_times_axis(static_cast<size_t>(model.numLinks()), Eigen::Vector3d::Zero()),
      tau(Eigen::VectorXd::Zero(n)),
      nonlinear_effects(Eigen::VectorXd::Zero(n)),
      gravity_torque(Eigen::VectorXd::Zero(n)),
      ddq(Eigen::VectorXd::Zero(n)),
      M(Eigen::MatrixXd::Zero(n, n)),
      mass_matrix_factor(Eigen::MatrixXd::Zero(n, n)),
      inverse_factor(Eigen::MatrixXd::Zero(n, n)),
      Minv(Eigen::MatrixXd::Zero(n, n)),
      dtau_dq(Eigen::MatrixXd::Zero(n, n)),
      dtau_dv(Eigen::MatrixXd::Zero(n, n)),
      ddq_dq(Eigen::MatrixXd::Zero(n, n)),
      ddq_dv(Eigen::MatrixXd::Zero(n, n)),
      scratch(Eigen::VectorXd::Zero(n)) {}

}  // namespace cfmpc
