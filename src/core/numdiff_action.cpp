// See cfmpc/core/numdiff_action.hpp.

#include "cfmpc/core/numdiff_action.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cfmpc {

NumDiffActionModel::NumDiffActionModel(std::shared_ptr<const ActionModel> model, NumDiffSettings settings)
    : ActionModel(model->nx(), model->nu()), model_(std::move(model)), settings_(settings) {
  setControlLimits(model_->controlLower(), model_->controlUpper());
}

void NumDiffActionModel::calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                              const Eigen::Ref<const Eigen::VectorXd>& u) const {
  auto& d = static_cast<NumDiffActionData&>(data);
  model_->calc(*d.inner, x, u);
  d.xnext = d.inner->xnext;
  d.cost = d.inner->cost;
}

void NumDiffActionModel::calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  auto& d = static_cast<NumDiffActionData&>(data);
  model_->calc(*d.inner, x);
  d.cost = d.inner->cost;
}

void NumDiffActionModel::calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                                  const Eigen::Ref<const Eigen::VectorXd>& u) const {
  differentiate(static_cast<NumDiffActionData&>(data), x, u, true);
}

void NumDiffActionModel::calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  differentiate(static_cast<NumDiffActionData&>(data), x, Eigen::VectorXd::Zero(nu()), false);
}

void NumDiffActionModel::evaluate(NumDiffActionData& d, const Eigen::VectorXd& z, bool running) const {
  if (running)
    model_->calc(*d.probe, z.head(nx()), z.tail(nu()));
  else
    model_->calc(*d.probe, z.head(nx()));
}

double NumDiffActionModel::stepFor(double value, bool central) const {
  const double base = settings_.step > 0.0 ? settings_.step
                      : central ? std::cbrt(std::numeric_limits<double>::epsilon())
                                : std::sqrt(std::numeric_limits<double>::epsilon());
  return base * std::max(1.0, std::abs(value));
}

void NumDiffActionModel::differentiate(NumDiffActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const Eigen::Ref<const Eigen::VectorXd>& u, bool running) const {
  const int nz = running ? nx() + nu() : nx();
  d.xu.head(nx()) = x;
  if (running) d.xu.tail(nu()) = u;
  Eigen::VectorXd z = d.xu.head(nz);
  evaluate(d, z, running);
  const double cost0 = d.probe->cost;
  const Eigen::VectorXd xnext0 = d.probe->xnext;
  for (int i = 0; i < nz; ++i) {
    const double h = stepFor(z(i), settings_.central);
    z(i) = d.xu(i) + h;
    evaluate(d, z, running);
    Eigen::VectorXd dnext = d.probe->xnext;
    double dcost = d.probe->cost;
    if (settings_.central) {
      z(i) = d.xu(i) - h;
      evaluate(d, z, running);
      dnext = (dnext - d.probe->xnext) / (2.0 * h);
      dcost = (dcost - d.probe->cost) / (2.0 * h);
    } else {
      dnext = (dnext - xnext0) / h;
      dcost = (dcost - cost0) / h;
    }
    z(i) = d.xu(i);
    d.gradient(i) = dcost;
    if (running) {
      if (i < nx())
        d.Fx.col(i) = dnext;
      else
        d.Fu.col(i - nx()) = dnext;
    }
  }
  d.Lx = d.gradient.head(nx());
  if (running) d.Lu = d.gradient.segment(nx(), nu());
  if (settings_.hessians) {
    // ∂²L/∂z_i∂z_j ≈ [L(z + h e_i + h e_j) − L(z + h e_i − h e_j) − L(z − h e_i + h e_j) + L(z − h e_i − h e_j)] / 4h²
    for (int i = 0; i < nz; ++i)
      for (int j = 0; j <= i; ++j) {
        const double hi = settings_.hessian_step * std::max(1.0, std::abs(d.xu(i)));
        const double hj = settings_.hessian_step * std::max(1.0, std::abs(d.xu(j)));
        double sum = 0.0;
        for (int si = -1; si <= 1; si += 2)
          for (int sj = -1; sj <= 1; sj += 2) {
            z = d.xu.head(nz);
            z(i) += si * hi;
            z(j) += sj * hj;
            evaluate(d, z, running);
            sum += si * sj * d.probe->cost;
          }
        d.hessian(i, j) = d.hessian(j, i) = sum / (4.0 * hi * hj);
      }
    d.Lxx = d.hessian.topLeftCorner(nx(), nx());
    if (running) {
      d.Lxu = d.hessian.block(0, nx(), nx(), nu());
      d.Luu = d.hessian.block(nx(), nx(), nu(), nu());
    }
  }
}

}  // namespace cfmpc
