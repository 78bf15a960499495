// The shooting problem and the linear-quadratic node it is tested with.

#include <gtest/gtest.h>

#include "cfmpc/core/lqr_action.hpp"
#include "cfmpc/core/shooting_problem.hpp"
#include "support/lqr_problems.hpp"

namespace {

using cfmpc_test::randomLqr;
using cfmpc_test::randomVector;

// calc is checked against the formula written out, calcDiff against central differences. The cost
// is quadratic, so central differences are exact up to rounding: with step h = 1e-4 and values
// O(10), the rounding error is ~ 1e-15·10/1e-4 = 1e-10; tolerance 1e-7.
TEST(SolverLqrAction, ValuesAndDerivatives) {
  const auto p = randomLqr(4, 3, 1, 3);
  const cfmpc::LqrAction& m = *p.running[0];
  std::mt19937 rng(5);
  const Eigen::VectorXd x = randomVector(rng, 4), u = randomVector(rng, 3);
  auto data = m.createData();
  m.calc(*data, x, u);
  EXPECT_NEAR(data->cost,
              0.5 * x.dot(m.Q() * x) + 0.5 * u.dot(m.R() * u) + x.dot(m.N() * u) + m.q().dot(x) + m.r().dot(u), 1e-12);
  EXPECT_LE((data->xnext - (m.A() * x + m.B() * u + m.c())).norm(), 1e-12);
  m.calcDiff(*data, x, u);
  const double h = 1e-4;
  auto probe = m.createData();
  Eigen::VectorXd z(7);
  z << x, u;
  Eigen::VectorXd gradient(7);
  Eigen::MatrixXd jacobian(4, 7), hessian(7, 7);
  for (int i = 0; i < 7; ++i) {
    Eigen::VectorXd zp = z, zm = z;
    zp(i) += h;
    zm(i) -= h;
    m.calc(*probe, zp.head(4), zp.tail(3));
    const double cp = probe->cost;
    const Eigen::VectorXd fp = probe->xnext;
    m.calc(*probe, zm.head(4), zm.tail(3));
    gradient(i) = (cp - probe->cost) / (2 * h);
    jacobian.col(i) = (fp - probe->xnext) / (2 * h);
    auto d = m.createData();
    m.calc(*d, zp.head(4), zp.tail(3));
    m.calcDiff(*d, zp.head(4), zp.tail(3));
    Eigen::VectorXd gp(7), gm(7);
    gp << d->Lx, d->Lu;
    m.calc(*d, zm.head(4), zm.tail(3));
    m.calcDiff(*d, zm.head(4), zm.tail(3));
    gm << d->Lx, d->Lu;
    hessian.col(i) = (gp - gm) / (2 * h);
  }
  Eigen::VectorXd analytic_gradient(7);
  analytic_gradient << data->Lx, data->Lu;
  Eigen::MatrixXd analytic_jacobian(4, 7), analytic_hessian(7, 7);
  analytic_jacobian << data->Fx, data->Fu;
  analytic_hessian << data->Lxx, data->Lxu, data->Lxu.transpose(), data->Luu;
  EXPECT_LE((gradient - analytic_gradient).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LE((jacobian - analytic_jacobian).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LE((hessian - analytic_hessian).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(SolverLqrAction, RejectsWrongShapes) {
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::VectorXd z2 = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(cfmpc::LqrAction(I2, Eigen::MatrixXd::Zero(3, 1), z2, I2, Eigen::MatrixXd::Identity(1, 1),
                                Eigen::MatrixXd::Zero(2, 1), z2, Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
  cfmpc::LqrAction ok(I2, Eigen::MatrixXd::Zero(2, 1), z2, I2, Eigen::MatrixXd::Identity(1, 1),
                      Eigen::MatrixXd::Zero(2, 1), z2, Eigen::VectorXd::Zero(1));
  EXPECT_FALSE(ok.hasControlLimits());
  EXPECT_THROW(ok.setControlBox(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, -1.0)),
               std::invalid_argument);
  ok.setControlBox(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_TRUE(ok.hasControlLimits());
}

TEST(SolverShootingProblem, CalcSumsNodesAndRolloutFollowsDynamics) {
  const auto p = randomLqr(3, 2, 4, 9);
  auto problem = p.shootingProblem();
  EXPECT_EQ(problem->horizon(), 4);
  EXPECT_EQ(problem->nx(), 3);
  EXPECT_EQ(problem->nu(2), 2);
  std::mt19937 rng(1);
  std::vector<Eigen::VectorXd> us(4), xs(5);
  for (auto& u : us) u = randomVector(rng, 2);
  for (auto& x : xs) x = randomVector(rng, 3);
  double expected = 0.0;
  for (int t = 0; t < 4; ++t) {
    auto d = p.running[t]->createData();
    p.running[t]->calc(*d, xs[t], us[t]);
    expected += d->cost;
  }
  auto d = p.terminal->createData();
  p.terminal->calc(*d, xs[4]);
  expected += d->cost;
  EXPECT_NEAR(problem->calc(xs, us), expected, 1e-12);
  problem->calcDiff(xs, us);
  EXPECT_LE((problem->terminalData().Lx - (p.terminal->Q() * xs[4] + p.terminal->q())).norm(), 1e-12);

  const double rollout_cost = problem->rollout(us, xs);
  EXPECT_EQ(xs[0], p.x0);
  for (int t = 0; t < 4; ++t)
    EXPECT_LE((xs[t + 1] - (p.running[t]->A() * xs[t] + p.running[t]->B() * us[t] + p.running[t]->c())).norm(), 1e-12);
  EXPECT_NEAR(rollout_cost, problem->calc(xs, us), 1e-12);
}

TEST(SolverShootingProblem, RejectsInconsistentModels) {
  const auto p = randomLqr(3, 2, 2, 1);
  const auto q = randomLqr(4, 2, 2, 1);
  std::vector<std::shared_ptr<const cfmpc::ActionModel>> mixed{p.running[0], q.running[1]};
  EXPECT_THROW(cfmpc::ShootingProblem(p.x0, mixed, p.terminal), std::invalid_argument);
  std::vector<std::shared_ptr<const cfmpc::ActionModel>> same{p.running[0], p.running[1]};
  EXPECT_THROW(cfmpc::ShootingProblem(p.x0, same, nullptr), std::invalid_argument);
  EXPECT_THROW(cfmpc::ShootingProblem(q.x0, same, p.terminal), std::invalid_argument);
  cfmpc::ShootingProblem problem(p.x0, same, p.terminal);
  EXPECT_THROW(problem.setInitialState(Eigen::VectorXd::Zero(4)), std::invalid_argument);
  problem.setInitialState(Eigen::VectorXd::Ones(3));
  EXPECT_EQ(problem.initialState(), Eigen::VectorXd::Ones(3));
}

}  // namespace
