#pragma once
// The check of contact feedback (messages/contact_feedback.hpp) against the model at the measured
// configuration, before it builds a spring (paper §II-B, eq. 6).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"

namespace cfmpc {

enum class ContactFeedbackStatus {
  Accepted,             // builds a spring contact
  BelowForceThreshold,  // valid, but |λ̃| is too small to define a direction: no spring (see below)
  UnknownLink,          // link outside 1..n
  NonFinite,            // NaN or Inf in r̃ or λ̃
  FarFromLink,          // r̃ farther than allowed from every collision shape of the link
  ExcessiveForce,       // |λ̃| above the plausible maximum
  DuplicateLink,        // a second feedback for a link in the same update
};

const char* toString(ContactFeedbackStatus status);

struct ContactFeedbackLimits {
  // Below this |λ̃| [N] the force direction, which orients the spring (eq. 6), is estimator noise
  // (MCP-EP: 0.01 N RMSE for one contact, 2 N for two); such feedback builds no spring, as if the
  // link were free, instead of dividing by a vanishing norm.
  double minimum_force = 0.5;
  // Above this |λ̃| [N] the feedback is taken as a sensor fault (far above a payload's weight: the
  // LWR's rated 7 kg, the iiwa 14's 14 kg).
  double maximum_force = 500.0;
  // r̃ may lie at most this far [m] from the surface of the link's collision shapes (estimation
  // error and the shapes' own roughness). A link without collision shapes cannot be checked.
  double maximum_distance_from_link = 0.05;
};

// Checks feedback against the model at the measured configuration (after forwardKinematics(q̃)).
ContactFeedbackStatus checkContactFeedback(const Model& model, const Data& kinematics, const ContactFeedback& feedback,
                                           const ContactFeedbackLimits& limits = {});

}  // namespace cfmpc
