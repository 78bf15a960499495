#pragma once
// The Cholesky factor L (A = L Lᵀ) in the lower triangle of A, computed as Eigen 3.4's LLT computes it for
// the sizes below its blocking threshold (llt_inplace<double, Lower>::unblocked): the same operations in
// the same order, so the factor is bit for bit Eigen's, without LLT::compute's copy of A and its L1 norm
// (which the box-QP never reads) and with loops the compiler sees through. The strict upper triangle is
// left as it was. tests/solver/test_llt_in_place.cpp holds the two to bitwise equality.

#include <Eigen/Core>
#include <cmath>

namespace cfmpc {

namespace detail {

// False when a pivot is not positive (as LLT's NumericalIssue) or not finite (LLT reports success on a
// NaN pivot); A is then partly overwritten.
inline bool lltInPlace(Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index rs = n - k - 1;  // rows below the pivot
    double x = A(k, k);
    if (k > 0) {
      // Eigen: x -= A10.squaredNorm(), a reduction in order over the row.
      double squared_norm = A(k, 0) * A(k, 0);
      for (Eigen::Index j = 1; j < k; ++j) squared_norm = squared_norm + A(k, j) * A(k, j);
      x -= squared_norm;
    }
    if (x <= 0.0) return false;  // a NaN goes on, as in Eigen, and fails the check at the end
    x = std::sqrt(x);
    A(k, k) = x;
    if (k > 0 && rs == 1) {
      // Eigen: A21 -= A20 A10ᵀ, which for one row falls back to a dot product (summed from its first term).
      double dot = A(k + 1, 0) * A(k, 0);
      for (Eigen::Index j = 1; j < k; ++j) dot = dot + A(k + 1, j) * A(k, j);
      A(k + 1, k) -= dot;
    } else if (k > 0 && rs > 1) {
      // The matrix-vector kernel: each row's sum from zero, in order over the columns, then subtracted.
      for (Eigen::Index i = k + 1; i < n; ++i) {
        double sum = 0.0;
        for (Eigen::Index j = 0; j < k; ++j) sum = sum + A(i, j) * A(k, j);
        A(i, k) -= sum;
      }
    }
    for (Eigen::Index i = k + 1; i < n; ++i) A(i, k) /= x;
  }
  return A.diagonal().allFinite();
}

// a_0 b_0 + … + a_k−1 b_k−1 bracketed as Eigen 3.4 reduces a dynamic-size (a.cwiseProduct(b)).sum(): two
// packets of two lanes accumulate alternate pairs, are added, take the pair left over, the lanes are added,
// and an odd last term comes last.
inline double sumOfProductsAsEigenReduces(const double* a, const double* b, int k) {
  if (k < 2) return a[0] * b[0];
  const int paired = k / 2 * 2, quadrupled = k / 4 * 4;
  double lane0 = a[0] * b[0], lane1 = a[1] * b[1];
  if (paired > 2) {
    double next0 = a[2] * b[2], next1 = a[3] * b[3];
    for (int i = 4; i < quadrupled; i += 4) {
      lane0 = lane0 + a[i] * b[i];
      lane1 = lane1 + a[i + 1] * b[i + 1];
      next0 = next0 + a[i + 2] * b[i + 2];
      next1 = next1 + a[i + 3] * b[i + 3];
    }
    lane0 = lane0 + next0;
    lane1 = lane1 + next1;
    if (paired > quadrupled) {
      lane0 = lane0 + a[quadrupled] * b[quadrupled];
      lane1 = lane1 + a[quadrupled + 1] * b[quadrupled + 1];
    }
  }
  double sum = lane0 + lane1;
  for (int i = paired; i < k; ++i) sum = sum + a[i] * b[i];
  return sum;
}

// b ← (L Lᵀ)⁻¹ b for the factor of lltInPlace (L in the lower triangle of the N x N L_buffer), as Eigen 3.4's
// two triangular solves on a vector (triangular_solve_vector, one panel for N ≤ 8) round it: forward by
// columns, an entry that is exactly zero skipped (no division, no update below it), b_r −= b_i L_ri below;
// backward by rows, b_i −= (L's column i below the diagonal)·b, reduced as Eigen reduces it, then divided
// unless exactly zero. Without LLT::solveInPlace's two out-of-line calls and their blocking logic.
template <int N>
inline void lltSolveInPlace(const Eigen::MatrixXd& L_buffer, double* b) {
  static_assert(N > 0 && N <= 8, "one panel of Eigen's triangular solve");
  const double* L = L_buffer.data();
  for (int i = 0; i < N; ++i) {
    if (b[i] != 0.0) {
      b[i] /= L[i + i * N];
      const double bi = b[i];
      for (int r = i + 1; r < N; ++r) b[r] -= bi * L[r + i * N];
    }
  }
  for (int i = N - 1; i >= 0; --i) {
    const int below = N - 1 - i;
    if (below > 0) b[i] -= sumOfProductsAsEigenReduces(L + (i + 1) + i * N, b + i + 1, below);
    if (b[i] != 0.0) b[i] /= L[i + i * N];
  }
}

}  // namespace detail

}  // namespace cfmpc
