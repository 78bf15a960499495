// See cfmpc/ocp/spring_contact.hpp.

#include "cfmpc/ocp/spring_contact.hpp"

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

SpringContact SpringContact::fromFeedback(const ContactFeedback& feedback, const Transform& link_placement,
                                          double environment_stiffness, double smoothing_force) {
  SpringContact c;
  c.link = feedback.link;
  c.point_in_link = link_placement.inverse().act(feedback.point);
  const double magnitude = feedback.force.norm();
  c.frame_rotation = frameWithZAxis(feedback.force / magnitude);
  c.environment_stiffness = environment_stiffness;
  const Eigen::Vector3d normal = c.frame_rotation.col(2);
  c.stiffness = environment_stiffness * normal * normal.transpose();
  double depth = magnitude / environment_stiffness;
  if (smoothing_force > 0.0) {
    c.smoothing_depth = smoothing_force / environment_stiffness;
    depth -= c.smoothing_depth * c.smoothing_depth / (4.0 * depth);  // φ⁻¹(|λ̃|/k_env)
  }
  c.environment_point = feedback.point + normal * depth;
  return c;
}

}  // namespace cfmpc
