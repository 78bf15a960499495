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

}  // namespace detail

}  // namespace cfmpc
