#pragma once
// Cholesky factorization M = L Lᵀ of the joint-space inertia, its solves and M⁻¹ = L⁻ᵀ L⁻¹, as plain
// loops: at n ≈ 7 they take a fraction of what Eigen's blocked dynamic-size kernels spend on
// dispatch and packing, and they never allocate.

#include <Eigen/Core>
#include <cmath>

namespace cfmpc {
namespace detail {

// Lower triangle of L into L (the strict upper triangle is left untouched). False if M is not
// numerically positive definite, or not finite.
inline bool choleskyFactor(const Eigen::MatrixXd& M, Eigen::MatrixXd& L) {
  const Eigen::Index n = M.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = M(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double ljj = std::sqrt(d);
    L(j, j) = ljj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double s = M(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / ljj;
    }
  }
  return true;
}

// b ← L⁻¹ b (forward substitution); bᵀ M⁻¹ b is then ‖b‖².
inline void choleskyForwardSolveInPlace(const Eigen::MatrixXd& L, Eigen::VectorXd& b) {
  const Eigen::Index n = L.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    double s = b(i);
    for (Eigen::Index k = 0; k < i; ++k) s -= L(i, k) * b(k);
    b(i) = s / L(i, i);
  }
}

// b ← M⁻¹ b.
inline void choleskySolveInPlace(const Eigen::MatrixXd& L, Eigen::VectorXd& b) {
  const Eigen::Index n = L.rows();
  choleskyForwardSolveInPlace(L, b);
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    double s = b(i);
    for (Eigen::Index k = i + 1; k < n; ++k) s -= L(k, i) * b(k);
    b(i) = s / L(i, i);
  }
}

// Minv ← M⁻¹ = L⁻ᵀ L⁻¹ (full, symmetric); Linv is scratch for the lower triangle of L⁻¹.
inline void choleskyInverse(const Eigen::MatrixXd& L, Eigen::MatrixXd& Linv, Eigen::MatrixXd& Minv) {
  const Eigen::Index n = L.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    Linv(j, j) = 1.0 / L(j, j);
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double s = 0.0;
      for (Eigen::Index k = j; k < i; ++k) s -= L(i, k) * Linv(k, j);
      Linv(i, j) = s / L(i, i);
    }
  }
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j; i < n; ++i) {
      double s = 0.0;
      for (Eigen::Index k = i; k < n; ++k) s += Linv(k, i) * Linv(k, j);
      Minv(i, j) = s;
      Minv(j, i) = s;
    }
}

// out ← −A B for square n × n matrices, columns outermost so the innermost loop runs down contiguous
// columns (which the compiler vectorizes; Eigen's dynamic lazy product does not).
inline void multiplyNegated(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& out) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double* o = out.col(j).data();
    for (Eigen::Index i = 0; i < n; ++i) o[i] = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      const double b = B(k, j);
      const double* a = A.col(k).data();
      for (Eigen::Index i = 0; i < n; ++i) o[i] -= a[i] * b;
    }
  }
}

}  // namespace detail
}  // namespace cfmpc
