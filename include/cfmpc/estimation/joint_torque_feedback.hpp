#pragma once
// The joints' own losses taken out of the command by their torque sensors: the inner loop of a
// torque-controlled arm (the LWR's joint torque controller, Albu-Schäffer, Ott & Hirzinger, IJRR
// 2007), which the MPC's model of rigid links presumes. Between the drive and the link-side sensor
// sit the rotor's inertia, the gear's friction and damping: what the drive applied, u, and what the
// link receives, τ_J, differ by that loss,
//     l = u − τ_J = A q̈ + d q̇ + f(q̇),
// which no gravity parameter takes (its friction flips with the motion) and the links' momentum
// observer never sees (it is driven by τ_J). Measured every period and added to the next command,
//     u_k = u_mpc,k + l̂_k,     l̂_k = l̂_{k−1} + α (l_{k−1} − l̂_{k−1}),   α = 1 − e^{−Δ/τ_l},
// it makes τ_J follow u_mpc, to within what changes in a period and the low-pass: the link side gets
// the torque the plan meant. Its rotor part A q̈ fed back through a lag is a positive feedback of
// acceleration that stays stable: the inertia the drive then meets, M + A (1 − H(jω)) with |H| ≤ 1,
// keeps a real part of at least M. A limit bounds l̂, so that a broken sensor cannot command more.
//
// Sized once; update() allocates nothing and throws nothing.

#include <Eigen/Core>

namespace cfmpc {

struct JointTorqueFeedbackSettings {
  double time_constant = 0.002;  // τ_l [s] of the loss's low-pass
  double limit = 2.0;            // [N m] |l̂| on each joint at most
  double sample_period = 1e-3;   // Δ [s], the time between update() calls
};

class JointTorqueFeedback {
 public:
  // Throws std::invalid_argument naming a bad setting or a size < 1.
  JointTorqueFeedback(int nv, const JointTorqueFeedbackSettings& settings);

  void reset() { loss_.setZero(); }
  // One period: the torque the drives applied over it (after any clamping) and the link-side torque
  // the sensors read over it. A non-finite or wrongly sized input changes nothing (returns false).
  bool update(const Eigen::Ref<const Eigen::VectorXd>& applied, const Eigen::Ref<const Eigen::VectorXd>& joint_torque) noexcept;
  // l̂ [N m], nv: what to add to the next command.
  const Eigen::VectorXd& compensation() const { return loss_; }
  const JointTorqueFeedbackSettings& settings() const { return settings_; }

 private:
  JointTorqueFeedbackSettings settings_;
  double alpha_ = 1.0;
  Eigen::VectorXd loss_;
};

}  // namespace cfmpc
