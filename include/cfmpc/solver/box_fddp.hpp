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
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfmpc/ocp/action_model.hpp"
#include "cfmpc/ocp/shooting_problem.hpp"
#include "cfmpc/solver/box_qp.hpp"
#include "cfmpc/solver/solver_status.hpp"
#include "cfmpc/solver/warm_start.hpp"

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
  const BoxFddpResult& solve(const std::vector<Eigen::VectorXd>& xs_init, const std::vector<Eigen::VectorXd>& us_init);
  // Solves from the current iterate (the last solution, possibly shifted).
  const BoxFddpResult& solve();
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
  const std::vector<Eigen::VectorXd>& valueGradients() const { return Vx_; }
  const std::vector<Eigen::MatrixXd>& valueHessians() const { return Vxx_; }
  const BoxFddpResult& result() const { return result_; }

  const BoxFddpSettings& settings() const { return settings_; }
  void setSettings(const BoxFddpSettings& settings);  // validates like the constructor
  double regularization() const { return regularization_; }
  void setRegularization(double regularization);

 private:
  struct NodeWorkspace {
    NodeWorkspace(int nx, int nu, const BoxQpSettings& box_qp_settings);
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
  void expandDense(const ActionData& d, NodeWorkspace& w, const Eigen::MatrixXd& Vxx_next);
  void expandEuler(const ActionData& d, NodeWorkspace& w, const Eigen::MatrixXd& Vxx_next);
  bool computePolicy(int t);
  bool derivativesFinite() const;
  bool tryStep(double alpha, double& trial_cost, double& gap_step_product);
  void acceptStep();
  void increaseRegularization() {
    regularization_ = std::min(regularization_ * settings_.regularization_factor, settings_.regularization_max);
  }
  void decreaseRegularization() {
    regularization_ = std::max(regularization_ / settings_.regularization_factor, settings_.regularization_min);
  }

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
  std::vector<NodeWorkspace> nodes_;      // T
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
  // Terms of the model of the cost change along α (see backwardPass):
  double control_gradient_ = 0.0;   // Σ Q_uᵀk
  double control_curvature_ = 0.0;  // Σ kᵀQ_uu k
  double gap_gradient_ = 0.0;       // Σ f_tᵀ V_x,t
  double gap_curvature_ = 0.0;      // Σ f_tᵀ V_xx,t f_t
  BoxFddpResult result_;
};

namespace detail {
// ½(V_xx + V_xxᵀ) in place: V_xx is symmetric in exact arithmetic, not after rounding in Q_xu K.
inline void symmetrize(Eigen::MatrixXd& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = j + 1; i < m.rows(); ++i) {
      const double mean = 0.5 * (m(i, j) + m(j, i));
      m(i, j) = mean;
      m(j, i) = mean;
    }
}

// A NaN or ∞ anywhere makes the sum non-finite: one pass of additions, several times cheaper than
// Eigen's allFinite(). (Finite entries near 1e308 can overflow the sum; they are rejected too.)
template <class Derived>
bool sumIsFinite(const Eigen::MatrixBase<Derived>& m) {
  return std::isfinite(m.sum());
}
}  // namespace detail

namespace detail {
// The products of one node of the backward pass with n = N and nu = N (full actuation) fixed at compile
// time, or Dynamic. At these sizes (14 x 7 times 7 x 14) Eigen's blocked GEMM spends more on packing than
// on flops; fixed sizes give unrolled kernels, and left factors are kept column-major (A_xᵀ is stored)
// so that every product runs on contiguous columns (callgrind: 2.9k instructions per 14 x 7 x 14
// product, against 5.7k for the GEMM and 4.6k with a transposed left factor).
template <int N>
struct NodeKernels {
  static constexpr int NX = N == Eigen::Dynamic ? Eigen::Dynamic : 2 * N;
  template <int R, int C>
  using Map = Eigen::Map<Eigen::Matrix<double, R, C>>;
  template <int R, int C>
  using ConstMap = Eigen::Map<const Eigen::Matrix<double, R, C>>;

  struct EulerBuffers {
    Eigen::MatrixXd &VG, &VFx, &GtVFx, &A_xT, &A_uT;
    Eigen::VectorXd& Gtv;
  };
  struct NodeModel {
    Eigen::MatrixXd &Qxx, &Qxu, &Quu, &VFu, &GtVFu;
    Eigen::VectorXd &Qx, &Qu;
  };

