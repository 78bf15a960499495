// See cfmpc/estimation/nonnegative_least_squares.hpp.

#include "cfmpc/estimation/nonnegative_least_squares.hpp"

#include <algorithm>
#include <cmath>

namespace cfmpc {

const Eigen::VectorXd& NonnegativeLeastSquares::solve(const Eigen::Ref<const Eigen::MatrixXd>& gram,
                                                      const Eigen::Ref<const Eigen::VectorXd>& correlation, int m) {
  m_ = m;
  x_.head(m).setZero();
  passive_.head(m).setZero();
  double largest = 0.0;
  for (int j = 0; j < m; ++j) largest = std::max(largest, gram(j, j));
  const double ridge = 1e-12 * largest, tolerance = 1e-14 * std::max(1.0, correlation.head(m).cwiseAbs().maxCoeff());
  iterations_ = 0;
  for (int outer = 0; outer < 3 * m + 3; ++outer) {
    w_.head(m).noalias() = correlation.head(m) - gram.topLeftCorner(m, m) * x_.head(m);
    int entering = -1;
    for (int j = 0; j < m; ++j)
      if (!passive_(j) && w_(j) > tolerance && (entering < 0 || w_(j) > w_(entering))) entering = j;
    if (entering < 0) break;
    passive_(entering) = 1;
    for (int inner = 0; inner < 3 * m + 3; ++inner) {
      ++iterations_;
      solvePassive(gram, correlation, ridge);
      double step = 1.0;
      bool feasible = true;
      for (int j = 0; j < m; ++j)
        if (passive_(j) && z_(j) <= 0.0) {
          feasible = false;
          step = std::min(step, x_(j) / (x_(j) - z_(j)));
        }
      if (feasible) {
        x_.head(m) = z_.head(m);
        break;
      }
      x_.head(m) += step * (z_.head(m) - x_.head(m));
      for (int j = 0; j < m; ++j)
        if (passive_(j) && x_(j) <= tolerance * 1e-2) {
          passive_(j) = 0;
          x_(j) = 0.0;
        }
    }
  }
  return x_;
}

void NonnegativeLeastSquares::solvePassive(const Eigen::Ref<const Eigen::MatrixXd>& gram,
                                           const Eigen::Ref<const Eigen::VectorXd>& correlation, double ridge) {
  int p = 0;
  for (int j = 0; j < m_; ++j)
    if (passive_(j)) index_(p++) = j;
  for (int a = 0; a < p; ++a) {
    reduced_vector_(a) = correlation(index_(a));
    for (int b = 0; b < p; ++b) reduced_matrix_(a, b) = gram(index_(a), index_(b));
    reduced_matrix_(a, a) += ridge;
  }
  // Cholesky of the top-left p x p block in place (Eigen's LLT would need a matrix of size p).
  for (int j = 0; j < p; ++j) {
    double d = reduced_matrix_(j, j);
    for (int k = 0; k < j; ++k) d -= reduced_matrix_(j, k) * reduced_matrix_(j, k);
    d = std::sqrt(std::max(d, 1e-300));
    reduced_matrix_(j, j) = d;
    for (int i = j + 1; i < p; ++i) {
      double s = reduced_matrix_(i, j);
      for (int k = 0; k < j; ++k) s -= reduced_matrix_(i, k) * reduced_matrix_(j, k);
      reduced_matrix_(i, j) = s / d;
    }
  }
  for (int i = 0; i < p; ++i) {  // L y = c
    double s = reduced_vector_(i);
    for (int k = 0; k < i; ++k) s -= reduced_matrix_(i, k) * reduced_solution_(k);
    reduced_solution_(i) = s / reduced_matrix_(i, i);
  }
  for (int i = p - 1; i >= 0; --i) {  // Lᵀ z = y
    double s = reduced_solution_(i);
    for (int k = i + 1; k < p; ++k) s -= reduced_matrix_(k, i) * reduced_solution_(k);
    reduced_solution_(i) = s / reduced_matrix_(i, i);
  }
  z_.head(m_).setZero();
  for (int a = 0; a < p; ++a) z_(index_(a)) = reduced_solution_(a);
}

}  // namespace cfmpc
