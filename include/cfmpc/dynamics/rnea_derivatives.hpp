#pragma once
// Analytic derivatives of inverse dynamics, ∂τ/∂q and ∂τ/∂v, with external point forces λ held
// fixed in the world while their points move with the links (so ∂(Jᵀλ)/∂q is included).
//
// Derivation (world coordinates, serial chain, 1-DOF joints; the same structure as Carpentier &
// Mansard, RSS 2018, Alg. 1). Perturbing q_j moves every link k ≥ j by the twist S_j. Quantities
// that move with the links (S_i for i > j, I_k) vary covariantly, and their variations cancel in
// τ_i = S_iᵀ F_i. What remains comes from the velocities and accelerations, whose parts from the
// joints before j do not rotate:
//   δv_k = S_j × v_k + Ṡ_j,  δa_k = S_j × a_k + Ψ̈_j − (v_k − v_j) × Ṡ_j,
// with Ṡ_j = v_j × S_j and Ψ̈_j = a_j × S_j + v_j × Ṡ_j, and from the point forces, which do not
// rotate either (each adds the force ω_j × λ at its point r, summed as G_k ω_j). Summing the link
// forces over the subtree with the composite inertia I^c and B^c = Σ ½(İ_k − (I_k v_k)×̄) gives
//   ∂τ_i/∂q_j = S_iᵀ (S_j ×* F_j + I^c_j Ψ̈_j + 2 B^c_j Ṡ_j + G_j ω_j)     for i ≤ j,
//   ∂τ_i/∂q_j = (I^c_i S_i)ᵀ Ψ̈_j + (2 B^cᵀ_i S_i)ᵀ Ṡ_j + (G_iᵀ S_i)ᵀ ω_j  for i > j,
//   ∂τ_i/∂v_j = 2 S_iᵀ (I^c_j Ṡ_j + B^c_j S_j)                            for i ≤ j,
//   ∂τ_i/∂v_j = 2 (I^c_i S_i)ᵀ Ṡ_j + (2 B^cᵀ_i S_i)ᵀ S_j                  for i > j,
// and M_ij = S_iᵀ I^c_max(i,j) S_j on the way.

#include <Eigen/Core>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/point_force.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"

namespace cfmpc {

// Writes data.tau, data.dtau_dq, data.dtau_dv and data.M at (q, v, a) with the given point forces.
void rneaDerivatives(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a,
                     PointForces forces = {});

// g(q) and ∂g/∂q, the special case v = 0, a = 0 of rneaDerivatives: then every link accelerates by
// a_0 = (−g; 0), Ṡ = 0, B = 0 and Ψ̈_j = a_0 × S_j = (ω_j × g; 0) is a pure linear motion, so only the
// subtree masses m^c and first moments h^c = Σ m c enter:
//   F_j = (−m^c_j g; −h^c_j × g),  Φ_j = S_j ×* F_j + (m^c_j ψ_j; h^c_j × ψ_j),  ψ_j = ω_j × g,
//   ∂g_i/∂q_j = S_iᵀ Φ_j (i ≤ j),  (m^c_i s_i − h^c_i × ω_i)ᵀ ψ_j (i > j; s_i, ω_i the parts of S_i).
// Writes data.gravity_torque and, as ∂g/∂q, data.dtau_dq.
void gravityTorqueDerivatives(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

// The same after forwardKinematics(q) on this data, which it does not repeat: for a caller that
// already needed the kinematics at q (the OCP's nodes).
void gravityTorqueDerivativesFromKinematics(const Model& model, Data& data);

}  // namespace cfmpc
