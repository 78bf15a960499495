#pragma once
// Forward dynamics with external point forces: q̈ = M(q)⁻¹ (τ − C(q, v) v − g(q) + Σ J_iᵀ λ_i),
// by one Newton–Euler bias pass, the composite-inertia M and a Cholesky factorization of M.
// (ABA would avoid forming M, but the derivatives need M and M⁻¹ anyway, and for a 7-DOF chain the
// world-frame composite-inertia pass is a handful of 6-vector dot products.)

#include <Eigen/Core>

#include "cfmpc/dynamics/cholesky.hpp"
#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/point_force.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"

namespace cfmpc {

// Writes data.ddq, data.nonlinear_effects, data.M and its Cholesky factor. Returns false, leaving
// data.ddq undefined, if M is not numerically positive definite (a non-finite state, say).
bool forwardDynamics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& tau,
                     PointForces forces = {});

// forwardDynamics at the q of `kinematics`, on which forwardKinematics(model, kinematics, q) ran: its
// placements and S are copied into data, not computed again (a node of the OCP has computed them
// for its contacts and costs). `kinematics` may be `data` itself.
bool forwardDynamicsFromKinematics(const Model& model, Data& data, const Data& kinematics,
                                   const Eigen::Ref<const Eigen::VectorXd>& v,
                                   const Eigen::Ref<const Eigen::VectorXd>& tau, PointForces forces = {});

}  // namespace cfmpc
