#pragma once
// Joint-space inertia by the composite-rigid-body algorithm: M_ij = S_iᵀ I^c_max(i,j) S_j.

#include <Eigen/Core>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/point_force.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"

namespace cfmpc {

// Writes data.M.
const Eigen::MatrixXd& crba(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace cfmpc