  // See BoxFddp::expandEuler.
  static void expandEuler(const ActionData& d, const Eigen::MatrixXd& V_next, const Eigen::VectorXd& v_next,
                          const EulerBuffers& b, const NodeModel& q) {
    const EulerStepStructure& e = d.euler;
    const Eigen::Index n = b.Gtv.size(), nx = 2 * n, nu = q.Qu.size();
    const double dt = e.time_step, c = e.position_gain;
    ConstMap<NX, NX> V(V_next.data(), nx, nx);
    ConstMap<NX, 1> v(v_next.data(), nx);
    Map<NX, N> VG(b.VG.data(), nx, n);
    Map<NX, NX> VFx(b.VFx.data(), nx, nx);
    Map<N, NX> GtVFx(b.GtVFx.data(), n, nx);
    Map<NX, N> A_xT(b.A_xT.data(), nx, n);
    Map<N, 1> Gtv(b.Gtv.data(), n);
    Map<NX, NX> Qxx(q.Qxx.data(), nx, nx);
    Map<NX, 1> Qx(q.Qx.data(), nx);

    A_xT = ConstMap<N, NX>(e.acceleration_dx.data(), n, nx).transpose();
    VG = c * V.leftCols(n) + dt * V.rightCols(n);
    VFx.leftCols(n) = V.leftCols(n);
    VFx.rightCols(n) = dt * V.leftCols(n) + V.rightCols(n);
    VFx.noalias() += VG.lazyProduct(A_xT.transpose());
    GtVFx = c * VFx.topRows(n) + dt * VFx.bottomRows(n);
    Qxx = ConstMap<NX, NX>(d.Lxx.data(), nx, nx);
    Qxx.topRows(n) += VFx.topRows(n);
    Qxx.bottomRows(n) += dt * VFx.topRows(n) + VFx.bottomRows(n);
    Qxx.noalias() += A_xT.lazyProduct(GtVFx);

    Gtv = c * v.head(n) + dt * v.tail(n);
    Qx = ConstMap<NX, 1>(d.Lx.data(), nx);
    Qx.head(n) += v.head(n);
    Qx.tail(n) += dt * v.head(n) + v.tail(n);
    Qx.noalias() += A_xT.lazyProduct(Gtv);
    if (nu == 0) return;

    ConstMap<N, N> A_u(e.acceleration_du.data(), n, nu);
    Map<N, N> A_uT(b.A_uT.data(), nu, n);
    Map<NX, N> VFu(q.VFu.data(), nx, nu);
    Map<N, N> GtVFu(q.GtVFu.data(), n, nu);
    Map<NX, N> Qxu(q.Qxu.data(), nx, nu);
    Map<N, 1> Qu(q.Qu.data(), nu);
    Map<N, N> Quu(q.Quu.data(), nu, nu);
    A_uT = A_u.transpose();
    VFu.noalias() = VG.lazyProduct(A_u);
    GtVFu = c * VFu.topRows(n) + dt * VFu.bottomRows(n);
    Qu = ConstMap<N, 1>(d.Lu.data(), nu);
    Qu.noalias() += A_uT.lazyProduct(Gtv);
    Qxu = ConstMap<NX, N>(d.Lxu.data(), nx, nu);
    Qxu.topRows(n) += VFu.topRows(n);
    Qxu.bottomRows(n) += dt * VFu.topRows(n) + VFu.bottomRows(n);
    Qxu.noalias() += A_xT.lazyProduct(GtVFu);
    Quu = ConstMap<N, N>(d.Luu.data(), nu, nu);
    Quu.noalias() += A_uT.lazyProduct(GtVFu);
  }

