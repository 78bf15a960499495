// See cfmpc/core/lqr_action.hpp.

#include "cfmpc/core/lqr_action.hpp"

#include <stdexcept>
#include <string>

namespace cfmpc {

namespace {

void requireShape(const char* name, Eigen::Index rows, Eigen::Index cols, Eigen::Index expected_rows,
                  Eigen::Index expected_cols) {
  if (rows != expected_rows || cols != expected_cols)
    throw std::invalid_argument(std::string("LqrAction: ") + name + " is " + std::to_string(rows) + " x " +
                                std::to_string(cols) + ", expected " + std::to_string(expected_rows) + " x " +
                                std::to_string(expected_cols));
}

}  // namespace

LqrAction::LqrAction(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::VectorXd& c,
                     const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R, const Eigen::MatrixXd& N,
                     const Eigen::VectorXd& q, const Eigen::VectorXd& r)
    : ActionModel(static_cast<int>(A.rows()), static_cast<int>(B.cols())),
      A_(A), B_(B), c_(c), Q_(0.5 * (Q + Q.transpose())), R_(0.5 * (R + R.transpose())), N_(N), q_(q), r_(r) {
  const Eigen::Index n = A.rows(), m = B.cols();
  requireShape("A", A.rows(), A.cols(), n, n);
  requireShape("B", B.rows(), B.cols(), n, m);
  requireShape("c", c.rows(), c.cols(), n, 1);
  requireShape("Q", Q.rows(), Q.cols(), n, n);
  requireShape("R", R.rows(), R.cols(), m, m);
  requireShape("N", N.rows(), N.cols(), n, m);
  requireShape("q", q.rows(), q.cols(), n, 1);
  requireShape("r", r.rows(), r.cols(), m, 1);
}

std::shared_ptr<LqrAction> LqrAction::terminal(const Eigen::MatrixXd& Q, const Eigen::VectorXd& q) {
  const Eigen::Index n = Q.rows();
  return std::make_shared<LqrAction>(Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Zero(n, 0),
                                     Eigen::VectorXd::Zero(n), Q, Eigen::MatrixXd::Zero(0, 0),
                                     Eigen::MatrixXd::Zero(n, 0), q, Eigen::VectorXd::Zero(0));
}

void LqrAction::calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                     const Eigen::Ref<const Eigen::VectorXd>& u) const {
  auto& d = static_cast<LqrData&>(data);
  d.xnext = c_;
  d.xnext.noalias() += A_ * x;
  d.xnext.noalias() += B_ * u;
  d.state_term = q_;
  d.state_term.noalias() += 0.5 * (Q_ * x);
  d.state_term.noalias() += N_ * u;
  d.control_term = r_;
  d.control_term.noalias() += 0.5 * (R_ * u);
  d.cost = x.dot(d.state_term) + u.dot(d.control_term);
}

void LqrAction::calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u) const {
  data.Fx = A_;
  data.Fu = B_;
  data.Lx = q_;
  data.Lx.noalias() += Q_ * x;
  data.Lx.noalias() += N_ * u;
  data.Lu = r_;
  data.Lu.noalias() += R_ * u;
  data.Lu.noalias() += N_.transpose() * x;
  data.Lxx = Q_;
  data.Lxu = N_;
  data.Luu = R_;
}

void LqrAction::calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  auto& d = static_cast<LqrData&>(data);
  d.state_term = q_;
  d.state_term.noalias() += 0.5 * (Q_ * x);
  d.cost = x.dot(d.state_term);
}

void LqrAction::calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  data.Lx = q_;
  data.Lx.noalias() += Q_ * x;
  data.Lxx = Q_;
}

}  // namespace cfmpc
