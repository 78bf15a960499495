#pragma once
// The wrench a fixed-base robot exerts on its mount: what a force/torque sensor between the mount
// and the base link reads (the paper's robot stands on one). w = (f; n), the force and its moment
// about link 0's origin, in link 0's frame, which is the world frame of the algorithms. Newton–Euler
// on the whole robot, base link included, gives
//     w = Σ_{k=0..n} (m_k g; c_k × m_k g) − ḣ + Σ_i (λ_i; r_i × λ_i),
// h the robot's spatial momentum about the origin, λ_i the external point forces at world points
// r_i. At rest without contact, f = m_total g: the robot presses down on its mount.
//
// The moving links' share is minus the spatial force joint 1 passes from link 0 to link 1, which
// the RNEA's backward pass leaves as F_1 = Σ_{k≥1} f_k (data.subtree_force[1]); link 0 adds its own
// weight. Both functions read what an algorithm already left in data and run no recursion, so the
// algorithms on the MPC's path pay nothing for them.

#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/spatial/cross.hpp"

namespace cfmpc {

// After rnea(model, data, q, v, a, forces) (or nonLinearEffects, a = 0) on this data: w at
// (q, v, a) under those forces.
Vector6d baseWrench(const Model& model, const Data& data);

// After forwardDynamics(model, data, q, v, τ, forces) returned true, before another algorithm
// writes this data: w at a = data.ddq. Its bias pass left F_1 at a = 0 and its composite-inertia
// pass I^c_k S_k, so F_1(q̈) = F_1(0) + Σ_k I^c_k S_k q̈_k.
Vector6d baseWrenchAfterForwardDynamics(const Model& model, const Data& data);

}  // namespace cfmpc
