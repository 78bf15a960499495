#pragma once
// End-effector orientation term of the motion cost, paper eq. (14):
//   l = c_r ‖R_f(q) ⊖ R_des‖²,  R1 ⊖ R2 = log(R1ᵀ R2),  so r = log(E) with E = R_fᵀ R_des.
// Residual Jacobian: a joint motion dq turns the frame by the world rotation δθ = J_ω dq (J_ω the
// angular rows of the world-aligned frame Jacobian), R_f → exp([δθ]×) R_f, so
//   E → R_fᵀ exp(−[δθ]×) R_des = E exp(−[R_desᵀ δθ]×)   (Rᵀ exp([a]×) R = exp([Rᵀa]×)),
//   r → log(E exp(−R_desᵀ δθ)) ≈ r − Jr⁻¹(r) R_desᵀ δθ,  hence  ∂r/∂q = −Jr⁻¹(r) R_desᵀ J_ω.
// Weight convention c‖r‖² (see joint_velocity_cost.hpp); Gauss–Newton Hessian 2c (∂r/∂q)ᵀ(∂r/∂q).
// At |r| = π exactly, log jumps between ±π a, but c‖r‖² = c π² is continuous there.

#include <memory>
#include <string>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/ocp/cost.hpp"
#include "cfmpc/ocp/costs/cost_checks.hpp"
#include "cfmpc/spatial/rotation.hpp"
#include "cfmpc/spatial/so3.hpp"

namespace cfmpc {

struct FrameOrientationCostData : CostData {
  FrameOrientationCostData(int nv, int nu) : CostData(3, nv, nu), frame_jacobian(6, nv) { frame_jacobian.setZero(); }
  Eigen::Matrix<double, 6, Eigen::Dynamic> frame_jacobian;  // 6 x nv, world-aligned (linear; angular)
};

class FrameOrientationCost : public Cost {
 public:
  // `frame` empty: the model's tip frame (Model::tipFrameIndex). Throws std::invalid_argument naming
  // the frame if the model has none of that name.
  FrameOrientationCost(const Model& model, double weight, const std::string& frame = "",
                       const Eigen::Matrix3d& reference = Eigen::Matrix3d::Identity());

  // R_des, world frame. Throws std::invalid_argument if it is not a rotation to 1e-9.
  void setReference(const Eigen::Matrix3d& reference);
  const Eigen::Matrix3d& reference() const { return reference_; }

  std::unique_ptr<CostData> createData(const Model& model, int nu) const override {
    return std::make_unique<FrameOrientationCostData>(model.nv(), nu);
  }

  double calc(CostData& data, const NodeState& node) const override;
  void calcDiff(CostData& cost_data, const NodeState& node, double scale, ActionData& out) const override;

 private:
  int frame_index_;
  Eigen::Matrix3d reference_;
};

}  // namespace cfmpc
