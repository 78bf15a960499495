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
                               const Eigen::Ref<const Eigen::VectorXd>& correlation, int m);

  const Eigen::VectorXd& solution() const { return x_; }  // the first m entries
  int iterations() const { return iterations_; }
  int maxColumns() const { return max_; }

 private:
  // z = argmin over the passive columns (the others 0).
  void solvePassive(const Eigen::Ref<const Eigen::MatrixXd>& gram, const Eigen::Ref<const Eigen::VectorXd>& correlation,
                    double ridge);

  int max_ = 0, m_ = 0, iterations_ = 0;
  Eigen::VectorXd x_, z_, w_;           // max_columns
  Eigen::VectorXi passive_, index_;     // max_columns
  Eigen::MatrixXd reduced_matrix_;      // max_columns x max_columns, G on the passive set, then its factor
  Eigen::VectorXd reduced_vector_, reduced_solution_;  // max_columns
};

}  // namespace cfmpc
