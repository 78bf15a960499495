#pragma once
// Forward kinematics of a serial chain, and the world position, velocity and Jacobians of points
// and frames fixed on its links.

#include <Eigen/Core>
#include <cmath>

#include "cfmpc/dynamics/argument_size.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"

namespace cfmpc {

// Placements of every link and world joint twists S_k.
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

// Also the world twists v_k of every link.
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& v);

// After forwardKinematics: world position of a point given in the link frame.
inline Eigen::Vector3d pointPosition(const Data& data, int link, const Eigen::Vector3d& point_in_link) {
  return data.link_placement[static_cast<size_t>(link)].act(point_in_link);
}

// After forwardKinematics(q, v): world linear velocity of a point fixed on a link.
inline Eigen::Vector3d pointVelocity(const Data& data, int link, const Eigen::Vector3d& point_in_link) {
  return pointVelocityOf(data.link_velocity[static_cast<size_t>(link)], pointPosition(data, link, point_in_link));
}

// After forwardKinematics: J (3 x n) with ṙ = J v for a point fixed on a link, world frame.
template <class Derived>
inline void pointJacobian(const Data& data, int link, const Eigen::Vector3d& point_in_link,
                          const Eigen::MatrixBase<Derived>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<Derived>&>(J_out);
  assertArgumentSizes("pointJacobian", {{"J (rows)", J.rows(), 3}, {"J (columns)", J.cols(), data.n}});
  const Eigen::Vector3d r = pointPosition(data, link, point_in_link);
  for (int k = 1; k <= data.n; ++k)
    J.col(k - 1) = k <= link ? pointVelocityOf(data.motion_subspace[static_cast<size_t>(k)], r) : Eigen::Vector3d::Zero();
}

// After forwardKinematics: world placement of a frame.
inline Transform framePlacement(const Model& model, const Data& data, int frame_index) {
  const Frame& frame = model.frame(frame_index);
  return data.link_placement[static_cast<size_t>(frame.link)] * frame.placement;
}

// After forwardKinematics: J (6 x n) of a frame, world-aligned: rows 0-2 give the linear velocity of
// the frame origin, rows 3-5 the angular velocity, both in world axes.
template <class Derived>
inline void frameJacobian(const Model& model, const Data& data, int frame_index, const Eigen::MatrixBase<Derived>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<Derived>&>(J_out);
  assertArgumentSizes("frameJacobian",
                      {{"data", data.n, model.nq()}, {"J (rows)", J.rows(), 6}, {"J (columns)", J.cols(), model.nv()}});
  const Frame& frame = model.frame(frame_index);
  const Eigen::Vector3d r = data.link_placement[static_cast<size_t>(frame.link)].act(frame.placement.translation);
  for (int k = 1; k <= data.n; ++k) {
    if (k <= frame.link) {
      const Vector6d& S = data.motion_subspace[static_cast<size_t>(k)];
      J.col(k - 1).template head<3>() = pointVelocityOf(S, r);
      J.col(k - 1).template tail<3>() = S.tail<3>();
    } else {
      J.col(k - 1).setZero();
    }
  }
}

}  // namespace cfmpc
