// See cfmpc/solver/box_fddp.hpp.

#include "cfmpc/solver/box_fddp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cfmpc/solver/detail/backward_pass_kernels.hpp"
#include "cfmpc/solver/detail/matrix_vector_product.hpp"
#include "cfmpc/solver/warm_start.hpp"

namespace cfmpc {
namespace {
// ½(V_xx + V_xxᵀ) in place: V_xx is symmetric in exact arithmetic, not after rounding in Q_xu K. With the
// size N fixed (the arms' 14 and 12) the loops unroll; the arithmetic is the same.
template <int N>
void symmetrizeOfSize(Eigen::MatrixXd& m) {
  const Eigen::Index n = N == Eigen::Dynamic ? m.rows() : N;
  double* a = m.data();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double mean = 0.5 * (a[i + j * n] + a[j + i * n]);
      a[i + j * n] = mean;
      a[j + i * n] = mean;
    }
}

void symmetrize(Eigen::MatrixXd& m) {
  if (m.rows() == 14) symmetrizeOfSize<14>(m);
  else if (m.rows() == 12) symmetrizeOfSize<12>(m);
  else symmetrizeOfSize<Eigen::Dynamic>(m);
}

// K = (Kᵀ)ᵀ, a copy: with the sizes fixed (nu x nx = 7 x 14, 6 x 12) it unrolls instead of paying the
// dynamic transpose's index arithmetic on each entry.
void transposeInto(const Eigen::MatrixXd& K_transposed, Eigen::MatrixXd& K) {
  const Eigen::Index nx = K_transposed.rows(), nu = K_transposed.cols();
  if (nx == 14 && nu == 7)
    Eigen::Map<Eigen::Matrix<double, 7, 14>>(K.data()) = Eigen::Map<const Eigen::Matrix<double, 14, 7>>(K_transposed.data()).transpose();
  else if (nx == 12 && nu == 6)
    Eigen::Map<Eigen::Matrix<double, 6, 12>>(K.data()) = Eigen::Map<const Eigen::Matrix<double, 12, 6>>(K_transposed.data()).transpose();
  else
    K = K_transposed.transpose();
}

// A NaN or ∞ anywhere makes the sum non-finite: one pass of additions, several times cheaper than
// Eigen's allFinite(). (Finite entries near 1e308 can overflow the sum; they are rejected too.)
template <class Derived>
bool sumIsFinite(const Eigen::MatrixBase<Derived>& m) {
  return std::isfinite(m.sum());
}
}  // namespace

BoxFddp::BackwardPassNode::BackwardPassNode(int nx, int nu, const BoxQpSettings& box_qp_settings)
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

