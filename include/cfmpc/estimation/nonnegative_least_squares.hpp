#pragma once
// Non-negative least squares, min ½‖A x − b‖² subject to x ≥ 0, for the contact localizer's
// small fits (a few columns: the edges of one or two friction pyramids). Lawson and Hanson's
// active-set method (Solving Least Squares Problems, 1974, ch. 23) on the normal equations
// G = AᵀA, c = Aᵀb, which the caller forms: the localizer builds G from blocks it reuses.
//
// Sized once for at most `max_columns` columns; solve() does not allocate. A column set that is
// linearly dependent (a contact on link 1 maps every force into one joint torque) makes G singular:
// each passive-set solve is regularised by 1e-12 of G's largest diagonal, which moves x by a
// relative 1e-12 and keeps the method's finite termination.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace cfmpc {

class NonnegativeLeastSquares {
 public:
  explicit NonnegativeLeastSquares(int max_columns)
      : max_(max_columns),
        x_(Eigen::VectorXd::Zero(max_columns)),
        z_(Eigen::VectorXd::Zero(max_columns)),
        w_(Eigen::VectorXd::Zero(max_columns)),
        passive_(Eigen::VectorXi::Zero(max_columns)),
        index_(Eigen::VectorXi::Zero(max_columns)),
        reduced_matrix_(Eigen::MatrixXd::Zero(max_columns, max_columns)),
        reduced_vector_(Eigen::VectorXd::Zero(max_columns)),
        reduced_solution_(Eigen::VectorXd::Zero(max_columns)) {}

  // Solves for the first m columns: gram = AᵀA (at least m x m, symmetric), correlation = Aᵀb.
  // Returns x (valid until the next solve). No allocation.
  const Eigen::VectorXd& solve(const Eigen::Ref<const Eigen::MatrixXd>& gram,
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

  const Eigen::VectorXd& solution() const { return x_; }  // the first m entries
  int iterations() const { return iterations_; }
  int maxColumns() const { return max_; }

 private:
  // z = argmin over the passive columns (the others 0).
  void solvePassive(const Eigen::Ref<const Eigen::MatrixXd>& gram, const Eigen::Ref<const Eigen::VectorXd>& correlation,
                    double ridge) {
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

  int max_ = 0, m_ = 0, iterations_ = 0;
  Eigen::VectorXd x_, z_, w_;           // max_columns
  Eigen::VectorXi passive_, index_;     // max_columns
  Eigen::MatrixXd reduced_matrix_;      // max_columns x max_columns, G on the passive set, then its factor
  Eigen::VectorXd reduced_vector_, reduced_solution_;  // max_columns
};

}  // namespace cfmpc
