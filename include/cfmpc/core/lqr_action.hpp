#pragma once
// A linear-quadratic node: x⁺ = A x + B u + c with the cost
//   L(x, u) = ½ xᵀQx + ½ uᵀRu + xᵀN u + qᵀx + rᵀu,
// and, used as a terminal node, L_f(x) = ½ xᵀQx + qᵀx. Its derivatives are exact and constant, so a
// problem of such nodes is a QP that Box-FDDP must solve in one iteration when unconstrained: the
// known answer the solver is tested against, and a node of known cost for benchmarks.

#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>

#include "cfmpc/core/action_model.hpp"

namespace cfmpc {

struct LqrData : ActionData {
  LqrData(int nx, int nu)
      : ActionData(nx, nu), state_term(Eigen::VectorXd::Zero(nx)), control_term(Eigen::VectorXd::Zero(nu)) {}

  Eigen::VectorXd state_term;    // nx, ½Qx + Nu + q, so that L = xᵀ(·) + uᵀ(control_term)
  Eigen::VectorXd control_term;  // nu, ½Ru + r
};

class LqrAction : public ActionModel {
 public:
  // Q and R are stored symmetrized, ½(Q + Qᵀ): the quadratic form is unchanged and the gradient
  // formulas below then hold. Throws std::invalid_argument naming the first matrix of wrong size.
  LqrAction(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::VectorXd& c, const Eigen::MatrixXd& Q,
            const Eigen::MatrixXd& R, const Eigen::MatrixXd& N, const Eigen::VectorXd& q, const Eigen::VectorXd& r);

  // A terminal node ½ xᵀQx + qᵀx (nu = 0; the running-node interface then sees x⁺ = x).
  static std::shared_ptr<LqrAction> terminal(const Eigen::MatrixXd& Q, const Eigen::VectorXd& q);

  // Box on u (paper eq. 10e); throws std::invalid_argument like ActionModel::setControlLimits.
  void setControlBox(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) { setControlLimits(lower, upper); }

  std::unique_ptr<ActionData> createData() const override { return std::make_unique<LqrData>(nx(), nu()); }

  void calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  void calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  void calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  void calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const override;

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::VectorXd& c() const { return c_; }
  const Eigen::MatrixXd& Q() const { return Q_; }
  const Eigen::MatrixXd& R() const { return R_; }
  const Eigen::MatrixXd& N() const { return N_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& r() const { return r_; }

 private:
  Eigen::MatrixXd A_;  // nx x nx
  Eigen::MatrixXd B_;  // nx x nu
  Eigen::VectorXd c_;  // nx
  Eigen::MatrixXd Q_;  // nx x nx, symmetric
  Eigen::MatrixXd R_;  // nu x nu, symmetric
  Eigen::MatrixXd N_;  // nx x nu
  Eigen::VectorXd q_;  // nx
  Eigen::VectorXd r_;  // nu
};

}  // namespace cfmpc
