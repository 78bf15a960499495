#pragma once
// The gravity torque is linear in each link's mass and first moment (the parameters a weighing
// identifies, and the only ones gravity sees):
//     g(q) = Σ_k Y_k(q) φ_k,   φ_k = (m_k, h_k) [kg, kg m],   h_k = m_k c_k in link k's frame,
// from g(q) = ∂U/∂q with U = −Σ_k m_k g · c_k(q): for joint j ≤ k, with S_j = (v_j; ω_j) its world
// twist and p_k, R_k link k's pose,
//     ∂U_k/∂q_j = −m_k g · (v_j + ω_j × p_k) − (g × ω_j) · (R_k h_k),
// and 0 for j > k. A payload welded to link k changes φ_k by its own (m, m c); a link's mass off by
// a factor s changes it by (s − 1) φ_k. So an error of the model's gravity is Y(q) Δφ, linear in
// the error of the parameters, whatever caused it.

#include <Eigen/Core>
#include <vector>

#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/spatial/inertia.hpp"

namespace cfmpc {

// (m, m c) of a body, its center of mass c in the body's frame: the four parameters of Y_k.
inline Eigen::Vector4d gravityParameters(const Inertia& inertia) {
  Eigen::Vector4d phi;
  phi << inertia.mass, inertia.mass * inertia.com;
  return phi;
}

// After forwardKinematics(q) on `data`: the columns of Y for the links `links` (1..n, each once), four
// per link in their order, into `regressor` (nv x 4 links.size()). No allocation.
void gravityRegressor(const Model& model, const Data& data, const std::vector<int>& links,
                      Eigen::Ref<Eigen::MatrixXd> regressor);

}  // namespace cfmpc
