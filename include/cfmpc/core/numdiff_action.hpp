#pragma once
// The numdiff twin of any action model: the same calc, and calcDiff by finite differences of calc.
// A library feature, for tests and for users checking their own models. Forward differences with
// step √ε·max(1, |x_i|) by default; central differences with a chosen step for tighter checks.
// Hessians, optional, come from second central differences of the cost, so they are exact Hessians:
// they equal an analytic model's only where its costs use exact (not Gauss–Newton) Hessians.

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
  explicit NumDiffActionModel(std::shared_ptr<const ActionModel> model, NumDiffSettings settings = {});

  std::unique_ptr<ActionData> createData() const override { return std::make_unique<NumDiffActionData>(*model_); }

  void calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  void calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  void calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  void calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const override;

 private:
  // cost and next state at z = (x, u), into d.probe
  void evaluate(NumDiffActionData& d, const Eigen::VectorXd& z, bool running) const;
  double stepFor(double value, bool central) const;
  void differentiate(NumDiffActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x,
                     const Eigen::Ref<const Eigen::VectorXd>& u, bool running) const;

  std::shared_ptr<const ActionModel> model_;
  NumDiffSettings settings_;
};

}  // namespace cfmpc
