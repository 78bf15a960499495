#pragma once
// The joint velocity a torque-controlled arm's controller gets: the encoders' backward difference,
// low-passed at first order,
//     d_k = (q_k − q_{k−1}) / Δ,     v̂_k = v̂_{k−1} + β (d_k − v̂_{k−1}),     β = 1 − e^{−2π f_c Δ}.
// The difference turns an encoder's quantization step s into steps of s/Δ (0.17 rad/s for the LWR's
// 0.01° at 1 kHz); the low-pass trades that noise for lag: a slow motion's velocity is seen
// 1/(2π f_c) + Δ/2 late, and white reading noise of σ leaves β √(2/(2 − β)) σ/Δ on v̂ (the sum of
// the squared impulse response β, −β² (1 − β)^(k−1)).
//
// Sized once; update() allocates nothing and throws nothing.

#include <Eigen/Core>

namespace cfmpc {

struct JointVelocityFilterSettings {
  double cutoff_frequency = 100.0;  // f_c [Hz], the low-pass's −3 dB frequency
  double sample_period = 1e-3;      // Δ [s], the time between update() calls
};

class JointVelocityFilter {
 public:
  // Throws std::invalid_argument naming a bad setting (not finite and > 0; f_c at most the Nyquist
  // frequency 1/(2Δ)) or nq < 1.
  JointVelocityFilter(int nq, const JointVelocityFilterSettings& settings);

  // Starts from readings q (nq) and a known velocity v (the robot's at rest, or its state at start).
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v);
  // One sample Δ after the previous: the encoders' readings q. Returns v̂ [rad/s]; readings of the
  // wrong size or not finite change nothing. No allocation, no throw.
  const Eigen::VectorXd& update(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;
  const Eigen::VectorXd& velocity() const { return velocity_; }
  double gain() const { return beta_; }  // β
  const JointVelocityFilterSettings& settings() const { return settings_; }

 private:
  JointVelocityFilterSettings settings_;
  double beta_ = 1.0;
  Eigen::VectorXd previous_, velocity_;
};

}  // namespace cfmpc
