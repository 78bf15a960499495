#pragma once
// Box-FDDP: feasibility-driven DDP with a box on the controls (Mastalli et al., "A feasibility-driven
// approach to control-limited DDP", Autonomous Robots 2022; the solver of paper §III-B).
//
// The iterate is a multiple-shooting pair (xs, us) that need not be a rollout. Its feasibility gaps
//   f_0 = x̃ ⊖ xs_0,   f_{t+1} = F(xs_t, us_t) ⊖ xs_{t+1}          (here ⊖ is the plain difference)
// are the residuals of the linearized dynamics δx_0 = f_0, δx_{t+1} = F_x δx_t + F_u δu_t + f_{t+1}:
// the sign convention "where the dynamics lands minus where the iterate is".
// One iteration: calcDiff of every node; a backward Riccati sweep whose control step at each node is
// a box-QP (Mastalli's control-limited backward pass); a line search on the nonlinear rollout that
// contracts every gap to (1 − α) f_t (their feasibility-driven forward pass); acceptance against the
// quadratic model of the cost change, gaps included (their expected improvement).
//
// Departures from Crocoddyl's SolverBoxFDDP, each measured in tests/solver:
//  (a) the box-QP is used on every iteration, not only once the iterate is feasible (clamping an
//      unconstrained step before); setting box_qp_while_infeasible = false restores the reference;
//  (b) the Levenberg–Marquardt regularization μ persists across solves (MPC re-solves a problem
//      close to the last one, so the last μ is the best guess); reset_regularization restores it;
//  (c) feasibility is measured (‖f‖∞ ≤ feasibility_tolerance), never declared by the caller.
//
// Real time: every buffer is sized in the constructor; solve() allocates nothing and throws nothing.
// Trial steps are evaluated into a second set of node data, swapped in on acceptance, so a rejected
// step (NaN included) never touches the iterate, and an accepted one is not evaluated again.

#include <Eigen/Core>
#include <chrono>
#include <limits>
#include <memory>
#include <vector>

#include "cfmpc/core/action_model.hpp"
#include "cfmpc/core/shooting_problem.hpp"
#include "cfmpc/solver/box_qp.hpp"
#include "cfmpc/solver/solver_status.hpp"

namespace cfmpc {

struct BoxFddpSettings {
  int max_iterations = 100;
  // Converged when feasible and |Σ Q_uᵀk + ½ Σ kᵀQ_uu k| (the cost decrease the full control step
  // promises) ≤ stopping_tolerance. 5e-5 is Crocoddyl's Box-FDDP default, kept so that figures
  // compare on the same problem.
  double stopping_tolerance = 5e-5;
  double feasibility_tolerance = 1e-9;  // on max_t ‖f_t‖∞; below it the iterate is feasible

  // μ added to the diagonal of Q_uu: raised by regularization_factor when Q_uu + μI is not positive
  // definite or no step is accepted, lowered after a step of length ≥ regularization_decrease_step.
  double regularization_initial = 1e-9;
  double regularization_min = 1e-9;
  double regularization_max = 1e9;
  double regularization_factor = 10.0;
  double regularization_decrease_step = 0.5;
  double regularization_increase_step = 0.01;  // an accepted step this short raises μ as well
  bool reset_regularization = false;           // true: every solve starts from regularization_initial

  // Step lengths α_i = line_search_factor^i, i = 0 .. line_search_steps − 1.
  int line_search_steps = 10;
  double line_search_factor = 0.5;
  // With the expected improvement ΔĴ(α) > 0, accept when the actual one ≥ armijo_acceptance · ΔĴ;
  // with ΔĴ(α) ≤ 0 (closing gaps costs), accept a cost increase up to cost_increase_acceptance
  // times the predicted one (the two thresholds of Mastalli's feasibility-driven line search, with
  // Crocoddyl's values).
  double armijo_acceptance = 0.1;
  double cost_increase_acceptance = 2.0;
  // Expected and actual changes both below this fraction of 1 + |J|: rounding noise, accepted so
  // that a converged but infeasible iterate can still close its gaps.
  double no_improvement_tolerance = 1e-12;

