#pragma once
// Box-constrained QP by projected Newton (Bertsekas 1982; Tassa et al. 2014, "Control-limited
// differential dynamic programming"; the control step of Mastalli et al. 2022):
//   minimize ½ xᵀHx + gᵀx   subject to   lower ≤ x ≤ upper,   H symmetric.
// Each iteration splits the variables into a clamped set — at a bound with the gradient pushing
// outward — and a free set, takes the Newton step on the free set with the clamped ones held, and
// backtracks along the projected arc with an Armijo test. The factor of H_ff at the solution is
// kept: Box-FDDP needs H_ff⁻¹ again for the feedback gains (zero on clamped rows).
//
// The free block is factorized as a full n x n "masked" matrix — H_ff where both indices are free,
// the identity elsewhere — so the Cholesky storage never changes size (no allocation) and a solve
// with it returns exactly zero on the clamped rows.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "cfmpc/solver/detail/llt_in_place.hpp"
#include "cfmpc/solver/detail/matrix_vector_product.hpp"

namespace cfmpc {

struct BoxQpSettings {
  int max_iterations = 100;
  // Armijo test along the projected arc: accept the step s when
  // f(x) − f(P(x + s d)) ≥ armijo · s · (−∇fᵀd) (Tassa 2014 uses 0.1).
  double armijo = 0.1;
  double step_reduction = 0.6;        // backtracking factor on s
  double min_step = 1e-22;            // give up the line search below this s
  // Converged when ‖∇f_free‖∞ ≤ gradient_tolerance · (‖g‖∞ + ‖H‖_max (‖x‖₁ + ‖Δx‖₁)), Δx the last
  // step: the size of the rounding error of ∇f = g + Hx, x = x_prev + Δx, so the test is scale-free.
  double gradient_tolerance = 1e-13;
  // Also stop when one accepted step improves f by less than this fraction of |f|.
  double relative_improvement_tolerance = 1e-15;
};

enum class BoxQpStatus {
  Converged,            // free gradient, or the decrease still available, at rounding level (or all clamped)
  SmallImprovement,     // the last step improved f by less than the relative tolerance
  MaxIterations,
  LineSearchFailed,     // no step passed the Armijo test down to min_step
  NotPositiveDefinite,  // H_ff has no Cholesky factor (or H, g carry a NaN)
};

class BoxQp {
 public:
  explicit BoxQp(int n, BoxQpSettings settings = {});

  int size() const { return n_; }
  BoxQpSettings& settings() { return settings_; }
  const BoxQpSettings& settings() const { return settings_; }

  // Solves from the warm start in x (projected onto the box first) and writes the solution there.
  // lower/upper may hold ±∞. On NotPositiveDefinite x is unspecified and factor() is invalid.
  template <class Hessian, class Gradient, class Lower, class Upper, class Solution>
  BoxQpStatus solve(const Eigen::MatrixBase<Hessian>& H, const Eigen::MatrixBase<Gradient>& g,
                    const Eigen::MatrixBase<Lower>& lower, const Eigen::MatrixBase<Upper>& upper,
                    Eigen::MatrixBase<Solution>& x);
  template <class Hessian, class Gradient, class Lower, class Upper, class Solution>
  BoxQpStatus solve(const Eigen::MatrixBase<Hessian>& H, const Eigen::MatrixBase<Gradient>& g,
                    const Eigen::MatrixBase<Lower>& lower, const Eigen::MatrixBase<Upper>& upper,
                    Eigen::MatrixBase<Solution>&& x) {
    return solve(H, g, lower, upper, x);
  }

  // No bounds: x = −H⁻¹g by one Cholesky; every variable free.
  template <class Hessian, class Gradient, class Solution>
  BoxQpStatus solveUnconstrained(const Eigen::MatrixBase<Hessian>& H, const Eigen::MatrixBase<Gradient>& g,
                                 Eigen::MatrixBase<Solution>& x);
  template <class Hessian, class Gradient, class Solution>
  BoxQpStatus solveUnconstrained(const Eigen::MatrixBase<Hessian>& H, const Eigen::MatrixBase<Gradient>& g,
                                 Eigen::MatrixBase<Solution>&& x) {
    return solveUnconstrained(H, g, x);
  }

