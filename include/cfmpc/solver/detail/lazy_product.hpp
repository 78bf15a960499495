#pragma once
// dst (+)= lhs.lazyProduct(rhs) at sizes fixed at compile time, rounded bit for bit as Eigen 3.4 rounds it,
// with fewer instructions. Eigen evaluates such a product one two-row packet of dst at a time and loads
// and broadcasts every rhs coefficient again for each packet; here each column of rhs is loaded once and
// the compiler vectorizes down the column (a third fewer instructions on the backward pass's 14 x 7 x 14
// products). The rounding is Eigen's so that the solver's figures do not move: each entry of a row pair is
// the product sum in order, lhs(i,0) rhs(0,j) + lhs(i,1) rhs(1,j) + …; the last row of an odd number of
// rows, which Eigen evaluates as a scalar reduction, is summed by halves as its unrolled reduction is.
// tests/solver/test_lazy_product.cpp holds the two to bitwise equality.

#include <Eigen/Core>
#include <type_traits>

namespace cfmpc {

namespace detail {

// term(Start) + … + term(Start + Length − 1) bracketed as Eigen's unrolled scalar reduction: the first
// Length/2 terms, plus the rest, recursively.
template <int Start, int Length, class Term>
inline double sumByHalves(const Term& term) {
  if constexpr (Length == 1)
    return term(Start);
  else
    return sumByHalves<Start, Length / 2>(term) + sumByHalves<Start + Length / 2, Length - Length / 2>(term);
}

// out = init + a b (Accumulate) or out = a b; a is M x K column-major with leading dimension M, b(k, j) is
// b[k * b_row_stride + j * b_col_stride], init and out are M x N column-major with leading dimension M and
// may be the same matrix (a and b must not overlap out).
template <bool Accumulate, int M, int K, int N>
inline void fixedLazyProduct(const double* __restrict a, const double* __restrict b, Eigen::Index b_row_stride,
                             Eigen::Index b_col_stride, const double* init, double* out) {
  constexpr int paired_rows = M - M % 2;
  for (int j = 0; j < N; ++j) {
    double bj[K];
    for (int k = 0; k < K; ++k) bj[k] = b[k * b_row_stride + j * b_col_stride];
    const double* init_j = init + j * M;
    double* out_j = out + j * M;
    for (int i = 0; i < paired_rows; ++i) {
      double sum = a[i] * bj[0];
      for (int k = 1; k < K; ++k) sum = a[i + k * M] * bj[k] + sum;
      out_j[i] = Accumulate ? init_j[i] + sum : sum;
    }
    if constexpr (M % 2 == 1) {
      const double sum = sumByHalves<0, K>([&](int k) { return a[M - 1 + k * M] * bj[k]; });
      out_j[M - 1] = Accumulate ? init_j[M - 1] + sum : sum;
    }
  }
}

template <class T>
constexpr bool fixedSize = T::RowsAtCompileTime != Eigen::Dynamic && T::ColsAtCompileTime != Eigen::Dynamic;

// out = init + lhs rhs (Accumulate) or out = lhs rhs, as out.noalias() = init + lhs.lazyProduct(rhs) would
// round. lhs and out are column-major without padding (Maps of whole matrices); init may be out itself.
template <bool Accumulate, class Out, class Init, class Lhs, class Rhs>
inline void lazyProduct(Out&& out, const Init& init, const Lhs& lhs, const Rhs& rhs) {
  using O = std::decay_t<Out>;
  if constexpr (fixedSize<O> && fixedSize<Lhs> && fixedSize<Rhs>) {
    constexpr int M = O::RowsAtCompileTime, K = Lhs::ColsAtCompileTime, N = O::ColsAtCompileTime;
    static_assert(Lhs::RowsAtCompileTime == M && Rhs::RowsAtCompileTime == K && Rhs::ColsAtCompileTime == N);
    static_assert(!Lhs::IsRowMajor && !O::IsRowMajor && !Init::IsRowMajor);
    static_assert((Lhs::OuterStrideAtCompileTime == M || K == 1) && Lhs::InnerStrideAtCompileTime == 1);
    static_assert((O::OuterStrideAtCompileTime == M || N == 1) && O::InnerStrideAtCompileTime == 1);
    static_assert((Init::OuterStrideAtCompileTime == M || N == 1) && Init::InnerStrideAtCompileTime == 1);
    fixedLazyProduct<Accumulate, M, K, N>(lhs.data(), rhs.data(), rhs.rowStride(), rhs.colStride(), init.data(),
                                          out.data());
  } else if constexpr (Accumulate) {
    if (out.data() != init.data()) out = init;
    out.noalias() += lhs.lazyProduct(rhs);
  } else {
    out.noalias() = lhs.lazyProduct(rhs);
  }
}

}  // namespace detail

}  // namespace cfmpc