  // V_x += Q_xu k, V_xx += Q_xu K.
  static void updateValue(const Eigen::MatrixXd& Qxu_buffer, const Eigen::VectorXd& k_buffer,
                          const Eigen::MatrixXd& K_buffer, Eigen::VectorXd& Vx_buffer, Eigen::MatrixXd& Vxx_buffer) {
    const Eigen::Index nx = Qxu_buffer.rows(), nu = Qxu_buffer.cols();
    ConstMap<NX, N> Qxu(Qxu_buffer.data(), nx, nu);
    Map<NX, NX> Vxx(Vxx_buffer.data(), nx, nx);
    Map<NX, 1> Vx(Vx_buffer.data(), nx);
    Vx.noalias() += Qxu.lazyProduct(ConstMap<N, 1>(k_buffer.data(), nu));
    Vxx.noalias() += Qxu.lazyProduct(ConstMap<N, NX>(K_buffer.data(), nu, nx));
  }
};

// Calls f(NodeKernels<N>{}) with N fixed for the arms we ship (n = nu = 7, and 6), Dynamic otherwise.
template <class F>
void withNodeKernels(Eigen::Index nx, Eigen::Index nu, F&& f) {
  if (nx == 14 && (nu == 7 || nu == 0)) f(NodeKernels<7>{});
  else if (nx == 12 && (nu == 6 || nu == 0)) f(NodeKernels<6>{});
  else f(NodeKernels<Eigen::Dynamic>{});
}
}  // namespace detail

inline BoxFddp::NodeWorkspace::NodeWorkspace(int nx, int nu, const BoxQpSettings& box_qp_settings)
    : Qx(Eigen::VectorXd::Zero(nx)),
      Qu(Eigen::VectorXd::Zero(nu)),
      Qxx(Eigen::MatrixXd::Zero(nx, nx)),
      Qxu(Eigen::MatrixXd::Zero(nx, nu)),
      Quu(Eigen::MatrixXd::Zero(nu, nu)),
      Quu_regularized(Eigen::MatrixXd::Zero(nu, nu)),
      Vxx_Fu(Eigen::MatrixXd::Zero(nx, nu)),
      Gt_Vxx_Fu(Eigen::MatrixXd::Zero(nx / 2, nu)),
      K_transposed(Eigen::MatrixXd::Zero(nx, nu)),
      Quu_k(Eigen::VectorXd::Zero(nu)),
      control_step_lower(Eigen::VectorXd::Zero(nu)),
      control_step_upper(Eigen::VectorXd::Zero(nu)),
      box_qp(nu, box_qp_settings) {}

inline void BoxFddp::validate(const BoxFddpSettings& s) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("BoxFddpSettings: " + what); };
  if (s.max_iterations < 0) fail("max_iterations = " + std::to_string(s.max_iterations) + ", expected ≥ 0");
  if (!(s.regularization_min > 0.0) || !(s.regularization_max >= s.regularization_min))
    fail("regularization bounds [" + std::to_string(s.regularization_min) + ", " +
         std::to_string(s.regularization_max) + "], expected 0 < min ≤ max");
  if (!(s.regularization_factor > 1.0))
    fail("regularization_factor = " + std::to_string(s.regularization_factor) + ", expected > 1");
  if (s.line_search_steps < 1) fail("line_search_steps = " + std::to_string(s.line_search_steps) + ", expected ≥ 1");
  if (!(s.line_search_factor > 0.0 && s.line_search_factor < 1.0))
    fail("line_search_factor = " + std::to_string(s.line_search_factor) + ", expected in (0, 1)");
  if (!(s.armijo_acceptance > 0.0 && s.armijo_acceptance < 1.0))
    fail("armijo_acceptance = " + std::to_string(s.armijo_acceptance) + ", expected in (0, 1)");
  if (!(s.cost_increase_acceptance >= 1.0))
    fail("cost_increase_acceptance = " + std::to_string(s.cost_increase_acceptance) + ", expected ≥ 1");
  if (!(s.feasibility_tolerance >= 0.0) || !(s.stopping_tolerance >= 0.0))
    fail("negative or NaN stopping/feasibility tolerance");
  if (!(s.time_budget > 0.0)) fail("time_budget = " + std::to_string(s.time_budget) + " s, expected > 0");
}

