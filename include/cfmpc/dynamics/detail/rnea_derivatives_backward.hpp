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
// with ċ = v + ω × c and the world-axes rotational inertia with İ_c = [ω]× I_c − I_c [ω]×:
//   B = ½ [[0, −([m ċ]× + [h_lin]×)], [[m ċ]× − [h_lin]×, A + Aᵀ − m (c ċᵀ + ċ cᵀ) + 2 m (ċ·c) 1 − [h_ang]×]],
// A = [ω]× I_c, whose columns are ω × I_c,j ([ω]× I_c − I_c [ω]× = A + Aᵀ for a symmetric I_c;
// [ċ]×[c]× + [c]×[ċ]× = c ċᵀ + ċ cᵀ − 2 (ċ·c) 1).
// Entry by entry in scalars, in place: Eigen's 3 x 3 temporaries (skew matrices, outer products) were
// written as scalars and read back as pairs, which stalls store forwarding. Each entry is the same
// expression, bracketed as Eigen evaluated it (tests/dynamics/test_coriolis_matrix.cpp keeps the Eigen
// form and compares bit for bit): a cross product (a₁b₂ − a₂b₁, …), the dot ċ·c as (ċ₀c₀ + ċ₁c₁) + ċ₂c₂,
// the skew matrices' zeros and negations as written (−0.5 (0 + 0) is −0).
inline void coriolisMatrix(const Inertia& I, const Vector6d& velocity, const Vector6d& momentum, Matrix6d& B) {
  const double w0 = velocity(3), w1 = velocity(4), w2 = velocity(5);
  const double c0 = I.com(0), c1 = I.com(1), c2 = I.com(2);
  const double m = I.mass;
  // ċ = v + ω × c
  const double cd0 = velocity(0) + (w1 * c2 - w2 * c1);
  const double cd1 = velocity(1) + (w2 * c0 - w0 * c2);
  const double cd2 = velocity(2) + (w0 * c1 - w1 * c0);
  const Eigen::Matrix3d& Ic = I.rotational_inertia;
  double A[3][3];  // A[i][j] = (ω × I_c,j)_i
  for (int j = 0; j < 3; ++j) {
    A[0][j] = w1 * Ic(2, j) - w2 * Ic(1, j);
    A[1][j] = w2 * Ic(0, j) - w0 * Ic(2, j);
    A[2][j] = w0 * Ic(1, j) - w1 * Ic(0, j);
  }
  const double c[3] = {c0, c1, c2}, cd[3] = {cd0, cd1, cd2};
  double br[3][3];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) br[i][j] = (A[i][j] + A[j][i]) - m * (c[i] * cd[j] + cd[i] * c[j]);
  const double diagonal = 2.0 * m * ((cd0 * c0 + cd1 * c1) + cd2 * c2);
  for (int i = 0; i < 3; ++i) br[i][i] += diagonal;
  // − [h_ang]×, zeros on the diagonal
  const double ha0 = momentum(3), ha1 = momentum(4), ha2 = momentum(5);
  br[0][0] -= 0.0, br[0][1] -= -ha2, br[0][2] -= ha1;
  br[1][0] -= ha2, br[1][1] -= 0.0, br[1][2] -= -ha0;
  br[2][0] -= -ha1, br[2][1] -= ha0, br[2][2] -= 0.0;
  // [m ċ]× and [h_lin]×, entry (i, j) of skew(x) being 0, −x₂, x₁ / x₂, 0, −x₀ / −x₁, x₀, 0 by rows.
  const double mc0 = m * cd0, mc1 = m * cd1, mc2 = m * cd2;
  const double h0 = momentum(0), h1 = momentum(1), h2 = momentum(2);
  const double skew_mc[3][3] = {{0.0, -mc2, mc1}, {mc2, 0.0, -mc0}, {-mc1, mc0, 0.0}};
  const double skew_h[3][3] = {{0.0, -h2, h1}, {h2, 0.0, -h0}, {-h1, h0, 0.0}};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      B(i, j) = 0.0;
      B(i, j + 3) = -0.5 * (skew_mc[i][j] + skew_h[i][j]);
      B(i + 3, j) = 0.5 * (skew_mc[i][j] - skew_h[i][j]);
      B(i + 3, j + 3) = 0.5 * br[i][j];
    }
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