  // After a successful solve: rhs ← H̃⁻¹ rhs with the clamped rows of rhs zeroed first, i.e. H_ff⁻¹
  // on the free rows and 0 on the clamped ones. Used for K = −H_ff⁻¹ Q_ux,f.
  template <class Rhs>
  void solveFreeInPlace(Eigen::MatrixBase<Rhs>& rhs) const;
  template <class Rhs>
  void solveFreeInPlace(Eigen::MatrixBase<Rhs>&& rhs) const {
    solveFreeInPlace(rhs);
  }
  // The same from the right: lhs ← lhs H̃⁻¹ with the clamped columns zeroed first. For the gains
  // Kᵀ = −Q_xu H̃⁻¹ this works on contiguous columns of length nx, which at an arm's sizes (nu = 7,
  // nx = 14) beats the blocked triangular solve of the left-hand form (the speed pass in
  // benchmarks/README.md).
  template <class Lhs>
  void solveFreeOnTheRight(Eigen::MatrixBase<Lhs>& lhs) const;
  template <class Lhs>
  void solveFreeOnTheRight(Eigen::MatrixBase<Lhs>&& lhs) const {
    solveFreeOnTheRight(lhs);
  }

  bool isFree(int i) const { return free_(i); }
  int freeCount() const { return static_cast<int>(free_.count()); }
  int iterations() const { return iterations_; }
  const Eigen::MatrixXd& factor() const { return factor_; }  // lower triangle: L of H̃ = L Lᵀ

 private:
  template <class Hessian>
  bool factorizeFree(const Eigen::MatrixBase<Hessian>& H);
  // rhs ← H̃⁻¹ rhs by the two triangular solves of Eigen's LLT::solveInPlace (for a vector at the arms'
  // sizes, detail::lltSolveInPlace: the same rounding without Eigen's dispatch).
  template <class Rhs>
  void solveWithFactor(Eigen::MatrixBase<Rhs>& rhs) const {
    if constexpr (Rhs::ColsAtCompileTime == 1 && detail::denseColumnMajor<Rhs>) {
      if (rhs.size() == 7 && rhs.derived().innerStride() == 1) return detail::lltSolveInPlace<7>(factor_, rhs.derived().data());
      if (rhs.size() == 6 && rhs.derived().innerStride() == 1) return detail::lltSolveInPlace<6>(factor_, rhs.derived().data());
    }
    factor_.triangularView<Eigen::Lower>().solveInPlace(rhs);
    factor_.adjoint().triangularView<Eigen::Upper>().solveInPlace(rhs);
  }

  int n_;
  BoxQpSettings settings_;
  Eigen::Matrix<bool, Eigen::Dynamic, 1> free_;           // n, free set at the current iterate
  Eigen::Matrix<bool, Eigen::Dynamic, 1> factored_free_;  // n, free set that factor_ belongs to
  // n x n, H̃ (H_ff on free x free, I elsewhere) factorized in place: L in the lower triangle.
  Eigen::MatrixXd factor_;
  Eigen::VectorXd gradient_;                              // n, ∇f = g + Hx
  Eigen::VectorXd direction_;                             // n, Newton step on the free set
  Eigen::VectorXd trial_;                                 // n, P(x + s d)
  Eigen::VectorXd hessian_times_trial_;                   // n, H P(x + s d)
  int iterations_ = 0;
};

inline BoxQp::BoxQp(int n, BoxQpSettings settings)
    : n_(n),
      settings_(settings),
      free_(Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(n, true)),
      factored_free_(Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(n, true)),
      factor_(Eigen::MatrixXd::Identity(n, n)),
      gradient_(Eigen::VectorXd::Zero(n)),
      direction_(Eigen::VectorXd::Zero(n)),
      trial_(Eigen::VectorXd::Zero(n)),
      hessian_times_trial_(Eigen::VectorXd::Zero(n)) {}

template <class Hessian>
bool BoxQp::factorizeFree(const Eigen::MatrixBase<Hessian>& H) {
  if (free_.all()) {
    factor_ = H;
  } else {
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < n_; ++i) factor_(i, j) = (free_(i) && free_(j)) ? H(i, j) : (i == j ? 1.0 : 0.0);
  }
  factored_free_ = free_;
  return detail::lltInPlace(factor_);
}