inline BoxFddp::BoxFddp(ShootingProblem& problem, BoxFddpSettings settings)
    : problem_(problem),
      settings_(settings),
      horizon_(problem.horizon()),
      nx_(problem.nx()),
      Fx_T_Vxx_(Eigen::MatrixXd::Zero(problem.nx(), problem.nx())),
      Vxx_G_(Eigen::MatrixXd::Zero(problem.nx(), problem.nx() / 2)),
      Vxx_Fx_(Eigen::MatrixXd::Zero(problem.nx(), problem.nx())),
      Gt_Vxx_Fx_(Eigen::MatrixXd::Zero(problem.nx() / 2, problem.nx())),
      Gt_Vx_next_(Eigen::VectorXd::Zero(problem.nx() / 2)),
      A_x_transposed_(Eigen::MatrixXd::Zero(problem.nx(), problem.nx() / 2)),
      Vx_next_(Eigen::VectorXd::Zero(problem.nx())),
      state_step_(Eigen::VectorXd::Zero(problem.nx())) {
  validate(settings_);
  regularization_ =
      std::clamp(settings_.regularization_initial, settings_.regularization_min, settings_.regularization_max);
  const auto T = static_cast<size_t>(horizon_);
  xs_ = problem.initialStates();
  xs_try_ = xs_;
  us_ = problem.zeroControls();
  us_try_ = us_;
  gaps_.assign(T + 1, Eigen::VectorXd::Zero(nx_));
  Vx_.assign(T + 1, Eigen::VectorXd::Zero(nx_));
  Vxx_.assign(T + 1, Eigen::MatrixXd::Zero(nx_, nx_));
  Vxx_gap_.assign(T + 1, Eigen::VectorXd::Zero(nx_));
  k_ = us_;
  K_.reserve(T);
  nodes_.reserve(T);
  trial_data_.reserve(T + 1);
  for (int t = 0; t < horizon_; ++t) {
    const int nu = problem.nu(t);
    K_.push_back(Eigen::MatrixXd::Zero(nu, nx_));
    nodes_.emplace_back(nx_, nu, settings_.box_qp);
    trial_data_.push_back(problem.runningModel(t).createData());
  }
  trial_data_.push_back(problem.terminalModel().createData());
  int nu_max = 0;
  for (int t = 0; t < horizon_; ++t) nu_max = std::max(nu_max, problem.nu(t));
  A_u_transposed_ = Eigen::MatrixXd::Zero(nu_max, nx_ / 2);
  result_.regularization = regularization_;
}

inline void BoxFddp::setSettings(const BoxFddpSettings& settings) {
  validate(settings);
  settings_ = settings;
  for (auto& node : nodes_) node.box_qp.settings() = settings_.box_qp;
  regularization_ = std::clamp(regularization_, settings_.regularization_min, settings_.regularization_max);
}

inline void BoxFddp::setRegularization(double regularization) {
  regularization_ = std::clamp(regularization, settings_.regularization_min, settings_.regularization_max);
}

inline void BoxFddp::shiftSolution() {
  shiftHorizon(xs_, us_);
  for (int t = 0; t + 1 < horizon_; ++t)
    if (k_[t].size() == k_[t + 1].size()) k_[t] = k_[t + 1];
}

inline const BoxFddpResult& BoxFddp::solve(const std::vector<Eigen::VectorXd>& xs_init,
                                           const std::vector<Eigen::VectorXd>& us_init) {
  bool valid = xs_init.size() == xs_.size() && us_init.size() == us_.size();
  for (size_t t = 0; valid && t < xs_.size(); ++t) valid = xs_init[t].size() == nx_;
  for (size_t t = 0; valid && t < us_.size(); ++t) valid = us_init[t].size() == us_[t].size();
  if (!valid) {
    result_ = BoxFddpResult{};
    result_.status = SolverStatus::InvalidInitialGuess;
    result_.regularization = regularization_;
    return result_;
  }
  // The guess goes through the trial buffers so that the current iterate survives a guess that
  // cannot be evaluated.
  for (size_t t = 0; t < xs_.size(); ++t) {
    xs_try_[t] = xs_init[t];
    xs_[t].swap(xs_try_[t]);
  }
  for (size_t t = 0; t < us_.size(); ++t) {
    us_try_[t] = us_init[t];
    us_[t].swap(us_try_[t]);
  }
  solveFromIterate();
  if (result_.status == SolverStatus::NonFinite && !std::isfinite(result_.cost)) {
    for (size_t t = 0; t < xs_.size(); ++t) xs_[t].swap(xs_try_[t]);
    for (size_t t = 0; t < us_.size(); ++t) us_[t].swap(us_try_[t]);
  }
  return result_;
}

