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

#include <Eigen/Core>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/point_force.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"

namespace cfmpc {

// Writes out = C(q, v)ᵀ v (size n) and, in data, the placements, S_k, V_k, Ṡ_k, the world inertias
// and h_k of rneaForward. No allocation.
void coriolisTransposeTimesVelocity(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out);

}  // namespace cfmpc
