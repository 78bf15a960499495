#pragma once
// A plant's step as Python sees it: a copy, because the C++ PlantStep and its spans are valid only
// until the plant's next step() or reset().

#include <Eigen/Core>
#include <vector>

#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/messages/true_contact.hpp"
#include "cfmpc/sim/plant.hpp"

namespace cfmpc_python {

struct StepCopy {
  double time = 0.0;
  cfmpc::PlantStatus status = cfmpc::PlantStatus::Ok;
  Eigen::VectorXd q, v;
  std::vector<cfmpc::TrueContact> contacts;
  std::vector<cfmpc::ContactFeedback> feedback;
  Eigen::VectorXd applied_torque, joint_torque;  // empty where the plant has no report
  Eigen::Matrix<double, 6, 1> base_wrench = Eigen::Matrix<double, 6, 1>::Zero();
  bool any_torque_clamped = false;
};

inline StepCopy copyStep(const cfmpc::PlantStep& step) {
  StepCopy out;
  out.time = step.time;
  out.status = step.status;
  out.q = step.q;
  out.v = step.v;
  out.contacts.assign(step.contacts.begin(), step.contacts.end());
  out.feedback.assign(step.feedback.begin(), step.feedback.end());
  if (step.report) {
    out.applied_torque = step.report->applied_torque;
    out.joint_torque = step.report->joint_torque;
    out.base_wrench = step.report->base_wrench;
    out.any_torque_clamped = step.report->any_torque_clamped;
  }
  return out;
}

}  // namespace cfmpc_python
