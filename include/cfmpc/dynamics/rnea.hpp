#pragma once
// Inverse dynamics by the recursive Newton–Euler algorithm:
// τ = M(q) a + C(q, v) v + g(q) − Σ J_i(q)ᵀ λ_i  (paper eqs. 3–4 solved for τ_c).

#include <Eigen/Core>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/point_force.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"

namespace cfmpc {

// Writes data.tau.
const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a,
                            PointForces forces = {});

// Writes data.nonlinear_effects = C(q, v) v + g(q) − Σ Jᵀ λ.
const Eigen::VectorXd& nonLinearEffects(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v, PointForces forces = {});

// Writes data.gravity_torque = g(q), by the subtree masses and first moments alone (see
// gravityTorqueDerivatives in rnea_derivatives.hpp).
const Eigen::VectorXd& gravityTorque(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

// The same after forwardKinematics(q) on this data, which it does not repeat: for a caller that
// already needed the kinematics at q (the OCP's nodes).
const Eigen::VectorXd& gravityTorqueFromKinematics(const Model& model, Data& data);

}  // namespace cfmpc
