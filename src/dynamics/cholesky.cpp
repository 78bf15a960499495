// See cfmpc/dynamics/cholesky.hpp.

#include "cfmpc/dynamics/cholesky.hpp"

#include <cmath>

#include "cfmpc/dynamics/argument_size.hpp"

namespace cfmpc {

namespace {

// The loops below run the same operations in the same order for every N: each entry is its first
// value minus its products in increasing k (sums of products from zero for M⁻¹), so the factor, the
// solves and M⁻¹ are bit for bit those of the plain row-by-row loops (tests/dynamics/test_cholesky.cpp
// keeps those as the reference). With n = N fixed (the LWR's 7) they unroll, and the subtractions of one
// k are taken down a column at once (column-oriented, "axpy" order), which the compiler vectorizes: an
// entry still receives its products in increasing k, as it does in a row's dot product.

template <int N>
bool choleskyFactorOfSize(const Eigen::MatrixXd& M, Eigen::MatrixXd& L) {
  const Eigen::Index n = N == Eigen::Dynamic ? M.rows() : N;
  if constexpr (N == Eigen::Dynamic) {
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
  } else {
    const double* m = M.data();
    double* l = L.data();
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) {
      double d = m[j + j * N];
      for (int k = 0; k < j; ++k) d -= l[j + k * N] * l[j + k * N];
      if (!(d > 0.0) || !std::isfinite(d)) return false;
      const double ljj = std::sqrt(d);
      l[j + j * N] = ljj;
      double s[N];
      for (int i = j + 1; i < N; ++i) s[i] = m[i + j * N];
      for (int k = 0; k < j; ++k) {
        const double ljk = l[j + k * N];
        for (int i = j + 1; i < N; ++i) s[i] -= l[i + k * N] * ljk;
      }
      for (int i = j + 1; i < N; ++i) l[i + j * N] = s[i] / ljj;
    }
  }
  return true;
}

template <int N>
void forwardSolveOfSize(const Eigen::MatrixXd& L, Eigen::VectorXd& b) {
  const Eigen::Index n = N == Eigen::Dynamic ? L.rows() : N;
  if constexpr (N == Eigen::Dynamic) {
    for (Eigen::Index i = 0; i < n; ++i) {
      double s = b(i);
      for (Eigen::Index k = 0; k < i; ++k) s -= L(i, k) * b(k);
      b(i) = s / L(i, i);
    }
  } else {
    const double* l = L.data();
    double s[N];
    for (int i = 0; i < N; ++i) s[i] = b(i);
#pragma GCC unroll 8
    for (int k = 0; k < N; ++k) {
      const double bk = s[k] / l[k + k * N];
      b(k) = bk;
      for (int i = k + 1; i < N; ++i) s[i] -= l[i + k * N] * bk;
    }
  }
}

// b ← L⁻ᵀ b: row i of Lᵀ is column i of L, contiguous, so this stays a dot product in increasing k.
template <int N>
void backwardSolveOfSize(const Eigen::MatrixXd& L, Eigen::VectorXd& b) {
  const Eigen::Index n = N == Eigen::Dynamic ? L.rows() : N;
#pragma GCC unroll 8
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    double s = b(i);
    for (Eigen::Index k = i + 1; k < n; ++k) s -= L(k, i) * b(k);
    b(i) = s / L(i, i);
  }
}

template <int N>
void choleskyInverseOfSize(const Eigen::MatrixXd& L, Eigen::MatrixXd& Linv, Eigen::MatrixXd& Minv) {
  const Eigen::Index n = N == Eigen::Dynamic ? L.rows() : N;
  if constexpr (N == Eigen::Dynamic) {
    for (Eigen::Index j = 0; j < n; ++j) {
      Linv(j, j) = 1.0 / L(j, j);
      for (Eigen::Index i = j + 1; i < n; ++i) {
        double s = 0.0;
        for (Eigen::Index k = j; k < i; ++k) s -= L(i, k) * Linv(k, j);
        Linv(i, j) = s / L(i, i);
      }
    }
  } else {
    // Column j of L⁻¹ by forward substitution on e_j: entry i is (0 − L_ij x_j − … − L_i,i−1 x_i−1) / L_ii.
    const double* l = L.data();
    double* x = Linv.data();
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) {
      double s[N];
      const double xj = 1.0 / l[j + j * N];
      x[j + j * N] = xj;
      for (int i = j + 1; i < N; ++i) s[i] = 0.0 - l[i + j * N] * xj;
      for (int k = j + 1; k < N; ++k) {
        const double xk = s[k] / l[k + k * N];
        x[k + j * N] = xk;
        for (int i = k + 1; i < N; ++i) s[i] -= l[i + k * N] * xk;
      }
    }
  }
  if constexpr (N == Eigen::Dynamic) {
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = j; i < n; ++i) {
        double s = 0.0;
        for (Eigen::Index k = i; k < n; ++k) s += Linv(k, i) * Linv(k, j);
        Minv(i, j) = s;
        Minv(j, i) = s;
      }
  } else {
    // M⁻¹ = L⁻ᵀ L⁻¹: columns i and j of L⁻¹ are contiguous, so each entry stays a dot product in k.
    const double* x = Linv.data();
    double* m = Minv.data();
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j)
#pragma GCC unroll 8
      for (int i = j; i < N; ++i) {
        double s = 0.0;
#pragma GCC unroll 8
        for (int k = i; k < N; ++k) s += x[k + i * N] * x[k + j * N];
        m[i + j * N] = s;
        m[j + i * N] = s;
      }
  }
}

}  // namespace

bool choleskyFactor(const Eigen::MatrixXd& M, Eigen::MatrixXd& L) {
  const Eigen::Index n = M.rows();
  assertArgumentSizes("choleskyFactor", {{"M (columns)", M.cols(), n}, {"L (rows)", L.rows(), n}, {"L (columns)", L.cols(), n}});
  return n == 7 ? choleskyFactorOfSize<7>(M, L) : choleskyFactorOfSize<Eigen::Dynamic>(M, L);
}

void choleskyForwardSolveInPlace(const Eigen::MatrixXd& L, Eigen::VectorXd& b) {
  const Eigen::Index n = L.rows();
  assertArgumentSizes("choleskyForwardSolveInPlace", {{"L (columns)", L.cols(), n}, {"b", b.size(), n}});
  if (n == 7) forwardSolveOfSize<7>(L, b);
  else forwardSolveOfSize<Eigen::Dynamic>(L, b);
}

void choleskySolveInPlace(const Eigen::MatrixXd& L, Eigen::VectorXd& b) {
  choleskyForwardSolveInPlace(L, b);
  if (L.rows() == 7) backwardSolveOfSize<7>(L, b);
  else backwardSolveOfSize<Eigen::Dynamic>(L, b);
}

void choleskyInverse(const Eigen::MatrixXd& L, Eigen::MatrixXd& Linv, Eigen::MatrixXd& Minv) {
  const Eigen::Index n = L.rows();
  assertArgumentSizes("choleskyInverse", {{"L (columns)", L.cols(), n}, {"Linv (rows)", Linv.rows(), n},
                                          {"Linv (columns)", Linv.cols(), n}, {"Minv (rows)", Minv.rows(), n},
                                          {"Minv (columns)", Minv.cols(), n}});
  if (n == 7) choleskyInverseOfSize<7>(L, Linv, Minv);
  else choleskyInverseOfSize<Eigen::Dynamic>(L, Linv, Minv);
}

}  // namespace cfmpc
