#pragma once
// The numerical-differentiation twin of any Cost: the same value and residual, with derivatives
// from forward differences instead of the cost's own calcDiff. For tests, and for users checking a
// cost of their own: swap the twin in, or compare the two side by side.
//
// The twin re-evaluates the whole node at each perturbed point (kinematics, contact forces λ(q),
// g(q)) with its own NodeStateEvaluator, so it differentiates through everything the cost sees; the
// node handed to it must therefore come from the same Model and ContactSet it was built with. Steps are
// hᵢ = √ε max(1, |zᵢ|) over z = (q, v, u): forward differences then carry a truncation error
// ½ hᵢ |∂²f/∂zᵢ²| and a rounding error ≈ 2ε |f| / hᵢ, both of relative order √ε ≈ 1.5e-8.
//
// calcDiff provides
//   - the residual Jacobians ∂r/∂q, ∂r/∂v, ∂r/∂u (into the twin's CostData),
//   - the gradient, from differences of the value itself (not from the residual), into Lx, Lu,
//   - the Gauss–Newton Hessian 2c RᵀR from the numerical R = ∂r/∂(x, u), into Lxx, Lxu, Luu; this
//     assumes cfmpc's convention value = c ‖r‖² (c the cost's weight), which every cfmpc cost keeps.
// differentiateGradient() gives forward differences of the cost's own analytic gradient, the
// check for Hessians that are exact rather than Gauss–Newton.
//
// The twin is a debugging tool: it costs (2n + nu + 1) evaluations of the node per calcDiff.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "cfmpc/core/action_model.hpp"
#include "cfmpc/ocp/contact_set.hpp"
#include "cfmpc/ocp/cost.hpp"
#include "cfmpc/ocp/node_state.hpp"

namespace cfmpc {

struct NumDiffCostData : CostData {
  NumDiffCostData(const Cost& cost, const Model& model, int nu);

  NodeStateEvaluator workspace;         // the node at the perturbed points
  std::unique_ptr<CostData> cost_data;  // the differentiated cost's own data
  ActionData scratch;                   // (nq + nv, nu), the analytic gradient at a perturbed point
  Eigen::VectorXd q, v, u;              // n, n, nu: the perturbed point
  Eigen::MatrixXd residual_dz;          // nr x (2n + nu), ∂r/∂(q, v, u)
  Eigen::VectorXd gradient;             // 2n + nu, ∂l/∂(q, v, u) from differences of the value
  Eigen::VectorXd base_gradient;        // 2n + nu, the analytic gradient at the node
  Eigen::VectorXd perturbed_gradient;   // 2n + nu, the analytic gradient at the perturbed point
  Eigen::MatrixXd gradient_dz;          // (2n + nu)², differences of the analytic gradient
};

class NumDiffCost : public Cost {
 public:
  // Keeps references: cost, model and contacts must outlive the twin.
  NumDiffCost(const Cost& cost, const Model& model, const ContactSet& contacts)
      : Cost("numdiff(" + cost.name() + ")", cost.weight(), cost.residualSize()),
        cost_(cost),
        model_(model),
        contacts_(contacts) {}

  // √ε max(1, |x|), ε the double machine epsilon.
  static double step(double x) { return std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(x)); }

  const Cost& cost() const { return cost_; }
  bool usesControl() const override { return cost_.usesControl(); }
  bool needsGravityTorque() const override { return cost_.needsGravityTorque(); }

  std::unique_ptr<CostData> createData(const Model& model, int nu) const override {
    return std::make_unique<NumDiffCostData>(cost_, model, nu);
  }

  double calc(CostData& cost_data, const NodeState& node) const override;
  void calcDiff(CostData& cost_data, const NodeState& node, double scale, ActionData& out) const override;

  // Forward differences of the cost's analytic gradient (its calcDiff at scale 1) into
  // data.gradient_dz, (2n + nu)² over z = (q, v, u) (2n x 2n on a terminal node); the analytic
  // gradient at the node itself goes to data.base_gradient.
  void differentiateGradient(NumDiffCostData& data, const NodeState& node) const;

 private:
  // Sets data.(q, v, u) to the node's point with coordinate i of z = (q, v, u) moved by its step;
  // returns the step.
  static double perturb(NumDiffCostData& data, const NodeState& node, Eigen::Index i);
  // The node at data.(q, v, u), recomputed from q with the twin's contact set.
  NodeState stateAt(NumDiffCostData& data, const NodeState& node, bool derivatives = false) const;
  void analyticGradient(NumDiffCostData& data, const NodeState& node, Eigen::VectorXd& gradient) const;

  const Cost& cost_;
  const Model& model_;
  const ContactSet& contacts_;
};

}  // namespace cfmpc
