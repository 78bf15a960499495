#pragma once
// The arm's gravity as it really is, identified from the torque its model's gravity misses: the
// errors of the masses and first moments of some links (dynamics/gravity_regressor.hpp), for an
// unknown payload (the flange's link) or links heavier than the datasheet (every link). A sample is
// a configuration q and the gravity error e(q) = g_true(q) − g(q) there, which is
//  - at rest: the measured joint torque less the model's g(q) (an industrial arm's load-data
//    determination: a few static poses);
//  - in free motion: −τ̂ of a momentum observer driven by the applied torque, less what the fed-back
//    contacts explain (estimation/disturbance_estimator.hpp).
// e = Y(q) Δφ is linear in the parameters' errors Δφ, so the estimate is the least-squares one with a
// Gaussian prior Δφ ~ N(0, Σ₀) (ridge): in the directions the samples do not excite (a first moment
// along a joint's axis, say, which gravity never sees at those configurations) it stays at the prior's
// zero, where it changes no torque the samples could check. The prior is the arm's tolerance: each
// link's mass within a fraction of the datasheet's, and on the payload's link a payload of up to
// a few kilograms anywhere near the flange. At one configuration the seven joint torques cannot tell
// 4 n parameters apart; the prior decides how an error is shared between them, and the error is
// explained only as far as errors that size can explain it. Kept in information form, the memory of
// the online mode forgets toward the prior, never below it, so that the estimate cannot wind up in
// a direction that motion stops exciting:
//     Λ ← f Λ + (1 − f) Λ₀ + Yᵀ Y / σ²,   η ← f η + Yᵀ e / σ²,   Δφ = Λ⁻¹ η,   f = e^(−elapsed/memory).
// A static identification is memory 0 (f = 1): every sample weighs alike. A load-data determination
// done before (settings.calibration: samples at rest, a few poses) is part of the prior: Λ₀ and η₀
// hold it, the estimate starts from it and the memory forgets toward it, never below it.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"

namespace cfmpc {

// A configuration q at rest and the gravity error e = g_true(q) − g(q) measured there.
struct GravitySample {
  Eigen::VectorXd q;              // nq [rad]
  Eigen::VectorXd gravity_error;  // nv [N m]
};

struct GravityParameterSettings {
  // The links whose mass and first moment are identified (1..n, each once): {n} for a payload at the
  // flange, 1..n for every link's. Not empty.
  std::vector<int> links;
  // The prior, σ of each link's errors: a fraction of its mass, and that fraction of its first
  // moment and of its mass times `center_tolerance` (the datasheet's center of mass is uncertain too).
  double mass_tolerance = 0.1;       // [-]
  double center_tolerance = 0.02;    // [m]
  // On `payload_link` (0: none; it must be among `links`) a payload besides: σ of its mass and of
  // its first moment, added in quadrature.
  int payload_link = 0;
  double payload_mass_prior = 2.0;    // [kg]
  double payload_moment_prior = 0.2;  // [kg m]: 2 kg within 10 cm
  double torque_noise = 0.1;   // σ [N m] of a sample's error on each joint
  double memory = 0.0;         // [s] of the online estimate; 0: samples never forgotten (static)
  // A load-data determination's samples at rest (scenario/gravity_calibration.hpp measures them):
  // taken into the prior, never forgotten. Empty: the tolerance alone.
  std::vector<GravitySample> calibration;
};

// A payload (or a link's mass error) as a point mass: its mass and center, link frame.
struct PayloadEstimate {
  int link = 0;
  double mass = 0.0;                                  // [kg]
  Eigen::Vector3d center = Eigen::Vector3d::Zero();   // [m], the first moment over the mass (0 if the mass is)
  double mass_sigma = 0.0;                            // [kg], the estimate's standard deviation
  Eigen::Vector3d moment_sigma = Eigen::Vector3d::Zero();  // [kg m], of the first moment m c
};

class GravityParameterEstimator {
 public:
  // Throws std::invalid_argument naming a bad setting: links empty, repeated or outside 1..n, a prior
  // or noise not finite and > 0, a memory not finite and ≥ 0, a calibration sample of the wrong size
  // or not finite.
  GravityParameterEstimator(const Model& model, const GravityParameterSettings& settings);

  // Back to the prior: Δφ = 0, or the calibration's estimate.
  void reset();

  // One sample: the gravity error e [N m] (nv) at q (nq); `elapsed` [s] since the previous sample, what
  // the memory forgets (ignored when memory is 0). A non-finite sample is refused (returns false) and
  // changes nothing. No allocation.
  bool add(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& gravity_error,
           double elapsed = 0.0) noexcept;

