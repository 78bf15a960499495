#pragma once
// The world-frame recursions the dynamics algorithms share (Featherstone 2008, ch. 5 and 6, in
// the "spatial" world coordinates; Carpentier & Mansard, RSS 2018, for the derivatives). Private to
// src/dynamics/: inline, because each algorithm runs them once per link inside its own loop.

#include <Eigen/Core>
#include <cmath>

#include "cfmpc/dynamics/point_force.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/spatial/cross.hpp"

namespace cfmpc {
namespace detail {

// Rotation by angle about a unit axis (Rodrigues).
inline Eigen::Matrix3d axisRotation(const Eigen::Vector3d& axis, double angle) {
  const double s = std::sin(angle), c = std::cos(angle), t = 1.0 - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Eigen::Matrix3d R;
  R << t * x * x + c, t * x * y - s * z, t * x * z + s * y,
       t * x * y + s * z, t * y * y + c, t * y * z - s * x,
       t * x * z - s * y, t * y * z + s * x, t * z * z + c;
  return R;
}

// World placement of link k and its joint's world twist S_k, from link k−1's placement. Most
// joints turn about a frame axis with a placement that only translates: then the rotation is two
// columns of the parent's mixed by (cos, sin), not two 3×3 products.
inline void jointStep(const Joint& joint, const Transform& parent, double qk, Transform& placement,
                      Vector6d& motion_subspace) {
  const Eigen::Vector3d joint_origin = parent.act(joint.placement.translation);
  placement.rotation = joint.placement_rotates ? Eigen::Matrix3d(parent.rotation * joint.placement.rotation)
                                               : parent.rotation;
  const int k = joint.axis_index;
  const Eigen::Vector3d axis_world =
      k >= 0 ? Eigen::Vector3d(joint.axis_sign * placement.rotation.col(k)) : Eigen::Vector3d(placement.rotation * joint.axis);
  if (joint.type == JointType::Revolute) {
    if (k >= 0) {
      const double c = std::cos(qk), s = joint.axis_sign * std::sin(qk);
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const Eigen::Vector3d ci = placement.rotation.col(i), cj = placement.rotation.col(j);
      placement.rotation.col(i) = c * ci + s * cj;
      placement.rotation.col(j) = c * cj - s * ci;
    } else {
      placement.rotation = placement.rotation * axisRotation(joint.axis, qk);
    }
    placement.translation = joint_origin;
    // A rotation about an axis through p, taken at the world origin: (p × ω; ω).
    motion_subspace.head<3>() = joint_origin.cross(axis_world);
    motion_subspace.tail<3>() = axis_world;
  } else {
    placement.translation = joint_origin + axis_world * qk;
    motion_subspace.head<3>() = axis_world;
    motion_subspace.tail<3>().setZero();
  }
}

// h = I m for a world-axes inertia (mass m, com c, I_c about com):
// linear m (v − c × ω), angular I_c ω + c × linear.
// In scalars, each entry bracketed as the Eigen form it replaced (a cross product (a₁b₂ − a₂b₁, …); the
// 3 x 3 product's rows 0 and 1 summed in order, row 2 by halves, as Eigen's lazy product evaluates a pair
// of rows and then the odd one), so that its Vector3d temporaries are not stored and reloaded
// (tests/dynamics/test_coriolis_matrix.cpp compares it with the Eigen form bit for bit).
inline Vector6d inertiaTimes(const Inertia& I, const Vector6d& motion) {
  const double c0 = I.com(0), c1 = I.com(1), c2 = I.com(2);
  const double w0 = motion(3), w1 = motion(4), w2 = motion(5);
  const double l0 = I.mass * (motion(0) - (c1 * w2 - c2 * w1));
  const double l1 = I.mass * (motion(1) - (c2 * w0 - c0 * w2));
  const double l2 = I.mass * (motion(2) - (c0 * w1 - c1 * w0));
  const Eigen::Matrix3d& R = I.rotational_inertia;
  const double r0 = (R(0, 0) * w0 + R(0, 1) * w1) + R(0, 2) * w2;
  const double r1 = (R(1, 0) * w0 + R(1, 1) * w1) + R(1, 2) * w2;
  const double r2 = R(2, 0) * w0 + (R(2, 1) * w1 + R(2, 2) * w2);
  Vector6d out;
  out << l0, l1, l2, r0 + (c1 * l2 - c2 * l1), r1 + (c2 * l0 - c0 * l2), r2 + (c0 * l1 - c1 * l0);
  return out;
}

inline Inertia worldInertia(const Inertia& body, const Transform& placement) {
  return body.transformed(placement);
}

// The forward pass of the RNEA past the kinematics, with the placements and S of link k current
// (forwardKinematics at q): Ṡ, v, a and the link forces f_k = I_k a_k + v_k ×* I_k v_k (Newton–Euler
// in world coordinates: d/dt (I v) = I v̇ + v ×* I v). Gravity enters as a_0 = −g.
inline void rneaForwardFromKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& v,
                                      const Eigen::Ref<const Eigen::VectorXd>& a) {
  data.link_velocity[0].setZero();
  data.link_acceleration[0].head<3>() = -model.gravity();
  data.link_acceleration[0].tail<3>().setZero();
  for (int k = 1; k <= data.n; ++k) {
    const auto K = static_cast<size_t>(k);
    const Vector6d& S = data.motion_subspace[K];
    data.link_velocity[K] = data.link_velocity[K - 1] + S * v(k - 1);
    data.motion_subspace_dot[K] = motionCross(data.link_velocity[K], S);
    data.link_acceleration[K] =
        data.link_acceleration[K - 1] + data.motion_subspace_dot[K] * v(k - 1) + S * a(k - 1);
    data.link_inertia_world[K] = worldInertia(model.link(k).inertia, data.link_placement[K]);
    data.link_momentum[K] = inertiaTimes(data.link_inertia_world[K], data.link_velocity[K]);
    data.link_force[K] = inertiaTimes(data.link_inertia_world[K], data.link_acceleration[K]) +
                         forceCross(data.link_velocity[K], data.link_momentum[K]);
  }
}

// Forward pass of the RNEA: placements and S, then rneaForwardFromKinematics.
inline void rneaForward(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a) {
  data.link_placement[0] = Transform{};
  for (int k = 1; k <= data.n; ++k) {
    const auto K = static_cast<size_t>(k);
    jointStep(model.joint(k), data.link_placement[K - 1], q(k - 1), data.link_placement[K], data.motion_subspace[K]);
  }
  rneaForwardFromKinematics(model, data, v, a);
}

// Accelerations and link forces again, for a new q̈ at the same (q, v): the placements, S, Ṡ, v, the
// world inertias and momenta of rneaForward are reused.
inline void rneaAccelerationPass(Data& data, const Eigen::Ref<const Eigen::VectorXd>& v,
                                 const Eigen::Ref<const Eigen::VectorXd>& a) {
  for (int k = 1; k <= data.n; ++k) {
    const auto K = static_cast<size_t>(k);
    data.link_acceleration[K] = data.link_acceleration[K - 1] + data.motion_subspace_dot[K] * v(k - 1) +
                                data.motion_subspace[K] * a(k - 1);
    data.link_force[K] = inertiaTimes(data.link_inertia_world[K], data.link_acceleration[K]) +
                         forceCross(data.link_velocity[K], data.link_momentum[K]);
  }
}

// f_k −= (λ; r × λ) for each point force: the spatial force of λ applied at world point r.
inline void subtractPointForces(Data& data, PointForces forces) {
  for (const PointForce& pf : forces) {
    const auto K = static_cast<size_t>(pf.link);
    const Eigen::Vector3d r = data.link_placement[K].act(pf.point);
    data.link_force[K].head<3>() -= pf.force;
    data.link_force[K].tail<3>() -= r.cross(pf.force);
  }
}

// Column k of M (and its transpose, row k) above the diagonal and on it: M_ik = S_iᵀ I^c_k S_k for
// i ≤ k, from data.inertia_times_axis[k] = I^c_k S_k.
inline void fillMassMatrixColumn(Data& data, int k) {
  const auto K = static_cast<size_t>(k);
  for (int i = 1; i <= k; ++i) {
    const double Mik = data.motion_subspace[static_cast<size_t>(i)].dot(data.inertia_times_axis[K]);
    data.M(i - 1, k - 1) = Mik;
    data.M(k - 1, i - 1) = Mik;
  }
}

// Backward composite-inertia pass filling data.M (both triangles); assumes placements are current.
inline void compositeInertiaPass(Data& data) {
  for (int k = data.n; k >= 1; --k) {
    const auto K = static_cast<size_t>(k);
    data.subtree_inertia[K] = OriginInertia::of(data.link_inertia_world[K]);
    if (k < data.n) data.subtree_inertia[K] += data.subtree_inertia[K + 1];
    data.inertia_times_axis[K] = data.subtree_inertia[K] * data.motion_subspace[K];
    fillMassMatrixColumn(data, k);
  }
}

}  // namespace detail
}  // namespace cfmpc
