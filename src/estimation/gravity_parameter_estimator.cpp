// See cfmpc/estimation/gravity_parameter_estimator.hpp.

#include "cfmpc/estimation/gravity_parameter_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/gravity_regressor.hpp"
#include "cfmpc/dynamics/kinematics.hpp"

namespace cfmpc {
namespace {

void checkSettings(const Model& model, const GravityParameterSettings& s) {
  const auto positive = [](double value, const char* name, const char* unit) {
    if (!(std::isfinite(value) && value > 0.0))
      throw std::invalid_argument(std::string("GravityParameterSettings: ") + name + " = " + std::to_string(value) +
                                  ", expected finite and > 0 " + unit);
  };
  if (s.links.empty()) throw std::invalid_argument("GravityParameterSettings: links is empty, expected links of 1.." +
                                                   std::to_string(model.nq()));
  for (size_t i = 0; i < s.links.size(); ++i) {
    if (s.links[i] < 1 || s.links[i] > model.nq())
      throw std::invalid_argument("GravityParameterSettings: links[" + std::to_string(i) + "] = " +
                                  std::to_string(s.links[i]) + ", expected 1.." + std::to_string(model.nq()));
    if (std::count(s.links.begin(), s.links.end(), s.links[i]) > 1)
      throw std::invalid_argument("GravityParameterSettings: link " + std::to_string(s.links[i]) + " is listed twice");
  }
  if (!(std::isfinite(s.mass_tolerance) && s.mass_tolerance >= 0.0))
    throw std::invalid_argument("GravityParameterSettings: mass_tolerance = " + std::to_string(s.mass_tolerance) +
                                ", expected finite and >= 0");
  if (!(std::isfinite(s.center_tolerance) && s.center_tolerance >= 0.0))
    throw std::invalid_argument("GravityParameterSettings: center_tolerance = " + std::to_string(s.center_tolerance) +
                                " m, expected finite and >= 0");
  if (s.payload_link != 0 && std::find(s.links.begin(), s.links.end(), s.payload_link) == s.links.end())
    throw std::invalid_argument("GravityParameterSettings: payload_link = " + std::to_string(s.payload_link) +
                                ", expected 0 (none) or one of the identified links");
  if (s.payload_link != 0) {
    positive(s.payload_mass_prior, "payload_mass_prior", "kg");
    positive(s.payload_moment_prior, "payload_moment_prior", "kg m");
  }
  positive(s.torque_noise, "torque_noise", "N m");
  if (!(std::isfinite(s.memory) && s.memory >= 0.0))
    throw std::invalid_argument("GravityParameterSettings: memory = " + std::to_string(s.memory) +
                                " s, expected finite and >= 0 (0: no forgetting)");
}

}  // namespace

GravityParameterEstimator::GravityParameterEstimator(const Model& model, const GravityParameterSettings& settings)
    : model_(model), settings_(settings), data_(model_) {
  checkSettings(model_, settings_);
  const Eigen::Index p = 4 * static_cast<Eigen::Index>(settings_.links.size());
  regressor_ = Eigen::MatrixXd::Zero(model_.nv(), p);
  prior_information_ = Eigen::MatrixXd::Zero(p, p);
  for (size_t i = 0; i < settings_.links.size(); ++i) {
    const int link = settings_.links[i];
    const Inertia& inertia = model_.link(link).inertia;
    const bool payload = link == settings_.payload_link;
    const double tolerance = settings_.mass_tolerance;
    const double mass = std::hypot(tolerance * inertia.mass, payload ? settings_.payload_mass_prior : 0.0);
    const double moment = std::hypot(tolerance * (inertia.mass * inertia.com.norm() + inertia.mass * settings_.center_tolerance),
                                     payload ? settings_.payload_moment_prior : 0.0);
    if (!(mass > 0.0 && moment > 0.0))
      throw std::invalid_argument("GravityParameterSettings: link " + std::to_string(link) + " (mass " +
                                  std::to_string(inertia.mass) + " kg) has no prior: a massless link needs it as payload_link");
    const Eigen::Index at = 4 * static_cast<Eigen::Index>(i);
    prior_information_(at, at) = 1.0 / (mass * mass);
    for (int k = 1; k < 4; ++k) prior_information_(at + k, at + k) = 1.0 / (moment * moment);
  }
  prior_information_vector_ = Eigen::VectorXd::Zero(p);
  information_vector_ = Eigen::VectorXd::Zero(p);
  parameters_ = Eigen::VectorXd::Zero(p);
  prediction_ = Eigen::VectorXd::Zero(model_.nv());
  sigma_ = Eigen::VectorXd::Zero(p);
  unit_ = Eigen::VectorXd::Zero(p);
  deviation_ = Eigen::VectorXd::Zero(model_.nv());
  regressor_q_ = Eigen::VectorXd::Zero(model_.nq());
  factor_ = Eigen::LLT<Eigen::MatrixXd>(p);
  for (size_t i = 0; i < settings_.calibration.size(); ++i) {
    const GravitySample& sample = settings_.calibration[i];
    if (sample.q.size() != model_.nq() || sample.gravity_error.size() != model_.nv() || !sample.q.allFinite() ||
        !sample.gravity_error.allFinite())
      throw std::invalid_argument("GravityParameterSettings: calibration[" + std::to_string(i) + "] has q of size " +
                                  std::to_string(sample.q.size()) + " and an error of size " +
                                  std::to_string(sample.gravity_error.size()) + ", expected " +
                                  std::to_string(model_.nq()) + " and " + std::to_string(model_.nv()) + ", all finite");
    accumulate(sample.q, sample.gravity_error, prior_information_, prior_information_vector_);
  }
  reset();
}

void GravityParameterEstimator::reset() {
  information_ = prior_information_;
  information_vector_ = prior_information_vector_;
  solve();
  samples_ = 0;
}

void GravityParameterEstimator::solve() {
  factor_.compute(information_);
  parameters_ = information_vector_;
  factor_.solveInPlace(parameters_);
  // Σ_ii = ‖L⁻¹ e_i‖² for Λ = L Lᵀ.
  for (Eigen::Index i = 0; i < sigma_.size(); ++i) {
    unit_.setZero();
    unit_(i) = 1.0;
    factor_.matrixL().solveInPlace(unit_);
    sigma_(i) = unit_.norm();
  }
}

bool GravityParameterEstimator::add(const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& gravity_error, double elapsed) noexcept {
  if (q.size() != model_.nq() || gravity_error.size() != model_.nv() || !q.allFinite() || !gravity_error.allFinite() ||
      !(std::isfinite(elapsed) && elapsed >= 0.0))
    return false;
  if (settings_.memory > 0.0) {
    const double f = std::exp(-elapsed / settings_.memory);
    information_ = f * information_ + (1.0 - f) * prior_information_;
    information_vector_ = f * information_vector_ + (1.0 - f) * prior_information_vector_;
  }
  accumulate(q, gravity_error, information_, information_vector_);
  solve();
  ++samples_;
  return true;
}

const Eigen::MatrixXd& GravityParameterEstimator::regressorAt(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  if (!regressor_valid_ || q != regressor_q_) {
    forwardKinematics(model_, data_, q);
    gravityRegressor(model_, data_, settings_.links, regressor_);
    regressor_q_ = q;
    regressor_valid_ = true;
  }
  return regressor_;
}

void GravityParameterEstimator::accumulate(const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const Eigen::Ref<const Eigen::VectorXd>& gravity_error,
                                           Eigen::MatrixXd& information, Eigen::VectorXd& information_vector) noexcept {
  const Eigen::MatrixXd& Y = regressorAt(q);
  const double weight = 1.0 / (settings_.torque_noise * settings_.torque_noise);
  information.noalias() += weight * Y.transpose() * Y;
  information_vector.noalias() += weight * Y.transpose() * gravity_error;
}

bool GravityParameterEstimator::significantAt(const Eigen::Ref<const Eigen::VectorXd>& q, double threshold) noexcept {
  const Eigen::VectorXd& sigma = gravityErrorDeviation(q);
  const Eigen::VectorXd& error = gravityError(q);
  for (Eigen::Index i = 0; i < error.size(); ++i)
    if (std::abs(error(i)) > threshold * sigma(i)) return true;
  return false;
}

Eigen::MatrixXd GravityParameterEstimator::covariance() const {
  return factor_.solve(Eigen::MatrixXd::Identity(information_.rows(), information_.cols()));
}

const Eigen::VectorXd& GravityParameterEstimator::gravityError(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  return gravityErrorOf(q, parameters_);
}

const Eigen::VectorXd& GravityParameterEstimator::gravityErrorDeviation(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  const Eigen::MatrixXd& regressor = regressorAt(q);
  // (Y Σ Yᵀ)_jj = ‖L⁻¹ Y_jᵀ‖² for Λ = L Lᵀ, a row at a time (a vector solve allocates nothing).
  for (Eigen::Index j = 0; j < deviation_.size(); ++j) {
    unit_ = regressor.row(j).transpose();
    factor_.matrixL().solveInPlace(unit_);
    deviation_(j) = unit_.norm();
  }
  return deviation_;
}

const Eigen::VectorXd& GravityParameterEstimator::gravityErrorOf(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                                const Eigen::Ref<const Eigen::VectorXd>& parameters) noexcept {
  prediction_.noalias() = regressorAt(q) * parameters;
  return prediction_;
}

PayloadEstimate GravityParameterEstimator::payload(size_t i) const {
  PayloadEstimate out;
  out.link = settings_.links.at(i);
  const Eigen::Index at = 4 * static_cast<Eigen::Index>(i);
  out.mass = parameters_(at);
  const Eigen::Vector3d moment = parameters_.segment<3>(at + 1);
  out.center = out.mass != 0.0 ? Eigen::Vector3d(moment / out.mass) : Eigen::Vector3d::Zero();
  const Eigen::MatrixXd sigma = covariance();
  out.mass_sigma = std::sqrt(sigma(at, at));
  for (int k = 0; k < 3; ++k) out.moment_sigma(k) = std::sqrt(sigma(at + 1 + k, at + 1 + k));
  return out;
}

bool isPayload(double mass_error, const Eigen::Vector3d& moment_error, const GravityParameterSettings& settings) noexcept {
  return mass_error > 0.0 &&
         moment_error.norm() <= 2.0 * mass_error * settings.payload_moment_prior / settings.payload_mass_prior;
}

Inertia identifiedInertia(const Inertia& nominal, double mass_error, const Eigen::Vector3d& moment_error,
                          const GravityParameterSettings& settings, bool payload_link) noexcept {
  if (payload_link && isPayload(mass_error, moment_error, settings))
    return nominal + Inertia{mass_error, moment_error / mass_error, Eigen::Matrix3d::Zero()};
  if (!(nominal.mass > 0.0)) return nominal;
  const double mass = std::max(0.5 * nominal.mass, nominal.mass + mass_error);
  const Eigen::Vector3d center = (nominal.mass * nominal.com + moment_error) / mass;
  return Inertia{mass, center, nominal.rotational_inertia * (mass / nominal.mass)};
}

void setIdentifiedInertias(const Model& nominal, const GravityParameterSettings& settings,
                           const Eigen::Ref<const Eigen::VectorXd>& parameters, Model& model) noexcept {
  for (size_t i = 0; i < settings.links.size(); ++i) {
    const int link = settings.links[i];
    const Eigen::Index at = 4 * static_cast<Eigen::Index>(i);
    if (at + 4 > parameters.size()) return;
    model.setLinkInertia(link, identifiedInertia(nominal.link(link).inertia, parameters(at), parameters.segment<3>(at + 1),
                                                 settings, link == settings.payload_link));
  }
}

GravityParameterEstimator identifyGravityParameters(const Model& model, GravityParameterSettings settings,
                                                    const std::vector<GravitySample>& samples) {
  settings.memory = 0.0;
  GravityParameterEstimator estimator(model, settings);
  for (size_t i = 0; i < samples.size(); ++i)
    if (!estimator.add(samples[i].q, samples[i].gravity_error))
      throw std::invalid_argument("identifyGravityParameters: sample " + std::to_string(i) + " has q of size " +
                                  std::to_string(samples[i].q.size()) + " and an error of size " +
                                  std::to_string(samples[i].gravity_error.size()) + ", expected " +
                                  std::to_string(model.nq()) + " and " + std::to_string(model.nv()) +
                                  ", all finite");
  return estimator;
}

}  // namespace cfmpc
