// See cfmpc/ocp/contact_feedback_check.hpp.

#include "cfmpc/ocp/contact_feedback_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cfmpc {

const char* toString(ContactFeedbackStatus status) {
  switch (status) {
    case ContactFeedbackStatus::Accepted: return "accepted";
    case ContactFeedbackStatus::BelowForceThreshold: return "below force threshold";
    case ContactFeedbackStatus::UnknownLink: return "unknown link";
    case ContactFeedbackStatus::NonFinite: return "non-finite point or force";
    case ContactFeedbackStatus::FarFromLink: return "point far from the link";
    case ContactFeedbackStatus::ExcessiveForce: return "excessive force";
    case ContactFeedbackStatus::DuplicateLink: return "duplicate feedback for the link";
  }
  return "unknown";
}

ContactFeedbackStatus checkContactFeedback(const Model& model, const Data& kinematics, const ContactFeedback& feedback,
                                           const ContactFeedbackLimits& limits) {
  if (feedback.link < 1 || feedback.link > model.nq()) return ContactFeedbackStatus::UnknownLink;
  if (!feedback.point.allFinite() || !feedback.force.allFinite()) return ContactFeedbackStatus::NonFinite;
  const double magnitude = feedback.force.norm();
  if (magnitude > limits.maximum_force) return ContactFeedbackStatus::ExcessiveForce;
  const auto& shapes = model.link(feedback.link).collision_shapes;
  if (!shapes.empty()) {
    const Eigen::Vector3d p = kinematics.link_placement[static_cast<size_t>(feedback.link)].inverse().act(feedback.point);
    double distance = std::numeric_limits<double>::infinity();
    for (const CollisionShape& shape : shapes) distance = std::min(distance, std::abs(shape.signedDistance(p)));
    if (distance > limits.maximum_distance_from_link) return ContactFeedbackStatus::FarFromLink;
  }
  if (magnitude < limits.minimum_force) return ContactFeedbackStatus::BelowForceThreshold;
  return ContactFeedbackStatus::Accepted;
}

}  // namespace cfmpc
