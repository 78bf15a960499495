// See cfmpc/ocp/spring_contact.hpp.

#include "cfmpc/ocp/spring_contact.hpp"

#include <algorithm>

namespace cfmpc {

Eigen::Matrix3d frameWithZAxis(const Eigen::Vector3d& z) {
  Eigen::Index least;
  z.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::Unit(least)).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

namespace {

// The spring of every form along `normal` (unit, world), placed so that its normal force at r̃ is
// `normal_force` > 0: r_env = r̃ + n φ⁻¹(λ̃_n / k), φ⁻¹(y) = y − s²/(4y) one-sided, y for the paper's.
SpringContact pressedAlong(const ContactFeedback& feedback, const Transform& link_placement, const Eigen::Vector3d& normal,
                           double normal_force, double environment_stiffness, double smoothing_force) {
  SpringContact c;
  c.link = feedback.link;
  c.point_in_link = link_placement.inverse().act(feedback.point);
  c.frame_rotation = frameWithZAxis(normal);
  c.environment_stiffness = environment_stiffness;
  c.stiffness = environment_stiffness * normal * normal.transpose();
  double depth = normal_force / environment_stiffness;
  if (smoothing_force > 0.0) {
    c.smoothing_depth = smoothing_force / environment_stiffness;
    depth -= c.smoothing_depth * c.smoothing_depth / (4.0 * depth);
  }
  c.environment_point = feedback.point + normal * depth;
  return c;
}

}  // namespace

SpringContact SpringContact::fromFeedback(const ContactFeedback& feedback, const Transform& link_placement,
                                          double environment_stiffness, double smoothing_force) {
  const double magnitude = feedback.force.norm();
  return pressedAlong(feedback, link_placement, feedback.force / magnitude, magnitude, environment_stiffness, smoothing_force);
}

SpringContact SpringContact::withFriction(const ContactFeedback& feedback, const Transform& link_placement,
                                          const Eigen::Vector3d& normal, double environment_stiffness,
                                          double smoothing_force, double tangential_stiffness,
                                          double friction_coefficient, double maximum_stick_ratio) {
  const double normal_force = normal.dot(feedback.force);  // λ̃_n > 0 (the caller's condition)
  SpringContact c = pressedAlong(feedback, link_placement, normal, normal_force, environment_stiffness, smoothing_force);
  c.stiffness = c.frame_rotation * Eigen::Vector3d(tangential_stiffness, tangential_stiffness, environment_stiffness).asDiagonal() *
                c.frame_rotation.transpose();
  c.tangential_stiffness = tangential_stiffness;
  const Eigen::Vector3d tangential_force = feedback.force - normal_force * normal;
  const double tangential = tangential_force.norm();
  c.friction_coefficient = std::max(friction_coefficient, tangential / (maximum_stick_ratio * normal_force));
  const double ratio = tangential / (c.friction_coefficient * normal_force);  // ≤ ρ_max < 1
  // The stick point: the tangential offset whose saturated force is λ̃_t.
  const Eigen::Vector3d stuck_force = tangential_force / std::sqrt(1.0 - ratio * ratio);
  c.environment_point += stuck_force / tangential_stiffness;
  return c;
}

SpringContact SpringContact::sliding(const ContactFeedback& feedback, const Transform& link_placement,
                                     const Eigen::Vector3d& normal, double environment_stiffness, double smoothing_force) {
  const double normal_force = normal.dot(feedback.force);
  SpringContact c = pressedAlong(feedback, link_placement, normal, normal_force, environment_stiffness, smoothing_force);
  c.slides = true;
  c.sliding_friction = (feedback.force - normal_force * normal) / normal_force;
  return c;
}

Eigen::Vector3d SpringContact::frictionalForce(const Eigen::Vector3d& contact_point_world, Eigen::Matrix3d* gradient) const {
  const Eigen::Vector3d n = normal();
  const Eigen::Vector3d offset = environment_point - contact_point_world;
  const double d = n.dot(offset);
  const double root = std::hypot(d, smoothing_depth);
  const double normal_force = environment_stiffness * 0.5 * (d + root);  // λ_n = k_n φ(δ) > 0
  const Eigen::Vector3d stuck = tangential_stiffness * (offset - d * n);  // f_s
  const double cone = friction_coefficient * normal_force;               // c
  const double stuck_squared = stuck.squaredNorm();                     // ρ²
  const double D = std::sqrt(cone * cone + stuck_squared);
  const double share = cone / D;
  if (gradient) {
    const double slope = environment_stiffness * 0.5 * (1.0 + d / root);  // k_n φ'(δ)
    const Eigen::Matrix3d tangent_projector = Eigen::Matrix3d::Identity() - n * n.transpose();
    const double D3 = D * D * D;
    *gradient = -slope * n * n.transpose() - (share * tangential_stiffness) * tangent_projector +
                stuck * ((cone * tangential_stiffness / D3) * stuck - (stuck_squared * friction_coefficient * slope / D3) * n)
                            .transpose();
  }
  return normal_force * n + share * stuck;
}

}  // namespace cfmpc