template <class Hessian, class Gradient, class Solution>
BoxQpStatus BoxQp::solveUnconstrained(const Eigen::MatrixBase<Hessian>& H, const Eigen::MatrixBase<Gradient>& g,
                                      Eigen::MatrixBase<Solution>& x) {
  iterations_ = 1;
  free_.setConstant(true);
  if (!factorizeFree(H)) return BoxQpStatus::NotPositiveDefinite;
  x = -g;
  solveWithFactor(x);
  return BoxQpStatus::Converged;
}

template <class Hessian, class Gradient, class Lower, class Upper, class Solution>
BoxQpStatus BoxQp::solve(const Eigen::MatrixBase<Hessian>& H, const Eigen::MatrixBase<Gradient>& g,
                         const Eigen::MatrixBase<Lower>& lower, const Eigen::MatrixBase<Upper>& upper,
                         Eigen::MatrixBase<Solution>& x) {
  iterations_ = 0;
  if (n_ == 0) return BoxQpStatus::Converged;
  if (!std::isfinite(x.sum())) x.setZero();  // a warm start left over from a failed solve
  x = x.cwiseMax(lower).cwiseMin(upper);
  detail::matrixVectorProduct<false>(H, x, hessian_times_trial_);
  double value = x.dot(0.5 * hessian_times_trial_ + g);
  const double hessian_scale = H.cwiseAbs().maxCoeff();
  const double gradient_scale = g.cwiseAbs().maxCoeff();
  double last_step_norm = 0.0;
  bool factor_valid = false;
  bool stop_after_update = false;
  BoxQpStatus status = BoxQpStatus::MaxIterations;

  for (iterations_ = 0; iterations_ <= settings_.max_iterations; ++iterations_) {
    gradient_ = g;
    detail::matrixVectorProduct<true>(H, x, gradient_);
    for (int i = 0; i < n_; ++i)
      free_(i) = !((x(i) <= lower(i) && gradient_(i) > 0.0) || (x(i) >= upper(i) && gradient_(i) < 0.0));
    if (!factor_valid || free_ != factored_free_) {
      if (!factorizeFree(H)) return BoxQpStatus::NotPositiveDefinite;
      factor_valid = true;
    }
    if (stop_after_update) break;  // the free set and its factor now belong to the returned x
    if (!free_.any()) {
      status = BoxQpStatus::Converged;
      break;
    }
    double free_gradient_norm = 0.0;
    for (int i = 0; i < n_; ++i)
      if (free_(i)) free_gradient_norm = std::max(free_gradient_norm, std::abs(gradient_(i)));
    if (!std::isfinite(free_gradient_norm)) return BoxQpStatus::NotPositiveDefinite;
    const double rounding_level = gradient_scale + hessian_scale * (x.template lpNorm<1>() + last_step_norm) + 1e-300;
    if (free_gradient_norm <= settings_.gradient_tolerance * rounding_level) {
      status = BoxQpStatus::Converged;
      break;
    }
    if (iterations_ == settings_.max_iterations) break;

    // Newton step on the free set, clamped variables held: d_f = −H_ff⁻¹ ∇f_f, d_c = 0.
    for (int i = 0; i < n_; ++i) direction_(i) = free_(i) ? -gradient_(i) : 0.0;
    solveWithFactor(direction_);
    const double directional_derivative = gradient_.dot(direction_);  // < 0 for H_ff ≻ 0
    if (!(directional_derivative < 0.0)) {
      status = BoxQpStatus::Converged;  // d is at rounding level: nothing left to gain
      break;
    }

    double step = 1.0;
    double trial_value = value;
    bool accepted = false;
    while (step >= settings_.min_step) {
      trial_ = (x + step * direction_).cwiseMax(lower).cwiseMin(upper);
      detail::matrixVectorProduct<false>(H, trial_, hessian_times_trial_);
      trial_value = trial_.dot(0.5 * hessian_times_trial_ + g);
      if (value - trial_value >= -settings_.armijo * step * directional_derivative) {
        accepted = true;
        break;
      }
      step *= settings_.step_reduction;
    }
    if (!accepted) {
      // A decrease below the rounding of f itself cannot pass any test: converged, not failed.
      const double value_rounding = 1e3 * std::numeric_limits<double>::epsilon() *
                                    (x.cwiseAbs().dot((gradient_ - g).cwiseAbs() + g.cwiseAbs()) + 1e-300);
      if (-0.5 * directional_derivative <= value_rounding) {
        status = BoxQpStatus::Converged;
        break;
      }
      return BoxQpStatus::LineSearchFailed;
    }
    const double improvement = value - trial_value;
    last_step_norm = (trial_ - x).template lpNorm<1>();
    x = trial_;
    value = trial_value;
    if (improvement <= settings_.relative_improvement_tolerance * std::abs(value)) {
      status = BoxQpStatus::SmallImprovement;
      stop_after_update = true;
    }
  }
  return status;
}

