#pragma once
// Analytic derivatives of forward dynamics. Differentiating M q̈ + b(q, v) − Σ Jᵀλ = τ at the
// solution q̈ = FD(q, v, τ) gives ∂q̈/∂q = −M⁻¹ ∂τ/∂q|_{a=q̈}, ∂q̈/∂v = −M⁻¹ ∂τ/∂v|_{a=q̈},
// ∂q̈/∂τ = M⁻¹ (Carpentier & Mansard, RSS 2018, §IV).

#include <Eigen/Core>

#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/rnea_derivatives.hpp"

namespace cfmpc {

// calcDiff of forwardDynamics: assumes forwardDynamics(model, data, q, v, tau, forces) returned true
// on this data with the same arguments, and reuses what it left: kinematics, velocities, world and
// composite inertias, M, its Cholesky factor and q̈. Writes data.ddq_dq, data.ddq_dv, data.Minv, and
// data.dtau_dq, data.dtau_dv at a = q̈. q enters only through what forwardDynamics left; its size is
// checked.
void forwardDynamicsDerivatives(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& v, PointForces forces = {});

}  // namespace cfmpc