inline const BoxFddpResult& BoxFddp::solve() { return solveFromIterate(); }

inline bool BoxFddp::evaluateIterate() {
  for (int t = 0; t < horizon_; ++t) {
    const ActionModel& model = problem_.runningModel(t);
    if (model.hasControlLimits()) us_[t] = us_[t].cwiseMax(model.controlLower()).cwiseMin(model.controlUpper());
  }
  cost_ = problem_.calc(xs_, us_);
  bool finite = std::isfinite(cost_);
  for (int t = 0; finite && t < horizon_; ++t) finite = problem_.runningData(t).xnext.allFinite();
  if (!finite) return false;
  computeGaps();
  return std::isfinite(gap_norm_);  // a NaN x̃ shows here
}

inline void BoxFddp::computeGaps() {
  gaps_[0] = problem_.initialState() - xs_[0];
  gap_norm_ = gaps_[0].lpNorm<Eigen::Infinity>();
  for (int t = 0; t < horizon_; ++t) {
    gaps_[t + 1] = problem_.runningData(t).xnext - xs_[t + 1];
    gap_norm_ = std::max(gap_norm_, gaps_[t + 1].lpNorm<Eigen::Infinity>());
  }
  feasible_ = gap_norm_ <= settings_.feasibility_tolerance;
}

inline bool BoxFddp::derivativesFinite() const {
  for (int t = 0; t < horizon_; ++t) {
    const ActionData& d = problem_.runningData(t);
    if (!(d.Fx.allFinite() && d.Fu.allFinite() && d.Lx.allFinite() && d.Lu.allFinite() && d.Lxx.allFinite() &&
          d.Lxu.allFinite() && d.Luu.allFinite()))
      return false;
  }
  const ActionData& d = problem_.terminalData();
  return d.Lx.allFinite() && d.Lxx.allFinite();
}

// Control step at node t: Mastalli's box-QP on H = Q_uu + μI, g = Q_u, in the box
// u_lower − u_t ≤ δu ≤ u_upper − u_t, then K = −H_ff⁻¹ Q_ux,f with zero rows where clamped.
inline bool BoxFddp::computePolicy(int t) {
  NodeWorkspace& w = nodes_[static_cast<size_t>(t)];
  const ActionModel& model = problem_.runningModel(t);
  auto& k = k_[static_cast<size_t>(t)];
  auto& K = K_[static_cast<size_t>(t)];
  w.Quu_regularized = w.Quu;
  w.Quu_regularized.diagonal().array() += regularization_;
  BoxQpStatus status;
  if (model.hasControlLimits() && (feasible_ || settings_.box_qp_while_infeasible)) {
    w.control_step_lower = model.controlLower() - us_[static_cast<size_t>(t)];
    w.control_step_upper = model.controlUpper() - us_[static_cast<size_t>(t)];
    status = w.box_qp.solve(w.Quu_regularized, w.Qu, w.control_step_lower, w.control_step_upper, k);
  } else {
    status = w.box_qp.solveUnconstrained(w.Quu_regularized, w.Qu, k);
  }
  if (status == BoxQpStatus::NotPositiveDefinite || status == BoxQpStatus::LineSearchFailed) return false;
  w.K_transposed = -w.Qxu;
  w.box_qp.solveFreeOnTheRight(w.K_transposed);
  K = w.K_transposed.transpose();
  return true;
}

