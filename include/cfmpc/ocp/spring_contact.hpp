#pragma once
// The spring contact model of paper §II-C, eqs. (5)–(9) and (11). From feedback (r̃, λ̃): the contact frame
// {C} sits at r̃ with z along λ̃; ^C K = diag(0, 0, k_env) (6); ^C r_env = ^C K⁻¹ ^C λ̃ = (0, 0, |λ̃|/k_env)
// (7); in the world K = R ^C K Rᵀ (8) and r_env = r̃ + R ^C r_env (9). The contact point r_c is fixed on
// the link where it was felt and moves with forward kinematics; λ(q) = K (r_env − r_c(q)) (5) and
// ∂λ/∂q = −K J(q) (11). Since K has rank one, sliding r_c in the contact plane leaves λ unchanged.
//
// One-sided form (not in the paper; its §V names the vanishing contact as future work). With
// n = R e_z and the depth δ = nᵀ (r_env − r_c), the paper's spring is λ = n k_env δ, which pulls the link
// back once it has left (δ < 0). The one-sided spring is λ = n k_env φ(δ) with the smooth ramp
//     φ(δ) = ½ (δ + √(δ² + s²)),   φ'(δ) = ½ (1 + δ / √(δ² + s²)) ∈ (0, 1),
// s = smoothing_force / k_env: φ → δ deep in contact, φ → 0 away from it, φ(0) = s/2. So
// ∂λ/∂q = −φ'(δ) K J. r_env is placed so that the force at r̃ is still λ̃: δ̃ = φ⁻¹(|λ̃|/k_env) with
// φ⁻¹(y) = y − s²/(4y).

#include <Eigen/Core>
#include <cmath>

#include "cfmpc/ocp/contact_feedback_check.hpp"
#include "cfmpc/spatial/transform.hpp"

namespace cfmpc {

struct SpringContact {
  int link = 1;
  Eigen::Vector3d point_in_link = Eigen::Vector3d::Zero();      // r_c, fixed on the link
  Eigen::Matrix3d frame_rotation = Eigen::Matrix3d::Identity();  // R of {C}: z along λ̃
  double environment_stiffness = 3500.0;                        // k_env [N/m], the paper's value
  Eigen::Matrix3d stiffness = Eigen::Matrix3d::Zero();           // K = R diag(0, 0, k_env) Rᵀ
  Eigen::Vector3d environment_point = Eigen::Vector3d::Zero();   // r_env, world frame
  double smoothing_depth = 0.0;                                  // s [m]; 0: the paper's two-sided spring

  // Builds θ = {K, r_env} from accepted feedback and the link's world placement at feedback time;
  // `smoothing_force` k_env s [N] > 0 makes it one-sided, 0 keeps the paper's spring.
  static SpringContact fromFeedback(const ContactFeedback& feedback, const Transform& link_placement,
                                    double environment_stiffness, double smoothing_force = 0.0);

  bool oneSided() const { return smoothing_depth > 0.0; }
  Eigen::Vector3d normal() const { return frame_rotation.col(2); }
  // δ = nᵀ (r_env − r_c) [m]: how far r_c is pressed past where the spring is relaxed.
  double depth(const Eigen::Vector3d& contact_point_world) const {
    return normal().dot(environment_point - contact_point_world);
  }

  // λ = K (r_env − r_c), or n k_env φ(δ) one-sided, for the contact point's current world position.
  Eigen::Vector3d force(const Eigen::Vector3d& contact_point_world) const {
    if (!oneSided()) return stiffness * (environment_point - contact_point_world);
    const double d = depth(contact_point_world);
    return (environment_stiffness * 0.5 * (d + std::hypot(d, smoothing_depth))) * normal();
  }
  // The factor of −K J in ∂λ/∂q: 1 for the paper's spring, φ'(δ) one-sided.
  double forceSlope(const Eigen::Vector3d& contact_point_world) const {
    if (!oneSided()) return 1.0;
    const double d = depth(contact_point_world);
    return 0.5 * (1.0 + d / std::hypot(d, smoothing_depth));
  }
};

// Any right-handed frame with the given unit z axis: x from the world axis least aligned with z.
Eigen::Matrix3d frameWithZAxis(const Eigen::Vector3d& z);

}  // namespace cfmpc