  bool box_qp_while_infeasible = true;  // false: Crocoddyl's clamp-only step while gaps are open
  BoxQpSettings box_qp;
  // Use EulerStepStructure when a node provides it (F_xᵀ V F_x from A_x, A_u: half the flops); false
  // forms the dense products from F_x, F_u, which is how the two are compared in tests.
  bool use_euler_structure = true;
  double time_budget = std::numeric_limits<double>::infinity();  // seconds of wall time per solve
};

struct BoxFddpResult {
  SolverStatus status = SolverStatus::MaxIterations;
  int iterations = 0;               // backward passes followed by a line search
  double cost = 0.0;                // J(xs, us) at the returned iterate
  double stopping_criterion = std::numeric_limits<double>::infinity();  // of the last backward pass
  double feasibility_gap_norm = 0.0;  // max_t ‖f_t‖∞ at the returned iterate
  bool feasible = false;              // feasibility_gap_norm ≤ feasibility_tolerance
  double step_length = 0.0;           // α of the last accepted step (0: none)
  double expected_improvement = 0.0;  // ΔĴ(α) of the last accepted step
  double actual_improvement = 0.0;    // J − J_trial of the last accepted step
  double regularization = 0.0;        // μ on return (carried to the next solve)
  int backward_pass_failures = 0;     // sweeps restarted with a larger μ
  int line_search_failures = 0;       // iterations in which no step length was accepted
  SolverTimings timings;
};

class BoxFddp {
 public:
  // Sizes the workspace from the problem, which must outlive the solver and keep its dimensions.
  // Throws std::invalid_argument on inconsistent settings.
  explicit BoxFddp(ShootingProblem& problem, BoxFddpSettings settings = {});

  // Solves from a guess: xs (T+1 states) need not be a rollout of us (T controls); us is projected
  // onto the box first. A guess of the wrong shape returns InvalidInitialGuess, one that evaluates
  // to NaN/∞ returns NonFinite; both leave the current iterate as it was.
  const BoxFddpResult& solve(const std::vector<Eigen::VectorXd>& xs_init, const std::vector<Eigen::VectorXd>& us_init) noexcept;
  // Solves from the current iterate (the last solution, possibly shifted).
  const BoxFddpResult& solve() noexcept;
  // Receding horizon warm start: drops the first node of the iterate and duplicates the last.
  void shiftSolution();

  const std::vector<Eigen::VectorXd>& xs() const { return xs_; }
  const std::vector<Eigen::VectorXd>& us() const { return us_; }
  // Of the last backward pass: δu_t = k_t + K_t δx_t. The MPC applies u = us_0 + K_0 (x − xs_0).
  // They belong to the returned iterate when the status is Converged, and to the iterate before the
  // last accepted step otherwise.
  const std::vector<Eigen::VectorXd>& feedforward() const { return k_; }
  const std::vector<Eigen::MatrixXd>& feedbackGains() const { return K_; }
  const std::vector<Eigen::VectorXd>& feasibilityGaps() const { return gaps_; }
  const std::vector<Eigen::MatrixXd>& valueHessians() const { return Vxx_; }
  const BoxFddpResult& result() const { return result_; }

  const BoxFddpSettings& settings() const { return settings_; }
  void setSettings(const BoxFddpSettings& settings);  // validates like the constructor
  double regularization() const { return regularization_; }

 private:
  // One node's share of the backward pass: its local model Q, the products that form it, and the box-QP
  // of its control step.
  struct BackwardPassNode {
    BackwardPassNode(int nx, int nu, const BoxQpSettings& box_qp_settings);
    Eigen::VectorXd Qx;                 // nx
    Eigen::VectorXd Qu;                 // nu
    Eigen::MatrixXd Qxx;                // nx x nx
    Eigen::MatrixXd Qxu;                // nx x nu
    Eigen::MatrixXd Quu;                // nu x nu
    Eigen::MatrixXd Quu_regularized;    // nu x nu, Q_uu + μI
    Eigen::MatrixXd Vxx_Fu;             // nx x nu, V_xx,t+1 F_u
    Eigen::MatrixXd Gt_Vxx_Fu;          // nx/2 x nu, Gᵀ V_xx,t+1 F_u (Euler structure)
    Eigen::MatrixXd K_transposed;       // nx x nu, Kᵀ as the box-QP computes it
    Eigen::VectorXd Quu_k;              // nu
    Eigen::VectorXd control_step_lower;  // nu, u_lower − u_t: the box in δu
    Eigen::VectorXd control_step_upper;  // nu, u_upper − u_t
    BoxQp box_qp;                       // nu
  };

