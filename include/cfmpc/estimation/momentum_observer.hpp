#pragma once
// The external joint torque by the generalized-momentum observer (De Luca & Mattone, ICRA 2003;
// De Luca, Albu-Schäffer, Haddadin & Hirzinger, IROS 2006). For the plant M q̈ + C q̇ + g = τ + τ_ext
// the momentum p = M(q) q̇ obeys ṗ = τ + τ_ext + β with β = Cᵀ(q, q̇) q̇ − g(q) (Ṁ = C + Cᵀ, see
// dynamics/coriolis_transpose.hpp), which needs q and q̇ but no q̈. The residual
//     r(t) = K_O (p(t) − p(0) − ∫₀ᵗ (τ + β + r) ds)
// then follows ṙ = K_O (τ_ext − r): τ_ext through a first-order lag of bandwidth K_O.
//
// The discretisation, at the samples t_k = k Δ:
//     I_k = I_{k−1} + Δ (τ_k + r_{k−1} + ½ (β_{k−1} + β_k)),     r_k = K_O (p_k − p_0 − I_k).
//  - τ_k is the torque the drives held over (t_{k−1}, t_k]: Δ τ_k is its exact integral.
//  - r enters at r_{k−1}, so that r_k is explicit. With the plant's exact p_k − p_{k−1} =
//    ∫ (τ + τ_ext + β) this gives r_k = (1 − K_O Δ) r_{k−1} + K_O Δ τ̄_ext + K_O ε_k (τ̄_ext the mean
//    over the period, ε_k the quadrature error of β): a discrete lag with pole 1 − K_O Δ, whose step
//    response τ_ext (1 − (1 − K_O Δ)^k) tends to the continuous τ_ext (1 − e^{−K_O t}) as Δ → 0. It is
//    monotone for K_O Δ < 1, which the settings check; it would alternate for 1 < K_O Δ < 2 and
//    diverge beyond.
//  - β is known only at the samples: the trapezoid is the second-order rule on the two of them, with
//    ε_k = −Δ³/12 β̈; the lag passes K_O ε_k with DC gain 1/(K_O Δ), so in free motion the residual
//    stays within max|ε_k|/Δ ≤ Δ²/12 max|β̈|, whatever K_O.
//  - p_k − p_0 is evaluated, not integrated, so the momentum itself never drifts; and τ, β and r are
//    summed before they are accumulated, so that gravity and its compensation (τ ≈ g, β ≈ −g) cancel
//    before rounding.
// A refused (non-finite) sample changes nothing; the next accepted one integrates a single period, so
// the missed period's impulse shows in r as a step of K_O times it, decaying as (1 − K_O Δ)^k.
//
// Cost per update: a CRBA for p = M v, gravityTorque and coriolisTransposeTimesVelocity, each with its
// own forward kinematics. Sized once; update() allocates nothing and throws nothing.

#include <Eigen/Core>

#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"

namespace cfmpc {

struct MomentumObserverSettings {
  double gain = 100.0;          // K_O [1/s], the same on every joint (the residual's bandwidth)
  double sample_period = 1e-3;  // Δ [s], the time between update() calls
};

class MomentumObserver {
 public:
  // Throws std::invalid_argument naming a bad setting: gain and sample_period finite and > 0, and
  // gain * sample_period < 1 (see above). Starts reset at q = 0, v = 0.
  explicit MomentumObserver(const Model& model, const MomentumObserverSettings& settings = {});

  // r = 0, p_0 = M(q) v, and (q, v) as the previous sample. Throws std::invalid_argument on sizes
  // other than nq, nv or a non-finite value.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v);

  // One sample: the measured q, v at t_k and the joint torque tau [N m] that drove the links over the
  // period that just ended (held constant over it). Returns τ̂_ext = r_k. Sizes other than nq, nv, nv
  // are the caller's bug (asserted); a non-finite value leaves the observer as it was, and ok() false.
  const Eigen::VectorXd& update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                                const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept;

  const Eigen::VectorXd& residual() const { return residual_; }  // τ̂_ext [N m], nv
  const Eigen::MatrixXd& inertia() const { return data_.M; }      // M(q) [kg m²], nv x nv, at the latest accepted sample
  bool ok() const { return ok_; }  // false if the last update was refused (non-finite input)
  const MomentumObserverSettings& settings() const { return settings_; }
  const Model& model() const { return model_; }

 private:
  // β = Cᵀ(q, v) v − g(q) into beta_now_ and p = M(q) v into momentum_.
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v);

  Model model_;
  MomentumObserverSettings settings_;
  Data data_;
  Eigen::VectorXd initial_momentum_;  // p_0 [N m s], nv
  Eigen::VectorXd momentum_;          // p_k [N m s], nv
  Eigen::VectorXd integral_;          // I_k [N m s], nv
  Eigen::VectorXd beta_;              // β at the previous accepted sample [N m], nv
  Eigen::VectorXd beta_now_;          // β at this sample [N m], nv
  Eigen::VectorXd residual_;          // r_k [N m], nv
  bool ok_ = true;
};

}  // namespace cfmpc
