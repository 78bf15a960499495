#pragma once
// The gravity-only recursion shared by gravityTorque (rnea.hpp) and gravityTorqueDerivatives
// (rnea_derivatives.hpp, where the formulas are derived). Private to src/dynamics/.

#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/spatial/cross.hpp"

namespace cfmpc {
namespace detail {

// The pass of gravityTorqueDerivatives on current kinematics (placements and S of
// forwardKinematics), its derivatives only if asked. Writes data.gravity_torque and, as ∂g/∂q,
// data.dtau_dq.
inline void gravityPass(const Model& model, Data& data, bool with_derivatives) {
  const int n = data.n;
  const Eigen::Vector3d& g = model.gravity();
  double subtree_mass = 0.0;
  Eigen::Vector3d subtree_moment = Eigen::Vector3d::Zero();
  for (int k = n; k >= 1; --k) {
    const auto K = static_cast<size_t>(k);
    const Inertia& body = model.link(k).inertia;
    subtree_mass += body.mass;
    subtree_moment += body.mass * data.link_placement[K].act(body.com);
    const Vector6d& S = data.motion_subspace[K];
    // F = (−m^c g; −h^c × g) in scalars, and g_k = S·F summed as Eigen's Vector6d::dot sums it: F built
    // in memory as scalars and read back as pairs by the dot stalled store forwarding.
    const double f[6] = {-subtree_mass * g(0), -subtree_mass * g(1), -subtree_mass * g(2),
                         -(subtree_moment(1) * g(2) - subtree_moment(2) * g(1)),
                         -(subtree_moment(2) * g(0) - subtree_moment(0) * g(2)),
                         -(subtree_moment(0) * g(1) - subtree_moment(1) * g(0))};
    data.gravity_torque(k - 1) = dotAsEigen(S, f);
    if (!with_derivatives) continue;
    const Vector6d F(f);
    const Eigen::Vector3d w = S.tail<3>();
    const Eigen::Vector3d psi = w.cross(g);
    // The linear part of I^c_k S_k, m^c_k s_k − h^c_k × ω_k, kept for the rows below, and Ψ̈_k.
    data.inertia_times_axis[K].head<3>() = subtree_mass * S.head<3>() - subtree_moment.cross(w);
    data.motion_subspace_ddot[K] << psi, Eigen::Vector3d::Zero();
    Vector6d phi = forceCross(S, F);
    phi.head<3>() += subtree_mass * psi;
    phi.tail<3>() += subtree_moment.cross(psi);
    for (int i = 1; i <= k; ++i) data.dtau_dq(i - 1, k - 1) = data.motion_subspace[static_cast<size_t>(i)].dot(phi);
    for (int i = k + 1; i <= n; ++i)
      data.dtau_dq(i - 1, k - 1) = data.inertia_times_axis[static_cast<size_t>(i)].head<3>().dot(psi);
  }
}

}  // namespace detail

}  // namespace cfmpc