  using Clock = std::chrono::steady_clock;
  static double seconds(Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double>(to - from).count();
  }
  static void validate(const BoxFddpSettings& settings);
  const BoxFddpResult& solveFromIterate();
  SolverStatus iterate(Clock::time_point start);
  double lineSearch();
  bool evaluateIterate();
  void computeGaps();
  bool backwardPass();
  void expandDense(const ActionData& d, BackwardPassNode& w, const Eigen::MatrixXd& Vxx_next);
  void expandEuler(const ActionData& d, BackwardPassNode& w, const Eigen::MatrixXd& Vxx_next);
  bool computePolicy(int t);
  bool derivativesFinite() const;
  bool tryStep(double alpha, double& trial_cost, double& gap_step_product);
  void acceptStep();
  void increaseRegularization();
  void decreaseRegularization();

  ShootingProblem& problem_;
  BoxFddpSettings settings_;
  int horizon_;  // T
  int nx_;

  std::vector<Eigen::VectorXd> xs_;       // T+1 x nx, iterate
  std::vector<Eigen::VectorXd> us_;       // T x nu(t)
  std::vector<Eigen::VectorXd> xs_try_;   // T+1 x nx, trial of the line search
  std::vector<Eigen::VectorXd> us_try_;   // T x nu(t)
  std::vector<std::unique_ptr<ActionData>> trial_data_;  // T+1, last = terminal; swapped with the problem's
  std::vector<Eigen::VectorXd> gaps_;     // T+1 x nx, f_t
  std::vector<Eigen::VectorXd> Vx_;       // T+1 x nx, value gradient of the local model
  std::vector<Eigen::MatrixXd> Vxx_;      // T+1 x nx x nx, value Hessian
  std::vector<Eigen::VectorXd> Vxx_gap_;  // T+1 x nx, V_xx,t f_t
  std::vector<Eigen::VectorXd> k_;        // T x nu(t), feedforward step
  std::vector<Eigen::MatrixXd> K_;        // T x nu(t) x nx, feedback gains
  std::vector<BackwardPassNode> nodes_;   // T
  Eigen::MatrixXd Fx_T_Vxx_;              // nx x nx, F_xᵀ V_xx,t+1
  // Euler structure (EulerStepStructure), n = nx/2:
  Eigen::MatrixXd Vxx_G_;                 // nx x n, V_xx,t+1 G
  Eigen::MatrixXd Vxx_Fx_;                // nx x nx, V_xx,t+1 F_x
  Eigen::MatrixXd Gt_Vxx_Fx_;             // n x nx, Gᵀ V_xx,t+1 F_x
  Eigen::VectorXd Gt_Vx_next_;            // n, Gᵀ V'_x
  Eigen::MatrixXd A_x_transposed_;        // nx x n, A_xᵀ: contiguous columns for the products below
  Eigen::MatrixXd A_u_transposed_;        // nu x n, A_uᵀ (nu: the largest of the nodes)
  Eigen::VectorXd Vx_next_;               // nx, V'_x = V_x,t+1 + V_xx,t+1 f_t+1
  Eigen::VectorXd state_step_;            // nx, x̂_t = xs_try_t − xs_t

  double cost_ = 0.0;
  double gap_norm_ = 0.0;
  bool feasible_ = false;
  double regularization_;
  // Terms of the model of the cost change along α (see backwardPass in src/solver/box_fddp.cpp):
  double control_gradient_ = 0.0;   // Σ Q_uᵀk
  double control_curvature_ = 0.0;  // Σ kᵀQ_uu k
  double gap_gradient_ = 0.0;       // Σ f_tᵀ V_x,t
  double gap_curvature_ = 0.0;      // Σ f_tᵀ V_xx,t f_t
  BoxFddpResult result_;
};

}  // namespace cfmpc