// Riccati sweep on the local model with gaps (Mastalli's feasibility-driven backward pass): with
// V'_x = V_x + V_xx f, the value gradient at the far end of the gap,
//   Q_x = L_x + F_xᵀV'_x,  Q_u = L_u + F_uᵀV'_x,
//   Q_xx = L_xx + F_xᵀV_xx F_x,  Q_xu = L_xu + F_xᵀV_xx F_u,  Q_uu = L_uu + F_uᵀV_xx F_u,
// then, because the box-QP is stationary on its free rows (Q_uu k + Q_u = 0 there, Q_uu taken with
// its μI) and K is zero on the clamped ones, the general DDP update reduces to
//   V_x = Q_x + Q_xu k,  V_xx = Q_xx + Q_xu K.
// It also gathers the terms of the model of the cost change along the FDDP rollout with step α:
//   ΔJ(α) = α (Σ Q_uᵀk + Σ f_tᵀ(V_x,t + V_xx,t f_t)) + ½α² (Σ kᵀQ_uu k − Σ f_tᵀV_xx,t f_t) − (1 − α) Σ f_tᵀV_xx,t x̂_t,
// x̂_t = xs_try,t − xs_t: the linearized cost of the trajectory δx = x̂, δu = αk + K x̂, summed
// with the value-function identities above; exact for linear dynamics with quadratic cost.
inline bool BoxFddp::backwardPass() {
  const auto T = static_cast<size_t>(horizon_);
  Vx_[T] = problem_.terminalData().Lx;
  Vxx_[T] = problem_.terminalData().Lxx;
  control_gradient_ = 0.0;
  control_curvature_ = 0.0;
  for (int ti = horizon_ - 1; ti >= 0; --ti) {
    const auto t = static_cast<size_t>(ti);
    const ActionData& d = problem_.runningData(ti);
    NodeWorkspace& w = nodes_[t];
    if (feasible_) {
      Vx_next_ = Vx_[t + 1];
    } else {
      Vxx_gap_[t + 1].noalias() = Vxx_[t + 1] * gaps_[t + 1];
      Vx_next_ = Vx_[t + 1] + Vxx_gap_[t + 1];
    }
    const EulerStepStructure& euler = d.euler;
    if (settings_.use_euler_structure && euler.valid && 2 * euler.acceleration_dx.rows() == nx_ &&
        euler.acceleration_du.cols() == w.Qu.size())
      expandEuler(d, w, Vxx_[t + 1]);
    else
      expandDense(d, w, Vxx_[t + 1]);
    Vx_[t] = w.Qx;
    Vxx_[t] = w.Qxx;
    if (w.Qu.size() > 0) {
      if (!computePolicy(ti)) return false;
      detail::withNodeKernels(nx_, w.Qu.size(), [&](auto kernels) {
        decltype(kernels)::updateValue(w.Qxu, k_[t], K_[t], Vx_[t], Vxx_[t]);
      });
      w.Quu_k.noalias() = w.Quu * k_[t];
      control_gradient_ += w.Qu.dot(k_[t]);
      control_curvature_ += k_[t].dot(w.Quu_k);
    }
    detail::symmetrize(Vxx_[t]);
    if (!detail::sumIsFinite(Vx_[t]) || !detail::sumIsFinite(Vxx_[t])) return false;
  }
  gap_gradient_ = 0.0;
  gap_curvature_ = 0.0;
  if (!feasible_) {
    Vxx_gap_[0].noalias() = Vxx_[0] * gaps_[0];
    for (size_t t = 0; t <= T; ++t) {
      gap_gradient_ += gaps_[t].dot(Vx_[t]);
      gap_curvature_ += gaps_[t].dot(Vxx_gap_[t]);
    }
  }
  return std::isfinite(control_gradient_ + control_curvature_ + gap_gradient_ + gap_curvature_);
}

// The local model Q of node t from its derivatives and the next node's value (V_x', V_xx,t+1):
//   Q_x = L_x + F_xᵀ V_x',  Q_u = L_u + F_uᵀ V_x',
//   Q_xx = L_xx + F_xᵀ V_xx F_x,  Q_xu = L_xu + F_xᵀ V_xx F_u,  Q_uu = L_uu + F_uᵀ V_xx F_u.
inline void BoxFddp::expandDense(const ActionData& d, NodeWorkspace& w, const Eigen::MatrixXd& Vxx_next) {
  Fx_T_Vxx_.noalias() = d.Fx.transpose() * Vxx_next;
  w.Qx = d.Lx;
  w.Qx.noalias() += d.Fx.transpose() * Vx_next_;
  w.Qxx = d.Lxx;
  w.Qxx.noalias() += Fx_T_Vxx_ * d.Fx;
  if (w.Qu.size() == 0) return;
  w.Vxx_Fu.noalias() = Vxx_next * d.Fu;
  w.Qu = d.Lu;
  w.Qu.noalias() += d.Fu.transpose() * Vx_next_;
  w.Qxu = d.Lxu;
  w.Qxu.noalias() += Fx_T_Vxx_ * d.Fu;
  w.Quu = d.Luu;
  w.Quu.noalias() += d.Fu.transpose() * w.Vxx_Fu;
}


