#pragma once
// A cost term of the OCP (paper §III-C): a residual r(x, u) of fixed maximum size and a weight, with
// value, gradient and Hessian. Terms add their derivatives into a node's ActionData, scaled by Δt on
// running nodes (eq. 10a's L = Δt l) and by 1 on the terminal node. The state layout is x = (q, v).
//
// Every cost here has the value c‖r‖² (the paper's weights c_•, not Crocoddyl's ½c); the numdiff
// twin's Gauss–Newton Hessian 2c RᵀR relies on that form.
// Derivatives: each term fills the residual's Jacobian blocks ∂r/∂q, ∂r/∂v, ∂r/∂u (so that the
// numdiff twin can check them), and adds its gradient and Hessian. Hessians are exact for residuals
// linear in (x, u) and Gauss–Newton (Rᵀ ∂²a/∂r² R, dropping the residual's own curvature) otherwise.
// References (targets, limits, sets of links) can be changed between solves without allocation.

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "cfmpc/core/action_model.hpp"
#include "cfmpc/ocp/node_state.hpp"

namespace cfmpc {

struct CostData {
  CostData(int residual_size, int nv, int nu)
      : residual(Eigen::VectorXd::Zero(residual_size)),
        residual_dq(Eigen::MatrixXd::Zero(residual_size, nv)),
        residual_dv(Eigen::MatrixXd::Zero(residual_size, nv)),
        residual_du(Eigen::MatrixXd::Zero(residual_size, nu)) {}
  virtual ~CostData() = default;
  double value = 0.0;            // weighted, unscaled by Δt
  Eigen::VectorXd residual;      // nr
  Eigen::MatrixXd residual_dq;   // nr x nv
  Eigen::MatrixXd residual_dv;   // nr x nv
  Eigen::MatrixXd residual_du;   // nr x nu
};

class Cost {
 public:
  // Throws std::invalid_argument naming the cost if the weight is negative or not finite.
  Cost(std::string name, double weight, int residual_size);
  virtual ~Cost() = default;

  const std::string& name() const { return name_; }
  double weight() const { return weight_; }
  void setWeight(double weight);  // throws like the constructor
  int residualSize() const { return nr_; }

  virtual std::unique_ptr<CostData> createData(const Model& model, int nu) const {
    return std::make_unique<CostData>(nr_, model.nv(), nu);
  }
  // Fills data.residual and data.value; returns the value.
  virtual double calc(CostData& data, const NodeState& node) const = 0;
  // After calc on the same node: fills the residual Jacobians and adds scale × (gradient, Hessian)
  // into out.Lx, out.Lu, out.Lxx, out.Lxu, out.Luu.
  virtual void calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const = 0;

  virtual bool usesControl() const { return false; }         // cannot sit on a terminal node
  virtual bool needsGravityTorque() const { return false; }  // NodeState::gravity_torque(_dq)

 private:
  void checkWeight(double weight) const;

  std::string name_;
  double weight_;
  int nr_;
};

}  // namespace cfmpc
