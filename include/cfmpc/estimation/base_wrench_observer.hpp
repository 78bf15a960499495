#pragma once
// The external wrench on the arm, from its total momentum and a force/torque sensor under its base:
// the base-side companion of the joints' momentum observer (momentum_observer.hpp), as MCP-EP pairs
// the two (Han and Kim, 2023; the paper's setup has an ATI Omega sensor under the LWR's base).
//
// About the base frame's origin, fixed in an inertial world, the arm's total spatial momentum
// h = Σ_k I_k V_k = A(q) q̇ (links 1..n; the base does not move) obeys Newton–Euler for the whole
// body, with no Coriolis term: ḣ = W_g(q) − W_s + W_ext, where
//  - W_g = (m g; (Σ m_k c_k) × g) is the weight of every link, the base's included (the sensor
//    carries it);
//  - W_s is what the sensor reads, the wrench the arm exerts on its mount (so −W_s acts on the arm);
//  - W_ext = (Σ f_i; Σ r_i × f_i) is the contacts' wrench, a point force f_i at r_i each.
// The residual r = K_O (h − h₀ − ∫(W_g − W_s + r)) then follows ṙ = K_O (W_ext − r), and is
// discretised as the joints' observer is (the trapezoid on W_g, the period's mean of W_s, r explicit):
//     I_k = I_{k−1} + Δ (r_{k−1} − W̄_s,k + ½ (W_g,k−1 + W_g,k)),     r_k = K_O (h_k − h₀ − I_k).
// The weight and the sensor's reading of it cancel before they are accumulated. What the model gets
// wrong (a payload's weight, the sensor's offset) is in r as it is in τ̂_ext: the estimator's tare
// takes out its value at rest (proprioceptive_contact_estimator.hpp).
//
// Cost per update: one CRBA (its composite inertias are A's columns). Sized
// once; update() allocates nothing and throws nothing.

#include <Eigen/Core>

#include "cfmpc/estimation/momentum_observer.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/spatial/cross.hpp"

namespace cfmpc {

class BaseWrenchObserver {
 public:
  // The same settings as the joints' observer (gain K_O, sample period Δ), checked the same way
  // (throws std::invalid_argument naming a bad one). Starts reset at q = 0, v = 0.
  explicit BaseWrenchObserver(const Model& model, const MomentumObserverSettings& settings = {});

  // r = 0, h₀ = A(q) v. Throws std::invalid_argument on sizes other than nq, nv or a non-finite value.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v);
  // One sample: q, v at t_k and the sensor's reading W_s (force [N]; moment [N m] about the base
  // origin, base frame) averaged over the period that just ended. Returns Ŵ_ext = r_k. Sizes other
  // than nq, nv are the caller's bug (asserted); a non-finite value leaves the observer as it was,
  // and ok() false.
  const Vector6d& update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                         const Vector6d& sensor_wrench) noexcept;

  const Vector6d& residual() const { return residual_; }  // Ŵ_ext: force [N]; moment [N m] about the base origin
  // A(q) [6 x nv]: h = A q̇, at the latest accepted sample (column k: the composite inertia of links
  // k..n applied to joint k's twist).
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& momentumMatrix() const { return momentum_matrix_; }
  // W_g(q) at the latest accepted sample: the weight of every link, base included [N; N m].
  const Vector6d& weight() const { return weight_now_; }
  bool ok() const { return ok_; }
  const MomentumObserverSettings& settings() const { return settings_; }

 private:
  // A(q), h = A v and W_g(q) into momentum_matrix_, momentum_, weight_now_.
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v);

  Model model_;
  MomentumObserverSettings settings_;
  Data data_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> momentum_matrix_;
  Vector6d initial_momentum_ = Vector6d::Zero(), momentum_ = Vector6d::Zero(), integral_ = Vector6d::Zero();
  Vector6d weight_ = Vector6d::Zero(), weight_now_ = Vector6d::Zero(), residual_ = Vector6d::Zero();
  bool ok_ = true;
};

}  // namespace cfmpc
