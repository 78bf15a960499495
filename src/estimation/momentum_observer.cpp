// See cfmpc/estimation/momentum_observer.hpp.

#include "cfmpc/estimation/momentum_observer.hpp"

#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/coriolis_transpose.hpp"
#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/rnea.hpp"

namespace cfmpc {

namespace {

// %g, not std::to_string's fixed six decimals, which print a 1e-7 s period as 0.000000.
std::string format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void checkSettings(const MomentumObserverSettings& s) {
  if (!(std::isfinite(s.gain) && s.gain > 0.0))
    throw std::invalid_argument("MomentumObserverSettings: gain = " + format(s.gain) + ", expected finite and > 0 (1/s)");
  if (!(std::isfinite(s.sample_period) && s.sample_period > 0.0))
    throw std::invalid_argument("MomentumObserverSettings: sample_period = " + format(s.sample_period) +
                                ", expected finite and > 0 (s)");
  if (!(s.gain * s.sample_period < 1.0))
    throw std::invalid_argument("MomentumObserverSettings: gain * sample_period = " + format(s.gain) + " * " +
                                format(s.sample_period) + " = " + format(s.gain * s.sample_period) +
                                ", expected < 1: the discrete residual r_k = (1 - gain * sample_period) r_(k-1) + ... "
                                "would overshoot and oscillate (and diverge beyond 2)");
}

}  // namespace

MomentumObserver::MomentumObserver(const Model& model, const MomentumObserverSettings& settings)
    : model_(model), settings_(settings), data_(model_) {
  checkSettings(settings_);
  const int nv = model_.nv();
  initial_momentum_ = Eigen::VectorXd::Zero(nv);
  momentum_ = Eigen::VectorXd::Zero(nv);
  integral_ = Eigen::VectorXd::Zero(nv);
  beta_ = Eigen::VectorXd::Zero(nv);
  beta_now_ = Eigen::VectorXd::Zero(nv);
  residual_ = Eigen::VectorXd::Zero(nv);
  reset(Eigen::VectorXd::Zero(model_.nq()), Eigen::VectorXd::Zero(nv));
}

void MomentumObserver::evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
  crba(model_, data_, q);
  momentum_.noalias() = data_.M * v;
  coriolisTransposeTimesVelocity(model_, data_, q, v, beta_now_);
  beta_now_ -= gravityTorque(model_, data_, q);
}

void MomentumObserver::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (q.size() != model_.nq() || v.size() != model_.nv())
    throw std::invalid_argument("MomentumObserver::reset: q has size " + std::to_string(q.size()) + " and v " +
                                std::to_string(v.size()) + ", expected " + std::to_string(model_.nq()) + " and " +
                                std::to_string(model_.nv()));
  if (!q.allFinite() || !v.allFinite()) throw std::invalid_argument("MomentumObserver::reset: the state is not finite");
  evaluate(q, v);
  initial_momentum_ = momentum_;
  beta_ = beta_now_;
  integral_.setZero();
  residual_.setZero();
  ok_ = true;
}

const Eigen::VectorXd& MomentumObserver::update(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                const Eigen::Ref<const Eigen::VectorXd>& v,
                                                const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept {
  assert(q.size() == model_.nq() && v.size() == model_.nv() && tau.size() == model_.nv());
  ok_ = q.allFinite() && v.allFinite() && tau.allFinite();
  if (!ok_) return residual_;
  evaluate(q, v);
  const double dt = settings_.sample_period;
  integral_ += dt * (tau + residual_ + 0.5 * (beta_ + beta_now_));
  residual_ = settings_.gain * (momentum_ - initial_momentum_ - integral_);
  beta_ = beta_now_;
  return residual_;
}

}  // namespace cfmpc
