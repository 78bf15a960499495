#pragma once
// Random linear-quadratic problems for the tests of core/ and solver/: time-varying LqrAction nodes
// whose stage Hessians are positive definite, in a ShootingProblem, and the random matrices and
// vectors they are drawn from (a fixed seed each).

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "cfmpc/core/action_model.hpp"
#include "cfmpc/core/lqr_action.hpp"
#include "cfmpc/core/shooting_problem.hpp"

namespace cfmpc_test {

inline Eigen::MatrixXd randomMatrix(std::mt19937& rng, int rows, int cols, double scale = 1.0) {
  std::uniform_real_distribution<double> uniform(-scale, scale);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = uniform(rng);
  return m;
}

inline Eigen::VectorXd randomVector(std::mt19937& rng, int n, double scale = 1.0) {
  return randomMatrix(rng, n, 1, scale);
}

// A time-varying LQ problem whose stage Hessians [Q N; Nᵀ R] are positive definite.
struct LqrProblem {
  std::vector<std::shared_ptr<cfmpc::LqrAction>> running;
  std::shared_ptr<cfmpc::LqrAction> terminal;
  Eigen::VectorXd x0;
  int nx = 0, nu = 0, T = 0;

  std::unique_ptr<cfmpc::ShootingProblem> shootingProblem() const {
    std::vector<std::shared_ptr<const cfmpc::ActionModel>> models(running.begin(), running.end());
    return std::make_unique<cfmpc::ShootingProblem>(x0, models, terminal);
  }
};

inline LqrProblem randomLqr(int nx, int nu, int T, unsigned seed,
                            double lower = -std::numeric_limits<double>::infinity(),
                            double upper = std::numeric_limits<double>::infinity()) {
  std::mt19937 rng(seed);
  LqrProblem p;
  p.nx = nx;
  p.nu = nu;
  p.T = T;
  for (int t = 0; t < T; ++t) {
    const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(nx, nx) + randomMatrix(rng, nx, nx, 0.2);
    const Eigen::MatrixXd B = randomMatrix(rng, nx, nu);
    const Eigen::VectorXd c = randomVector(rng, nx, 0.5);
    const Eigen::MatrixXd W = randomMatrix(rng, nx + nu, nx + nu);
    const Eigen::MatrixXd H = W.transpose() * W + 0.1 * Eigen::MatrixXd::Identity(nx + nu, nx + nu);
    auto node = std::make_shared<cfmpc::LqrAction>(A, B, c, H.topLeftCorner(nx, nx), H.bottomRightCorner(nu, nu),
                                                   H.topRightCorner(nx, nu), randomVector(rng, nx),
                                                   randomVector(rng, nu));
    if (std::isfinite(lower) || std::isfinite(upper))
      node->setControlBox(Eigen::VectorXd::Constant(nu, lower), Eigen::VectorXd::Constant(nu, upper));
    p.running.push_back(node);
  }
  const Eigen::MatrixXd W = randomMatrix(rng, nx, nx);
  p.terminal = cfmpc::LqrAction::terminal(W.transpose() * W + 0.1 * Eigen::MatrixXd::Identity(nx, nx),
                                          randomVector(rng, nx));
  p.x0 = randomVector(rng, nx, 2.0);
  return p;
}

}  // namespace cfmpc_test
