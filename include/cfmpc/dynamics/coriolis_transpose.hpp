#pragma once
// C(q, v)ᵀ v in O(n), for the momentum observer's ṗ = τ + τ_ext + Cᵀ(q, q̇) q̇ − g(q) (De Luca &
// Mattone, ICRA 2003), where p = M(q) q̇ and Ṁ = C + Cᵀ.
//
// With the world twists V_k, the world link momenta h_k = I_k V_k and the Jacobian J_k = [S_1 … S_k 0]
// of link k, the kinetic energy ½ Σ V_kᵀ I_k V_k gives p = Σ_k J_kᵀ h_k, so
//     ṗ = Σ_k J̇_kᵀ h_k + Σ_k J_kᵀ ḣ_k,
// and ḣ_k = I_k a_k + V_k ×* h_k is the link force of the RNEA without gravity, whose Σ J_kᵀ ḣ_k is
// M q̈ + C q̇. Against ṗ = M q̈ + Ṁ q̇ that leaves Ṁ q̇ − C q̇ = Cᵀ q̇ = Σ_k J̇_kᵀ h_k, and, as the columns
// of J̇_k are Ṡ_i = V_i × S_i (i ≤ k),
//     (Cᵀ v)_i = Ṡ_iᵀ Σ_{k≥i} h_k.
// Ṁ q̇ − C q̇ is one vector whichever C factors the Coriolis term, so this is Cᵀ v for every C with
// Ṁ − 2C skew-symmetric, the Christoffel one among them.

#include <cassert>

#include <Eigen/Core>

#include "cfmpc/dynamics/detail/recursions.hpp"

namespace cfmpc {

// Writes out = C(q, v)ᵀ v (size n) and, in data, the placements, S_k, V_k, Ṡ_k, the world inertias
// and h_k of rneaForward. No allocation.
inline void coriolisTransposeTimesVelocity(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
  assert(q.size() == data.n && v.size() == data.n && out.size() == data.n);
  data.link_placement[0] = Transform{};
  data.link_velocity[0].setZero();
  for (int k = 1; k <= data.n; ++k) {
    const auto K = static_cast<size_t>(k);
    detail::jointStep(model.joint(k), data.link_placement[K - 1], q(k - 1), data.link_placement[K], data.motion_subspace[K]);
    data.link_velocity[K] = data.link_velocity[K - 1] + data.motion_subspace[K] * v(k - 1);
    data.motion_subspace_dot[K] = motionCross(data.link_velocity[K], data.motion_subspace[K]);
    data.link_inertia_world[K] = detail::worldInertia(model.link(k).inertia, data.link_placement[K]);
    data.link_momentum[K] = detail::inertiaTimes(data.link_inertia_world[K], data.link_velocity[K]);
  }
  // The momentum of the subtree from link i outwards, Σ_{k≥i} h_k, in one backward sweep.
  Vector6d subtree_momentum = Vector6d::Zero();
  for (int k = data.n; k >= 1; --k) {
    const auto K = static_cast<size_t>(k);
    subtree_momentum += data.link_momentum[K];
    out(k - 1) = data.motion_subspace_dot[K].dot(subtree_momentum);
  }
}

}  // namespace cfmpc
