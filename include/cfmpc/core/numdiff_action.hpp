#pragma once
// The numdiff twin of any action model: the same calc, and calcDiff by finite differences of calc.
// A library feature (STYLE.md item 8) for tests and for users checking their own models. Forward
// differences with step √ε·max(1, |x_i|) by default; central differences with a chosen step for
// tighter checks. Hessians, optional, come from second central differences of the cost, so they are
// exact Hessians: they equal an analytic model's only where its costs use exact (not Gauss–Newton)
// Hessians.

#include <cmath>
#include <limits>
#include <memory>

#include "cfmpc/core/action_model.hpp"

namespace cfmpc {

struct NumDiffSettings {
  bool central = false;     // central differences (two evaluations per coordinate)
  double step = 0.0;        // 0: √ε for forward, ε^(1/3) for central, times max(1, |x_i|)
  bool hessians = false;    // also Lxx, Lxu, Luu by second differences of the cost
  double hessian_step = 1e-4;
};

struct NumDiffActionData : ActionData {
  NumDiffActionData(const ActionModel& model)
      : ActionData(model.nx(), model.nu()), inner(model.createData()), probe(model.createData()),
        xu(Eigen::VectorXd::Zero(model.nx() + model.nu())), gradient(Eigen::VectorXd::Zero(model.nx() + model.nu())),
        hessian(Eigen::MatrixXd::Zero(model.nx() + model.nu(), model.nx() + model.nu())) {}
  std::unique_ptr<ActionData> inner;  // the evaluation at (x, u)
  std::unique_ptr<ActionData> probe;  // evaluations at perturbed points
  Eigen::VectorXd xu;                 // nx + nu
  Eigen::VectorXd gradient;           // nx + nu
  Eigen::MatrixXd hessian;            // (nx + nu) x (nx + nu)
};

class NumDiffActionModel : public ActionModel {
 public:
  explicit NumDiffActionModel(std::shared_ptr<const ActionModel> model, NumDiffSettings settings = {})
      : ActionModel(model->nx(), model->nu()), model_(std::move(model)), settings_(settings) {
    setControlLimits(model_->controlLower(), model_->controlUpper());
  }

  std::unique_ptr<ActionData> createData() const override { return std::make_unique<NumDiffActionData>(*model_); }

  void calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    auto& d = static_cast<NumDiffActionData&>(data);
    model_->calc(*d.inner, x, u);
    d.xnext = d.inner->xnext;
    d.cost = d.inner->cost;
  }
  void calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const override {
    auto& d = static_cast<NumDiffActionData&>(data);
    model_->calc(*d.inner, x);
    d.cost = d.inner->cost;
  }
  void calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    differentiate(static_cast<NumDiffActionData&>(data), x, u, true);
  }
  void calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const override {
    differentiate(static_cast<NumDiffActionData&>(data), x, Eigen::VectorXd::Zero(nu()), false);
  }

 private:
  // cost and next state at z = (x, u), into d.probe
  void evaluate(NumDiffActionData& d, const Eigen::VectorXd& z, bool running) const {
    if (running)
      model_->calc(*d.probe, z.head(nx()), z.tail(nu()));
    else
      model_->calc(*d.probe, z.head(nx()));
  }
  double stepFor(double value, bool central) const {
    const double base = settings_.step > 0.0 ? settings_.step
                        : central ? std::cbrt(std::numeric_limits<double>::epsilon())
                                  : std::sqrt(std::numeric_limits<double>::epsilon());
    return base * std::max(1.0, std::abs(value));
  }

  void differentiate(NumDiffActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x,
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

  std::shared_ptr<const ActionModel> model_;
  NumDiffSettings settings_;
};

}  // namespace cfmpc
