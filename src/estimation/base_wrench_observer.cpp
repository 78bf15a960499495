// See cfmpc/estimation/base_wrench_observer.hpp.

#include "cfmpc/estimation/base_wrench_observer.hpp"

#include <cassert>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/spatial/inertia.hpp"

namespace cfmpc {

BaseWrenchObserver::BaseWrenchObserver(const Model& model, const MomentumObserverSettings& settings)
    : model_(model), settings_(settings), data_(model_) {
  MomentumObserver check(model_, settings_);  // one place that checks the gain and the period
  momentum_matrix_ = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, model_.nv());
  reset(Eigen::VectorXd::Zero(model_.nq()), Eigen::VectorXd::Zero(model_.nv()));
}

void BaseWrenchObserver::evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
  forwardKinematics(model_, data_, q);
  const int n = model_.nv();
  OriginInertia composite;
  for (int k = n; k >= 1; --k) {
    composite += OriginInertia::of(model_.link(k).inertia.transformed(data_.link_placement[static_cast<size_t>(k)]));
    momentum_matrix_.col(k - 1) = composite * data_.motion_subspace[static_cast<size_t>(k)];
  }
  momentum_.noalias() = momentum_matrix_ * v;
  const Inertia base = model_.link(0).inertia.transformed(data_.link_placement[0]);
  const double mass = composite.mass + base.mass;
  const Eigen::Vector3d first_moment = composite.moment + base.mass * base.com, &g = model_.gravity();
  weight_now_.head<3>() = mass * g;
  weight_now_.tail<3>() = first_moment.cross(g);
}

void BaseWrenchObserver::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (q.size() != model_.nq() || v.size() != model_.nv())
    throw std::invalid_argument("BaseWrenchObserver::reset: q has size " + std::to_string(q.size()) + " and v " +
                                std::to_string(v.size()) + ", expected " + std::to_string(model_.nq()) + " and " +
                                std::to_string(model_.nv()));
  if (!q.allFinite() || !v.allFinite()) throw std::invalid_argument("BaseWrenchObserver::reset: the state is not finite");
  evaluate(q, v);
  initial_momentum_ = momentum_;
  weight_ = weight_now_;
  integral_.setZero();
  residual_.setZero();
  ok_ = true;
}

const Vector6d& BaseWrenchObserver::update(const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const Eigen::Ref<const Eigen::VectorXd>& v,
                                           const Vector6d& sensor_wrench) noexcept {
  assert(q.size() == model_.nq() && v.size() == model_.nv());
  ok_ = q.allFinite() && v.allFinite() && sensor_wrench.allFinite();
  if (!ok_) return residual_;
  evaluate(q, v);
  const double dt = settings_.sample_period;
  integral_ += dt * (residual_ - sensor_wrench + 0.5 * (weight_ + weight_now_));
  residual_ = settings_.gain * (momentum_ - initial_momentum_ - integral_);
  weight_ = weight_now_;
  return residual_;
}

}  // namespace cfmpc
