#pragma once
// The contract between an optimal-control node and the solver (paper eq. 11): a discrete dynamics
// x⁺ = F(x, u) with a running cost L(x, u), or, on the terminal node, a cost L_f(x) alone.
// States are Euclidean here (x ⊖ y = x − y): joint positions and velocities of a fixed-base arm.
//
// calc() evaluates values; calcDiff() assumes calc() ran on the same (x, u) with the same data and
// adds the derivatives. Neither allocates nor throws. A model that cannot evaluate a point (a
// non-finite state, a singular inertia) sets cost to NaN; the solver treats that as a rejected step.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace cfmpc {

// The shape of F when it is an Euler step of a second-order system on x = (q, v), q̈ = a(x, u):
//   F_x = E + G A_x,  F_u = G A_u,   E = [I  Δt·I; 0  I],  G = [c·I; Δt·I],
// with A_x = ∂q̈/∂x, A_u = ∂q̈/∂u, and c = Δt² for semi-implicit Euler (q⁺ = q + Δt v⁺), 0 for explicit.
// E and G are sparse, so the backward pass forms F_xᵀ V F_x and its kin from A_x and A_u in about half
// the flops of the dense products (BoxFddp). An action that sets it fills F_x and F_u as well.
struct EulerStepStructure {
  bool valid = false;               // false: only the dense F_x, F_u describe the dynamics
  double time_step = 0.0;           // Δt
  double position_gain = 0.0;       // c
  Eigen::MatrixXd acceleration_dx;  // n x nx, A_x
  Eigen::MatrixXd acceleration_du;  // n x nu, A_u
};

struct ActionData {
  ActionData(int nx, int nu)
      : xnext(Eigen::VectorXd::Zero(nx)),
        Fx(Eigen::MatrixXd::Zero(nx, nx)),
        Fu(Eigen::MatrixXd::Zero(nx, nu)),
        Lx(Eigen::VectorXd::Zero(nx)),
        Lu(Eigen::VectorXd::Zero(nu)),
        Lxx(Eigen::MatrixXd::Zero(nx, nx)),
        Lxu(Eigen::MatrixXd::Zero(nx, nu)),
        Luu(Eigen::MatrixXd::Zero(nu, nu)) {}
  virtual ~ActionData() = default;

  Eigen::VectorXd xnext;  // nx, F(x, u); unused on the terminal node
  double cost = 0.0;      // L(x, u) (already multiplied by Δt on running nodes) or L_f(x)
  Eigen::MatrixXd Fx;     // nx x nx, ∂F/∂x
  Eigen::MatrixXd Fu;     // nx x nu, ∂F/∂u
  Eigen::VectorXd Lx;     // nx
  Eigen::VectorXd Lu;     // nu
  Eigen::MatrixXd Lxx;    // nx x nx
  Eigen::MatrixXd Lxu;    // nx x nu
  Eigen::MatrixXd Luu;    // nu x nu
  EulerStepStructure euler;  // set by calcDiff of actions that are Euler steps (see above)
};

class ActionModel {
 public:
  ActionModel(int nx, int nu)
      : nx_(nx),
        nu_(nu),
        control_lower_(Eigen::VectorXd::Constant(nu, -std::numeric_limits<double>::infinity())),
        control_upper_(Eigen::VectorXd::Constant(nu, std::numeric_limits<double>::infinity())) {}
  virtual ~ActionModel() = default;

  int nx() const { return nx_; }
  int nu() const { return nu_; }

  virtual std::unique_ptr<ActionData> createData() const { return std::make_unique<ActionData>(nx_, nu_); }

  // Running node.
  virtual void calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                    const Eigen::Ref<const Eigen::VectorXd>& u) const = 0;
  virtual void calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u) const = 0;
  // Terminal node: cost of x alone (Lx, Lxx).
  virtual void calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
  virtual void calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;

  // Box on the controls, u_lower ≤ u ≤ u_upper (paper eq. 10e); ±∞ where unbounded.
  bool hasControlLimits() const {
    return control_lower_.array().isFinite().any() || control_upper_.array().isFinite().any();
  }
  const Eigen::VectorXd& controlLower() const { return control_lower_; }
  const Eigen::VectorXd& controlUpper() const { return control_upper_; }

 protected:
  // Throws std::invalid_argument on a size mismatch, NaN or lower > upper.
  void setControlLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

 private:
  int nx_, nu_;
  Eigen::VectorXd control_lower_, control_upper_;
};

}  // namespace cfmpc
