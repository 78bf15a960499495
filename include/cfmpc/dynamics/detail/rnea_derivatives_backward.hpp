#pragma once
// The backward sweep of the RNEA derivatives, shared by rneaDerivatives and
// forwardDynamicsDerivatives; the derivation is in cfmpc/dynamics/rnea_derivatives.hpp. Private to
// src/dynamics/, inline like the recursions it follows.

#include <Eigen/Core>

#include "cfmpc/dynamics/detail/recursions.hpp"
#include "cfmpc/dynamics/point_force.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/spatial/cross.hpp"

namespace cfmpc {
namespace detail {

// B_k = ½(İ_k − h_k ×̄), with İ the time derivative of the world inertia: the centre of mass moves
// with ċ = v + ω × c and the world-axes rotational inertia with İ_c = [ω]× I_c − I_c [ω]×.
// Written into B in place rather than returned: the 6×6 result is then not built in a temporary and
// copied into data.subtree_coriolis (the same values, one copy of 36 doubles fewer per link).
inline void coriolisMatrix(const Inertia& I, const Vector6d& velocity, const Vector6d& momentum, Matrix6d& B) {
  const Eigen::Vector3d w = velocity.tail<3>();
  const Eigen::Vector3d c = I.com, c_dot = pointVelocityOf(velocity, I.com);
  // [ω]× I_c − I_c [ω]× = A + Aᵀ with A = [ω]× I_c (I_c symmetric), A's columns ω × I_c,j.
  Eigen::Matrix3d A;
  for (int j = 0; j < 3; ++j) A.col(j) = w.cross(I.rotational_inertia.col(j));
  // [ċ]×[c]× + [c]×[ċ]× = c ċᵀ + ċ cᵀ − 2 (ċ·c) 1.
  Eigen::Matrix3d bottom_right = A + A.transpose() - I.mass * (c * c_dot.transpose() + c_dot * c.transpose());
  bottom_right.diagonal().array() += 2.0 * I.mass * c_dot.dot(c);
  bottom_right -= skew(momentum.tail<3>());
  const Eigen::Matrix3d mCdot = skew(I.mass * c_dot), F = skew(momentum.head<3>());
  B.topLeftCorner<3, 3>().setZero();
  B.topRightCorner<3, 3>() = -0.5 * (mCdot + F);
  B.bottomLeftCorner<3, 3>() = 0.5 * (mCdot - F);
  B.bottomRightCorner<3, 3>() = 0.5 * bottom_right;
}

// The backward sweep of the derivatives, once the forward pass (placements, S, Ṡ, v, a, world
// inertias, momenta and link forces less the point forces) is current. With
// `composite_inertia_current` the composite inertias, I^c_k S_k and M are taken as already computed
// at this q (by forwardDynamics) and not formed again.
inline void rneaDerivativesBackward(Data& data, PointForces forces, bool composite_inertia_current) {
  const int n = data.n;
  const bool with_forces = !forces.empty();
  for (int k = 1; k <= n; ++k) {
    const auto K = static_cast<size_t>(k);
    data.motion_subspace_ddot[K] = motionCross(data.link_acceleration[K], data.motion_subspace[K]) +
                                   motionCross(data.link_velocity[K], data.motion_subspace_dot[K]);
    if (with_forces) data.subtree_point_force_rotation[K].setZero();
  }
  for (const PointForce& pf : forces) {
    const auto K = static_cast<size_t>(pf.link);
    const Eigen::Vector3d r = data.link_placement[K].act(pf.point);
    auto& G = data.subtree_point_force_rotation[K];
    G.topRows<3>() -= skew(pf.force);
    G.bottomRows<3>() -= pf.force * r.transpose();
    G.bottomRows<3>().diagonal().array() += r.dot(pf.force);
  }

  for (int k = n; k >= 1; --k) {
    const auto K = static_cast<size_t>(k);
    const Inertia& Ik = data.link_inertia_world[K];
    data.subtree_force[K] = data.link_force[K];
    coriolisMatrix(Ik, data.link_velocity[K], data.link_momentum[K], data.subtree_coriolis[K]);
    if (!composite_inertia_current) data.subtree_inertia[K] = OriginInertia::of(Ik);
    if (k < n) {
      data.subtree_force[K] += data.subtree_force[K + 1];
      // The top-left 3×3 block of every B_k is +0 (set so above), hence of every B^c_k too: +0 + +0
      // is +0, so that block's nine additions are skipped without changing a bit. Columns 3–5 are
      // contiguous (18 doubles), then the bottom-left block.
      data.subtree_coriolis[K].rightCols<3>() += data.subtree_coriolis[K + 1].rightCols<3>();
      data.subtree_coriolis[K].bottomLeftCorner<3, 3>() += data.subtree_coriolis[K + 1].bottomLeftCorner<3, 3>();
      if (!composite_inertia_current) data.subtree_inertia[K] += data.subtree_inertia[K + 1];
      if (with_forces) data.subtree_point_force_rotation[K] += data.subtree_point_force_rotation[K + 1];
    }
    const Vector6d& S = data.motion_subspace[K];
    const Vector6d& S_dot = data.motion_subspace_dot[K];
    const OriginInertia& Ic = data.subtree_inertia[K];
    const Matrix6d& Bc = data.subtree_coriolis[K];
    const Eigen::Vector3d w = S.tail<3>();
    data.tau(k - 1) = S.dot(data.subtree_force[K]);
    if (!composite_inertia_current) data.inertia_times_axis[K] = Ic * S;
    data.coriolis_t_times_axis[K] = 2.0 * Bc.transpose() * S;
    Vector6d phi_q = forceCross(S, data.subtree_force[K]) + Ic * data.motion_subspace_ddot[K] + 2.0 * (Bc * S_dot);
    if (with_forces) {
      const auto& G = data.subtree_point_force_rotation[K];
      data.point_force_rotation_t_times_axis[K] = G.transpose() * S;
      phi_q += G * w;
    }
    const Vector6d phi_v = 2.0 * (Ic * S_dot + Bc * S);
    for (int i = 1; i <= k; ++i) {
      const Vector6d& Si = data.motion_subspace[static_cast<size_t>(i)];
      data.dtau_dq(i - 1, k - 1) = Si.dot(phi_q);
      data.dtau_dv(i - 1, k - 1) = Si.dot(phi_v);
    }
    for (int i = k + 1; i <= n; ++i) {
      const auto I = static_cast<size_t>(i);
      double dq = data.inertia_times_axis[I].dot(data.motion_subspace_ddot[K]) + data.coriolis_t_times_axis[I].dot(S_dot);
      if (with_forces) dq += data.point_force_rotation_t_times_axis[I].dot(w);
      data.dtau_dq(i - 1, k - 1) = dq;
      data.dtau_dv(i - 1, k - 1) = 2.0 * data.inertia_times_axis[I].dot(S_dot) + data.coriolis_t_times_axis[I].dot(S);
    }
    if (!composite_inertia_current) fillMassMatrixColumn(data, k);
  }
}

}  // namespace detail

}  // namespace cfmpc
