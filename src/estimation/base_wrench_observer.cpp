// See cfmpc/estimation/base_wrench_observer.hpp.

#include "cfmpc/estimation/base_wrench_observer.hpp"

#include <cassert>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/spatial/inertia.hpp"

namespace cfmpc {

BaseWrenchObserver::BaseWrenchObserver(const Model& model, const MomentumObserverSettings& settings)
    : model_(model), settings_(settings), data_(model_) {
  MomentumObserver check(model_, settings_);  // one place that checks the gain and the period
  momentum_matrix_ = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, model_.nv());
  reset(Eigen::VectorXd::Zero(model_.nq()), Eigen::VectorXd::Zero(model_.nv()));
}

void BaseWrenchObserver::evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
  // CRBA's composite pass leaves I^c_k S_k, column k of A, and I^c_1, the moving links' mass and
  // first moment about the origin.
  crba(model_, data_, q);
  for (int k = 1; k <= model_.nv(); ++k) momentum_matrix_.col(k - 1) = data_.inertia_times_axis[static_cast<size_t>(k)];
  momentum_.noalias() = momentum_matrix_ * v;
  const OriginInertia& moving = data_.subtree_inertia[1];
  const Inertia base = model_.link(0).inertia.transformed(data_.link_placement[0]);
  const Eigen::Vector3d first_moment = moving.moment + base.mass * base.com, &g = model_.gravity();
  weight_now_.head<3>() = (moving.mass + base.mass) * g;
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