  // Δφ: (Δm, Δh) per link of settings().links, in their order [kg, kg m].
  const Eigen::VectorXd& parameters() const { return parameters_; }
  // Σ = Λ⁻¹, the estimate's covariance (allocates: not for the real-time path).
  Eigen::MatrixXd covariance() const;
  // √diag(Σ), each parameter's standard deviation, current after every add. No allocation.
  const Eigen::VectorXd& standardDeviations() const { return sigma_; }
  // The gravity error the estimate predicts at q, Y(q) Δφ [N m] (nv). No allocation.
  const Eigen::VectorXd& gravityError(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;
  // σ of that prediction, √diag(Y(q) Σ Y(q)ᵀ) [N m] (nv): what the samples know of the torque at q,
  // where each parameter alone may be known poorly (a link's mass and its neighbour's at the same
  // point are known only together). No allocation.
  const Eigen::VectorXd& gravityErrorDeviation(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;
  // Whether the gravity error predicted at q is beyond `threshold` times its σ on some joint: what
  // the samples know is the torque, not each parameter alone. No allocation.
  bool significantAt(const Eigen::Ref<const Eigen::VectorXd>& q, double threshold) noexcept;
  // The same for other parameters (p = 4 links): Y(q) φ. No allocation.
  const Eigen::VectorXd& gravityErrorOf(const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& parameters) noexcept;
  // The error of links()[i] as a point mass (allocates).
  PayloadEstimate payload(size_t i) const;

  int samples() const { return samples_; }
  const GravityParameterSettings& settings() const { return settings_; }
  const Model& model() const { return model_; }

 private:
  void solve();
  // Y(q), computed once per configuration: the predictions, their σ and a sample at one q share it.
  const Eigen::MatrixXd& regressorAt(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;
  // Λ += Yᵀ Y / σ², η += Yᵀ e / σ² for the sample (q, e).
  void accumulate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& gravity_error,
                  Eigen::MatrixXd& information, Eigen::VectorXd& information_vector) noexcept;

  Model model_;
  GravityParameterSettings settings_;
  Data data_;
  Eigen::MatrixXd regressor_;         // nv x p, Y(q) at regressor_q_
  Eigen::VectorXd regressor_q_;       // nq, the configuration regressor_ is of
  bool regressor_valid_ = false;
  Eigen::MatrixXd prior_information_;  // p x p, Λ₀ = Σ₀⁻¹ and the calibration's information
  Eigen::VectorXd prior_information_vector_;  // p, η₀: the calibration's (0 without)
  Eigen::MatrixXd information_;        // p x p, Λ
  Eigen::VectorXd information_vector_;  // p, η
  Eigen::VectorXd parameters_;         // p, Δφ
  Eigen::VectorXd prediction_;         // nv, Y(q) Δφ
  Eigen::VectorXd sigma_;              // p, √diag(Λ⁻¹)
  Eigen::VectorXd unit_;               // p, scratch: a column of L⁻¹
  Eigen::VectorXd deviation_;          // nv, √diag(Y Σ Yᵀ)
  Eigen::LLT<Eigen::MatrixXd> factor_;  // of Λ
  int samples_ = 0;
};

// Whether identified errors (Δm, Δh) on the payload link are a payload: a positive mass whose center
// Δh/Δm lies within twice the prior's reach (payload_moment_prior / payload_mass_prior) of the
// link's origin. A mass near zero would put its point metres away, and its inertia with it.
bool isPayload(double mass_error, const Eigen::Vector3d& moment_error, const GravityParameterSettings& settings) noexcept;

// Link `link`'s inertia with identified errors (Δm, Δh) of its mass and first moment, for a model
// that is to weigh what the samples say: on the payload link where isPayload, a point mass Δm at
// Δh/Δm added to the nominal body; else the body's own mass and center moved, m' = m + Δm
// and c' = (m c + Δh)/m', its rotational inertia scaled by m'/m (the mass scales, the shape stays).
// m' is held at no less than half of m: a fit that halves a link is no mass error. Gravity, linear in
// (m, m c), is then exactly the identified; the inertia is the one guess gravity cannot check.
Inertia identifiedInertia(const Inertia& nominal, double mass_error, const Eigen::Vector3d& moment_error,
                          const GravityParameterSettings& settings, bool payload_link) noexcept;

// `model`'s links of settings.links set to identifiedInertia of `parameters` (nominal's inertias the
// starting point). No allocation.
void setIdentifiedInertias(const Model& nominal, const GravityParameterSettings& settings,
                           const Eigen::Ref<const Eigen::VectorXd>& parameters, Model& model) noexcept;

// A static identification: the estimate after every sample (q_i, e_i) with settings.memory 0.
// Throws std::invalid_argument on samples of the wrong sizes or not finite.
GravityParameterEstimator identifyGravityParameters(const Model& model, GravityParameterSettings settings,
                                                    const std::vector<GravitySample>& samples);

}  // namespace cfmpc
