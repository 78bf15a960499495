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
//
// Friction form (not in the paper; issue 25): a contact that sticks resists a tangential motion too.
// The frame's z is then the contact normal n (the link's surface normal at r̃, not λ̃'s direction), the
// normal force is one-sided as above, λ_n = k_n φ(δ), and the tangential displacement from the stick
// point gives the stuck force f_s = k_t P (r_env − r_c), P = I − n nᵀ, saturated smoothly at the edge
// of the friction cone c = μ λ_n:
//     λ = n λ_n + λ_t,   λ_t = (c / D) f_s,   D = √(c² + |f_s|²),
// so λ_t ≈ f_s while stuck (|f_s| ≪ c) and |λ_t| → c sliding. With ρ² = |f_s|²,
//     ∂λ/∂r_c = −k_n φ' n nᵀ − (c k_t / D) P + f_s (c k_t f_sᵀ − ρ² μ k_n φ' nᵀ) / D³.
// r_env is the stick point placed so that λ(r̃) = λ̃: its tangential offset inverts the saturation,
// |f_s| = |λ̃_t| / √(1 − (|λ̃_t| / c̃)²).
// A contact that slides has no stick point: kinetic friction keeps its measured share t̃ = λ̃_t / λ̃_n
// of the normal force and its direction, λ = (n + t̃) λ_n, ∂λ/∂r_c = −k_n φ' (n + t̃) nᵀ (a rank-one
// stiffness, not symmetric: depth along n, force along λ̃; the paper's spring where n = λ̃ / |λ̃|).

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
  double tangential_stiffness = 0.0;  // k_t [N/m]; 0: normal-only, the paper's (then μ is unused)
  double friction_coefficient = 0.0;  // μ of the predicted cone (> 0 with k_t > 0)
  bool slides = false;                // friction form, sliding: λ = (n + t̃) λ_n
  Eigen::Vector3d sliding_friction = Eigen::Vector3d::Zero();  // t̃ = λ̃_t / λ̃_n, world, ⟂ n

  // Builds θ = {K, r_env} from accepted feedback and the link's world placement at feedback time;
  // `smoothing_force` k_env s [N] > 0 makes it one-sided, 0 keeps the paper's spring.
  static SpringContact fromFeedback(const ContactFeedback& feedback, const Transform& link_placement,
                                    double environment_stiffness, double smoothing_force = 0.0);

  // Friction form: `normal` (unit, world) is the direction the normal force acts in on the link; k_t =
  // `tangential_stiffness`, `friction_coefficient` μ > 0. The cone's μ is raised to |λ̃_t| / (ρ_max λ̃_n)
  // where the feedback lies beyond ρ_max = `maximum_stick_ratio` ∈ (0, 1) of it: a force outside the
  // model's cone says the contact's μ is at least that, and is sliding. Requires one-sided springs
  // (smoothing_force > 0) and λ̃ at less than 90° from `normal`.
  static SpringContact withFriction(const ContactFeedback& feedback, const Transform& link_placement,
                                    const Eigen::Vector3d& normal, double environment_stiffness,
                                    double smoothing_force, double tangential_stiffness,
                                    double friction_coefficient, double maximum_stick_ratio);
  // The friction form of a contact that slides (the same conditions on `normal`): λ(r̃) = λ̃ as well.
  static SpringContact sliding(const ContactFeedback& feedback, const Transform& link_placement,
                               const Eigen::Vector3d& normal, double environment_stiffness, double smoothing_force);

  bool oneSided() const { return smoothing_depth > 0.0; }
  bool frictional() const { return tangential_stiffness > 0.0; }
  Eigen::Vector3d normal() const { return frame_rotation.col(2); }
  // δ = nᵀ (r_env − r_c) [m]: how far r_c is pressed past where the spring is relaxed.
  double depth(const Eigen::Vector3d& contact_point_world) const {
    return normal().dot(environment_point - contact_point_world);
  }

  // λ = K (r_env − r_c), or n k_env φ(δ) one-sided, for the contact point's current world position.
  Eigen::Vector3d force(const Eigen::Vector3d& contact_point_world) const {
    if (frictional()) return frictionalForce(contact_point_world, nullptr);
    if (slides) return (normal() + sliding_friction) * normalForce(contact_point_world);
    if (!oneSided()) return stiffness * (environment_point - contact_point_world);
    return normalForce(contact_point_world) * normal();
  }
  // k_n φ(δ) [N], one-sided.
  double normalForce(const Eigen::Vector3d& contact_point_world) const {
    const double d = depth(contact_point_world);
    return environment_stiffness * 0.5 * (d + std::hypot(d, smoothing_depth));
  }
  // The factor of −K J in ∂λ/∂q: 1 for the paper's spring, φ'(δ) one-sided.
  double forceSlope(const Eigen::Vector3d& contact_point_world) const {
    if (!oneSided()) return 1.0;
    const double d = depth(contact_point_world);
    return 0.5 * (1.0 + d / std::hypot(d, smoothing_depth));
  }
  // ∂λ/∂r_c, 3 x 3 (so that ∂λ/∂q = ∂λ/∂r_c J): −K, −φ'(δ) K one-sided, the friction form's above.
  Eigen::Matrix3d forceGradient(const Eigen::Vector3d& contact_point_world) const {
    if (slides)
      return -(environment_stiffness * forceSlope(contact_point_world)) * (normal() + sliding_friction) * normal().transpose();
    if (!frictional()) return -forceSlope(contact_point_world) * stiffness;
    Eigen::Matrix3d gradient;
    frictionalForce(contact_point_world, &gradient);
    return gradient;
  }

 private:
  Eigen::Vector3d frictionalForce(const Eigen::Vector3d& contact_point_world, Eigen::Matrix3d* gradient) const;
};

// Any right-handed frame with the given unit z axis: x from the world axis least aligned with z.
Eigen::Matrix3d frameWithZAxis(const Eigen::Vector3d& z);

}  // namespace cfmpc
