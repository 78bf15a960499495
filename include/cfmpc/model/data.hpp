#pragma once
// Workspace of the dynamics algorithms for one Model: everything is sized here, once, so that no
// algorithm allocates. World-frame spatial quantities are indexed by link (0 = base, 1..n).

#include <Eigen/Core>
#include <vector>

#include "cfmpc/model/model.hpp"
#include "cfmpc/spatial/cross.hpp"
#include "cfmpc/spatial/inertia.hpp"
#include "cfmpc/spatial/transform.hpp"

namespace cfmpc {

struct Data {
  explicit Data(const Model& model);

  int n;                                         // number of joints
  std::vector<Transform> link_placement;         // n+1, world pose of each link frame
  std::vector<Vector6d> motion_subspace;         // n+1, S_k: joint k's axis as a world twist
  std::vector<Vector6d> motion_subspace_dot;     // n+1, Ṡ_k = v_k × S_k
  std::vector<Vector6d> motion_subspace_ddot;    // n+1, Ψ̈_k = a_k × S_k + v_k × Ṡ_k
  std::vector<Vector6d> link_velocity;           // n+1, world twist of each link
  std::vector<Vector6d> link_acceleration;       // n+1, d/dt of link_velocity, gravity as a_0 = (−g; 0)
  std::vector<Inertia> link_inertia_world;       // n+1, inertia about world axes
  std::vector<Vector6d> link_momentum;           // n+1, h_k = I_k v_k
  std::vector<Vector6d> link_force;              // n+1, f_k = I_k a_k + v_k ×* h_k − f_ext,k
  std::vector<Vector6d> subtree_force;           // n+1, F_k = Σ_{j≥k} f_j
  std::vector<OriginInertia> subtree_inertia;    // n+1, composite inertia Σ_{j≥k} I_j
  std::vector<Matrix6d> subtree_coriolis;        // n+1, composite of B_k = ½(İ_k − h_k ×̄)
  std::vector<Eigen::Matrix<double, 6, 3>> subtree_point_force_rotation;  // n+1, G_k (see rnea_derivatives.hpp)
  std::vector<Vector6d> inertia_times_axis;      // n+1, Ic_k S_k
  std::vector<Vector6d> coriolis_t_times_axis;   // n+1, 2 Bc_kᵀ S_k
  std::vector<Eigen::Vector3d> point_force_rotation_t_times_axis;  // n+1, G_kᵀ S_k

  Eigen::VectorXd tau;             // n, joint torque (RNEA output)
  Eigen::VectorXd nonlinear_effects;  // n, C(q, v) v + g(q) − Σ Jᵀ λ
  Eigen::VectorXd gravity_torque;  // n, g(q)
  Eigen::VectorXd ddq;             // n, forward-dynamics acceleration
  Eigen::MatrixXd M;               // n x n, joint-space inertia (full, symmetric)
  Eigen::MatrixXd mass_matrix_factor;  // n x n, lower triangle: L with M = L Lᵀ (from forwardDynamics)
  Eigen::MatrixXd inverse_factor;      // n x n, lower triangle: L⁻¹
  Eigen::MatrixXd Minv;            // n x n, M⁻¹ = ∂q̈/∂τ
  Eigen::MatrixXd dtau_dq;         // n x n, ∂τ/∂q of RNEA (point forces held fixed in world)
  Eigen::MatrixXd dtau_dv;         // n x n, ∂τ/∂v of RNEA
  Eigen::MatrixXd ddq_dq;          // n x n, ∂q̈/∂q of forward dynamics
  Eigen::MatrixXd ddq_dv;          // n x n, ∂q̈/∂v of forward dynamics
  Eigen::VectorXd scratch;         // n
};

}  // namespace cfmpc