// The same with F_x = E + G A_x, F_u = G A_u (EulerStepStructure): products with E = [I Δt·I; 0 I] and
// G = [c·I; Δt·I] are sums of blocks, so only A_x and A_u are multiplied:
//   V F_x = V E + (V G) A_x,  F_xᵀ Y = Eᵀ Y + A_xᵀ (Gᵀ Y),  V F_u = (V G) A_u,  F_uᵀ Y = A_uᵀ (Gᵀ Y),
// about half the flops of the dense products.
inline void BoxFddp::expandEuler(const ActionData& d, NodeWorkspace& w, const Eigen::MatrixXd& Vxx_next) {
  detail::withNodeKernels(nx_, w.Qu.size(), [&](auto kernels) {
    decltype(kernels)::expandEuler(d, Vxx_next, Vx_next_,
                                   {Vxx_G_, Vxx_Fx_, Gt_Vxx_Fx_, A_x_transposed_, A_u_transposed_, Gt_Vx_next_},
                                   {w.Qxx, w.Qxu, w.Quu, w.Vxx_Fu, w.Gt_Vxx_Fu, w.Qx, w.Qu});
  });
}

// Mastalli's feasibility-driven nonlinear rollout: xs_try,0 = x̃ − (1 − α) f_0, u_try,t = clamp(u_t + α k_t +
// K_t x̂_t), xs_try,t+1 = F(xs_try,t, u_try,t) − (1 − α) f_t+1, so each gap shrinks to (1 − α) f_t.
// Returns false on a non-finite value anywhere; gap_step_product is Σ f_tᵀ V_xx,t x̂_t.
inline bool BoxFddp::tryStep(double alpha, double& trial_cost, double& gap_step_product) {
  const double gap_kept = 1.0 - alpha;
  trial_cost = 0.0;
  gap_step_product = 0.0;
  xs_try_[0] = problem_.initialState();
  if (!feasible_) xs_try_[0].noalias() -= gap_kept * gaps_[0];
  for (int ti = 0; ti < horizon_; ++ti) {
    const auto t = static_cast<size_t>(ti);
    const ActionModel& model = problem_.runningModel(ti);
    ActionData& data = *trial_data_[t];
    state_step_ = xs_try_[t] - xs_[t];
    if (!feasible_) gap_step_product += Vxx_gap_[t].dot(state_step_);
    us_try_[t] = us_[t] + alpha * k_[t];
    us_try_[t].noalias() += K_[t] * state_step_;
    if (model.hasControlLimits()) us_try_[t] = us_try_[t].cwiseMax(model.controlLower()).cwiseMin(model.controlUpper());
    model.calc(data, xs_try_[t], us_try_[t]);
    if (!std::isfinite(data.cost) || !data.xnext.allFinite()) return false;
    trial_cost += data.cost;
    xs_try_[t + 1] = data.xnext;
    if (!feasible_) xs_try_[t + 1].noalias() -= gap_kept * gaps_[t + 1];
  }
  const auto T = static_cast<size_t>(horizon_);
  if (!feasible_) {
    state_step_ = xs_try_[T] - xs_[T];
    gap_step_product += Vxx_gap_[T].dot(state_step_);
  }
  ActionData& terminal = *trial_data_[T];
  problem_.terminalModel().calc(terminal, xs_try_[T]);
  trial_cost += terminal.cost;
  return std::isfinite(trial_cost) && std::isfinite(gap_step_product);
}

inline void BoxFddp::acceptStep() {
  for (size_t t = 0; t < xs_.size(); ++t) xs_[t].swap(xs_try_[t]);
  for (size_t t = 0; t < us_.size(); ++t) us_[t].swap(us_try_[t]);
  for (int t = 0; t <= horizon_; ++t) problem_.swapData(t, trial_data_[static_cast<size_t>(t)]);
  computeGaps();
}

