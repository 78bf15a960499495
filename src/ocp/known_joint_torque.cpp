// See cfmpc/ocp/known_joint_torque.hpp.

#include "cfmpc/ocp/known_joint_torque.hpp"

namespace cfmpc {

bool KnownJointTorque::set(const Eigen::Ref<const Eigen::VectorXd>& torque) {
  if (torque.size() != torque_.size() || !torque.allFinite()) return false;
  torque_ = torque;
  active_ = true;
  return true;
}

void KnownJointTorque::clear() {
  torque_.setZero();
  active_ = false;
}

}  // namespace cfmpc