void BoxFddp::validate(const BoxFddpSettings& s) {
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

BoxFddp::BoxFddp(ShootingProblem& problem, BoxFddpSettings settings)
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

void BoxFddp::setSettings(const BoxFddpSettings& settings) {
  validate(settings);
  settings_ = settings;
  for (auto& node : nodes_) node.box_qp.settings() = settings_.box_qp;
  regularization_ = std::clamp(regularization_, settings_.regularization_min, settings_.regularization_max);
}

void BoxFddp::increaseRegularization() {
  regularization_ = std::min(regularization_ * settings_.regularization_factor, settings_.regularization_max);
}

void BoxFddp::decreaseRegularization() {
  regularization_ = std::max(regularization_ / settings_.regularization_factor, settings_.regularization_min);
}

void BoxFddp::shiftSolution() {
  shiftHorizon(xs_, us_);
  for (int t = 0; t + 1 < horizon_; ++t)
    if (k_[t].size() == k_[t + 1].size()) k_[t] = k_[t + 1];
}

const BoxFddpResult& BoxFddp::solve(const std::vector<Eigen::VectorXd>& xs_init,
                                    const std::vector<Eigen::VectorXd>& us_init) noexcept {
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

const BoxFddpResult& BoxFddp::solve() noexcept { return solveFromIterate(); }

bool BoxFddp::evaluateIterate() {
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

void BoxFddp::computeGaps() {
  gaps_[0] = problem_.initialState() - xs_[0];
  gap_norm_ = gaps_[0].lpNorm<Eigen::Infinity>();
  for (int t = 0; t < horizon_; ++t) {
    gaps_[t + 1] = problem_.runningData(t).xnext - xs_[t + 1];
    gap_norm_ = std::max(gap_norm_, gaps_[t + 1].lpNorm<Eigen::Infinity>());
  }
  feasible_ = gap_norm_ <= settings_.feasibility_tolerance;
}

bool BoxFddp::derivativesFinite() const {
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
bool BoxFddp::computePolicy(int t) {
  BackwardPassNode& w = nodes_[static_cast<size_t>(t)];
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
  transposeInto(w.K_transposed, K);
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
bool BoxFddp::backwardPass() {
  const auto T = static_cast<size_t>(horizon_);
  Vx_[T] = problem_.terminalData().Lx;
  Vxx_[T] = problem_.terminalData().Lxx;
  control_gradient_ = 0.0;
  control_curvature_ = 0.0;
  for (int ti = horizon_ - 1; ti >= 0; --ti) {
    const auto t = static_cast<size_t>(ti);
    const ActionData& d = problem_.runningData(ti);
    BackwardPassNode& w = nodes_[t];
    if (feasible_) {
      Vx_next_ = Vx_[t + 1];
    } else {
      detail::matrixVectorProduct<false>(Vxx_[t + 1], gaps_[t + 1], Vxx_gap_[t + 1]);
      Vx_next_ = Vx_[t + 1] + Vxx_gap_[t + 1];
    }
    const EulerStepStructure& euler = d.euler;
    if (settings_.use_euler_structure && euler.valid && 2 * euler.acceleration_dx.rows() == nx_ &&
        euler.acceleration_du.cols() == w.Qu.size())
      expandEuler(d, w, Vxx_[t + 1]);
    else
      expandDense(d, w, Vxx_[t + 1]);
    if (w.Qu.size() == 0) {
      Vx_[t] = w.Qx;
      Vxx_[t] = w.Qxx;
    } else {
      if (!computePolicy(ti)) return false;
      detail::withNodeKernels(nx_, w.Qu.size(), [&](auto kernels) {
        decltype(kernels)::updateValue(w.Qx, w.Qxx, w.Qxu, k_[t], K_[t], Vx_[t], Vxx_[t]);
      });
      detail::matrixVectorProduct<false>(w.Quu, k_[t], w.Quu_k);
      control_gradient_ += w.Qu.dot(k_[t]);
      control_curvature_ += k_[t].dot(w.Quu_k);
    }
    symmetrize(Vxx_[t]);
    if (!sumIsFinite(Vx_[t]) || !sumIsFinite(Vxx_[t])) return false;
  }
  gap_gradient_ = 0.0;
  gap_curvature_ = 0.0;
  if (!feasible_) {
    detail::matrixVectorProduct<false>(Vxx_[0], gaps_[0], Vxx_gap_[0]);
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
void BoxFddp::expandDense(const ActionData& d, BackwardPassNode& w, const Eigen::MatrixXd& Vxx_next) {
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
void BoxFddp::expandEuler(const ActionData& d, BackwardPassNode& w, const Eigen::MatrixXd& Vxx_next) {
  detail::withNodeKernels(nx_, w.Qu.size(), [&](auto kernels) {
    decltype(kernels)::expandEuler(d, Vxx_next, Vx_next_,
                                   {Vxx_G_, Vxx_Fx_, Gt_Vxx_Fx_, A_x_transposed_, A_u_transposed_, Gt_Vx_next_},
                                   {w.Qxx, w.Qxu, w.Quu, w.Vxx_Fu, w.Gt_Vxx_Fu, w.Qx, w.Qu});
  });
}

// Mastalli's feasibility-driven nonlinear rollout: xs_try,0 = x̃ − (1 − α) f_0, u_try,t = clamp(u_t + α k_t +
// K_t x̂_t), xs_try,t+1 = F(xs_try,t, u_try,t) − (1 − α) f_t+1, so each gap shrinks to (1 − α) f_t.
// Returns false on a non-finite value anywhere; gap_step_product is Σ f_tᵀ V_xx,t x̂_t.
bool BoxFddp::tryStep(double alpha, double& trial_cost, double& gap_step_product) {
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
    detail::matrixVectorProduct<true>(K_[t], state_step_, us_try_[t]);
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

void BoxFddp::acceptStep() {
  for (size_t t = 0; t < xs_.size(); ++t) xs_[t].swap(xs_try_[t]);
  for (size_t t = 0; t < us_.size(); ++t) us_[t].swap(us_try_[t]);
  for (int t = 0; t <= horizon_; ++t) problem_.swapData(t, trial_data_[static_cast<size_t>(t)]);
  computeGaps();
}

const BoxFddpResult& BoxFddp::solveFromIterate() {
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

SolverStatus BoxFddp::iterate(Clock::time_point start) {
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
double BoxFddp::lineSearch() {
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