inline const BoxFddpResult& BoxFddp::solveFromIterate() {
  const Clock::time_point start = Clock::now();
  result_ = BoxFddpResult{};
  if (settings_.reset_regularization)
    regularization_ =
        std::clamp(settings_.regularization_initial, settings_.regularization_min, settings_.regularization_max);
  const bool evaluated = evaluateIterate();
  result_.timings.calc_diff += seconds(start, Clock::now());
  if (evaluated) {
    result_.status = iterate(start);
    result_.cost = cost_;
  } else {
    result_.status = SolverStatus::NonFinite;
    result_.cost = std::numeric_limits<double>::infinity();
    gap_norm_ = std::numeric_limits<double>::infinity();
    feasible_ = false;
  }
  result_.feasibility_gap_norm = gap_norm_;
  result_.feasible = feasible_;
  result_.regularization = regularization_;
  result_.timings.total = seconds(start, Clock::now());
  return result_;
}

inline SolverStatus BoxFddp::iterate(Clock::time_point start) {
  bool derivatives_current = false;
  double longest_iteration = 0.0;
  for (int& iteration = result_.iterations;; ++iteration) {
    const Clock::time_point iteration_start = Clock::now();
    if (iteration >= settings_.max_iterations) return SolverStatus::MaxIterations;
    if (iteration > 0 && seconds(start, iteration_start) + longest_iteration > settings_.time_budget)
      return SolverStatus::TimeBudget;
    if (!derivatives_current) {
      problem_.calcDiff(xs_, us_);
      derivatives_current = true;
    }
    const Clock::time_point backward_start = Clock::now();
    result_.timings.calc_diff += seconds(iteration_start, backward_start);

    // A failed sweep (Q_uu + μI not positive definite, or a non-finite value) is retried with a
    // larger μ on the same derivatives.
    while (!backwardPass()) {
      ++result_.backward_pass_failures;
      if (!derivativesFinite()) return SolverStatus::NonFinite;
      if (regularization_ >= settings_.regularization_max) return SolverStatus::RegularizationLimit;
      increaseRegularization();
    }
    const Clock::time_point forward_start = Clock::now();
    result_.timings.backward_pass += seconds(backward_start, forward_start);

    result_.stopping_criterion = std::abs(control_gradient_ + 0.5 * control_curvature_);
    if (feasible_ && result_.stopping_criterion <= settings_.stopping_tolerance) return SolverStatus::Converged;

    const double alpha = lineSearch();
    result_.timings.forward_pass += seconds(forward_start, Clock::now());
    if (alpha > 0.0) {
      derivatives_current = false;
      if (alpha >= settings_.regularization_decrease_step) decreaseRegularization();
      if (alpha <= settings_.regularization_increase_step) increaseRegularization();
    } else {
      ++result_.line_search_failures;
      if (regularization_ >= settings_.regularization_max) {
        ++iteration;
        return SolverStatus::LineSearchFailed;
      }
      increaseRegularization();
    }
    longest_iteration = std::max(longest_iteration, seconds(iteration_start, Clock::now()));
  }
}

// Tries α = 1, ½, … and accepts the first step that passes the test on the model ΔJ(α) of the cost
// change (see backwardPass). Returns the accepted α, or 0 if none.
inline double BoxFddp::lineSearch() {
  const double model_gradient = control_gradient_ + gap_gradient_ + gap_curvature_;
  const double model_curvature = control_curvature_ - gap_curvature_;
  const double noise_level = settings_.no_improvement_tolerance * (1.0 + std::abs(cost_));
  double alpha = 1.0;
  for (int i = 0; i < settings_.line_search_steps; ++i, alpha *= settings_.line_search_factor) {
    double trial_cost = 0.0, gap_step_product = 0.0;
    if (!tryStep(alpha, trial_cost, gap_step_product)) continue;
    const double expected =
        -(alpha * model_gradient + 0.5 * alpha * alpha * model_curvature - (1.0 - alpha) * gap_step_product);
    const double actual = cost_ - trial_cost;
    bool accepted;
    if (std::abs(expected) <= noise_level && std::abs(actual) <= noise_level)
      accepted = true;
    else if (expected > 0.0)
      accepted = actual >= settings_.armijo_acceptance * expected;
    else
      accepted = actual >= settings_.cost_increase_acceptance * expected;
    if (accepted) {
      acceptStep();
      cost_ = trial_cost;
      result_.step_length = alpha;
      result_.expected_improvement = expected;
      result_.actual_improvement = actual;
      return alpha;
    }
  }
  return 0.0;
}

}  // namespace cfmpc
