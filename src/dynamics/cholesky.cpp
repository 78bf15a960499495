// See cfmpc/dynamics/cholesky.hpp.

#include "cfmpc/dynamics/cholesky.hpp"

#include <cmath>

#include "cfmpc/dynamics/argument_size.hpp"

namespace cfmpc {

bool choleskyFactor(const Eigen::MatrixXd& M, Eigen::MatrixXd& L) {
  const Eigen::Index n = M.rows();
  assertArgumentSizes("choleskyFactor", {{"M (columns)", M.cols(), n}, {"L (rows)", L.rows(), n}, {"L (columns)", L.cols(), n}});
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

void choleskyForwardSolveInPlace(const Eigen::MatrixXd& L, Eigen::VectorXd& b) {
  const Eigen::Index n = L.rows();
  assertArgumentSizes("choleskyForwardSolveInPlace", {{"L (columns)", L.cols(), n}, {"b", b.size(), n}});
  for (Eigen::Index i = 0; i < n; ++i) {
    double s = b(i);
    for (Eigen::Index k = 0; k < i; ++k) s -= L(i, k) * b(k);
    b(i) = s / L(i, i);
  }
}

void choleskySolveInPlace(const Eigen::MatrixXd& L, Eigen::VectorXd& b) {
  const Eigen::Index n = L.rows();
  choleskyForwardSolveInPlace(L, b);
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    double s = b(i);
    for (Eigen::Index k = i + 1; k < n; ++k) s -= L(k, i) * b(k);
    b(i) = s / L(i, i);
  }
}

namespace {

// With N fixed the loops unroll; the arithmetic is the same for every N.
template <int N>
void choleskyInverseOfSize(const Eigen::MatrixXd& L, Eigen::MatrixXd& Linv, Eigen::MatrixXd& Minv) {
  const Eigen::Index n = N == Eigen::Dynamic ? L.rows() : N;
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

}  // namespace

void choleskyInverse(const Eigen::MatrixXd& L, Eigen::MatrixXd& Linv, Eigen::MatrixXd& Minv) {
  const Eigen::Index n = L.rows();
  assertArgumentSizes("choleskyInverse", {{"L (columns)", L.cols(), n}, {"Linv (rows)", Linv.rows(), n},
                                          {"Linv (columns)", Linv.cols(), n}, {"Minv (rows)", Minv.rows(), n},
                                          {"Minv (columns)", Minv.cols(), n}});
  if (n == 7) choleskyInverseOfSize<7>(L, Linv, Minv);
  else choleskyInverseOfSize<Eigen::Dynamic>(L, Linv, Minv);
}

}  // namespace cfmpc
