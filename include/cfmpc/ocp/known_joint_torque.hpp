#pragma once
// A joint torque the plant applies beyond the command and the predicted contacts, known before the
// solve and held over the horizon: the disturbance d̂ of offset-free MPC
// (estimation/disturbance_estimator.hpp), the torque the model does not explain. The nodes' dynamics
// take τ = u + d̂ (eqs. 3–4 with τ_c = u + d̂), and the control cost's gravity reference g(q) becomes
// g(q) − d̂: the torque that holds the arm is what its model misses too. d̂ is constant over the
// horizon, so no derivative changes. Shared by every node, as the contact set is; inactive until set
// (the paper's model), and then the nodes compute exactly what they did without it.

#include <Eigen/Core>

namespace cfmpc {

class KnownJointTorque {
 public:
  explicit KnownJointTorque(int nv) : torque_(Eigen::VectorXd::Zero(nv)) {}

  // d̂ [N m] (nv). Returns false, and changes nothing, on a wrong size or a non-finite value. No
  // allocation.
  bool set(const Eigen::Ref<const Eigen::VectorXd>& torque);
  // Back to none.
  void clear();

  bool active() const { return active_; }
  const Eigen::VectorXd& torque() const { return torque_; }  // zero when inactive
  // The torque, or null when inactive: what the nodes add.
  const Eigen::VectorXd* ifActive() const { return active_ ? &torque_ : nullptr; }

 private:
  Eigen::VectorXd torque_;  // nv [N m]
  bool active_ = false;
};

}  // namespace cfmpc