template <class Rhs>
void BoxQp::solveFreeInPlace(Eigen::MatrixBase<Rhs>& rhs) const {
  for (int i = 0; i < n_; ++i)
    if (!factored_free_(i)) rhs.row(i).setZero();
  solveWithFactor(rhs);
}

namespace detail {
// lhs ← lhs (L Lᵀ)⁻¹ by columns: Y Lᵀ = X forward, Y_i = (X_i − Σ_{k<i} L_ik Y_k) / L_ii, then Z L = Y
// backward, Z_i = (Y_i − Σ_{k>i} L_ki Z_k) / L_ii. Rows is the column length, fixed at compile time for
// the arms we ship, so that the column operations unroll.
template <int Rows, class Lhs>
void solveOnTheRightByColumns(const Eigen::MatrixXd& L, Lhs& lhs) {
  const Eigen::Index n = L.rows();
  Eigen::Map<Eigen::Matrix<double, Rows, Eigen::Dynamic>, 0, Eigen::OuterStride<>> x(
      lhs.derived().data(), lhs.rows(), lhs.cols(), Eigen::OuterStride<>(lhs.derived().outerStride()));
  if constexpr (Rows == Eigen::Dynamic) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index k = 0; k < i; ++k) x.col(i) -= L(i, k) * x.col(k);
      x.col(i) *= 1.0 / L(i, i);
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {
      for (Eigen::Index k = i + 1; k < n; ++k) x.col(i) -= L(k, i) * x.col(k);
      x.col(i) *= 1.0 / L(i, i);
    }
  } else {
    // The same operations, with the column being solved for held in registers across the sum.
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Matrix<double, Rows, 1> column = x.col(i);
      for (Eigen::Index k = 0; k < i; ++k) column -= L(i, k) * x.col(k);
      x.col(i) = column * (1.0 / L(i, i));
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {
      Eigen::Matrix<double, Rows, 1> column = x.col(i);
      for (Eigen::Index k = i + 1; k < n; ++k) column -= L(k, i) * x.col(k);
      x.col(i) = column * (1.0 / L(i, i));
    }
  }
}
}  // namespace detail

template <class Lhs>
void BoxQp::solveFreeOnTheRight(Eigen::MatrixBase<Lhs>& lhs) const {
  const Eigen::MatrixXd& L = factor_;  // lower triangle holds L, H̃ = L Lᵀ
  for (int i = 0; i < n_; ++i)
    if (!factored_free_(i)) lhs.col(i).setZero();
  if constexpr (Lhs::IsRowMajor) {
    for (int i = 0; i < n_; ++i) {
      for (int k = 0; k < i; ++k) lhs.col(i) -= L(i, k) * lhs.col(k);
      lhs.col(i) *= 1.0 / L(i, i);
    }
    for (int i = n_ - 1; i >= 0; --i) {
      for (int k = i + 1; k < n_; ++k) lhs.col(i) -= L(k, i) * lhs.col(k);
      lhs.col(i) *= 1.0 / L(i, i);
    }
  } else if (lhs.rows() == 14) {
    detail::solveOnTheRightByColumns<14>(L, lhs);
  } else if (lhs.rows() == 12) {
    detail::solveOnTheRightByColumns<12>(L, lhs);
  } else {
    detail::solveOnTheRightByColumns<Eigen::Dynamic>(L, lhs);
  }
}

}  // namespace cfmpc
