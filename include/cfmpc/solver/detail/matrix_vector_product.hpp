#pragma once
// out (+)= A x at the arm's sizes, rounded bit for bit as Eigen 3.4 rounds out.noalias() (+)= A * x for a
// dynamic column-major A: its matrix-vector kernel (general_matrix_vector_product) sums each entry from
// zero in order over the columns, (0 + A(i,0) x(0)) + A(i,1) x(1) + …, and adds the sum (times α = 1) to
// out, which `=` has zeroed. At 7 × 7 and 7 × 14 the out-of-line kernel's setup and row-block dispatch
// cost more than the flops; with the sizes fixed the loops unroll. The solver's figures rest on the two
// rounding alike: tests/solver/test_matrix_vector_product.cpp holds them to bitwise equality.

#include <Eigen/Core>
#include <type_traits>

namespace cfmpc {

namespace detail {

// out = A x (Accumulate false) or out += A x, A column-major Rows x Cols with leading dimension Rows.
// out must not overlap A or x.
template <bool Accumulate, int Rows, int Cols>
inline void fixedMatrixVectorProduct(const double* __restrict a, const double* __restrict x, double* __restrict out) {
  double sum[Rows];
  for (int i = 0; i < Rows; ++i) sum[i] = 0.0;
  for (int j = 0; j < Cols; ++j) {
    const double xj = x[j];
    for (int i = 0; i < Rows; ++i) sum[i] = a[i + j * Rows] * xj + sum[i];
  }
  // 0 + s is s: a sum started at +0 is never −0, so `=` needs no addition.
  for (int i = 0; i < Rows; ++i) out[i] = Accumulate ? out[i] + sum[i] : sum[i];
}

template <class T>
constexpr bool denseColumnMajor = (Eigen::internal::traits<T>::Flags & Eigen::DirectAccessBit) != 0 && !T::IsRowMajor &&
                                  T::InnerStrideAtCompileTime == 1;

// out (+)= A x as out.noalias() (+)= A * x rounds; the fixed kernel for the arms' shapes (n = 7 and 6:
// n x n, n x 2n, 2n x 2n), Eigen's product otherwise.
template <bool Accumulate, class Matrix, class Vector, class Out>
inline void matrixVectorProduct(const Eigen::MatrixBase<Matrix>& A, const Eigen::MatrixBase<Vector>& x,
                                Eigen::MatrixBase<Out>& out) {
  if constexpr (denseColumnMajor<Matrix> && denseColumnMajor<Vector> && denseColumnMajor<Out>) {
    const Eigen::Index rows = A.rows(), cols = A.cols();
    if (A.derived().outerStride() == rows && x.size() == cols && out.size() == rows) {
      const double* a = A.derived().data();
      const double* v = x.derived().data();
      double* o = out.derived().data();
      if (rows == 7 && cols == 7) return fixedMatrixVectorProduct<Accumulate, 7, 7>(a, v, o);
      if (rows == 7 && cols == 14) return fixedMatrixVectorProduct<Accumulate, 7, 14>(a, v, o);
      if (rows == 14 && cols == 14) return fixedMatrixVectorProduct<Accumulate, 14, 14>(a, v, o);
      if (rows == 6 && cols == 6) return fixedMatrixVectorProduct<Accumulate, 6, 6>(a, v, o);
      if (rows == 6 && cols == 12) return fixedMatrixVectorProduct<Accumulate, 6, 12>(a, v, o);
      if (rows == 12 && cols == 12) return fixedMatrixVectorProduct<Accumulate, 12, 12>(a, v, o);
    }
  }
  if constexpr (Accumulate)
    out.derived().noalias() += A * x;
  else
    out.derived().noalias() = A * x;
}

template <bool Accumulate, class Matrix, class Vector, class Out>
inline void matrixVectorProduct(const Eigen::MatrixBase<Matrix>& A, const Eigen::MatrixBase<Vector>& x,
                                Eigen::MatrixBase<Out>&& out) {
  matrixVectorProduct<Accumulate>(A, x, out);
}

}  // namespace detail

}  // namespace cfmpc
