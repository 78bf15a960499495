// The backward pass's Euler-structured expansion (EulerStepStructure, BoxFddp::expandEuler) against the
// dense products it replaces: the node kernels on random data for a fixed size and for Dynamic, and the
// solver on the LWR benchmark OCP with and without the structure, for both integrators, from a guess
// with open gaps so that every term of the feasibility-driven sweep is exercised.

#include <gtest/gtest.h>

#include <random>

#include "cfmpc/solver/box_fddp.hpp"
#include "cfmpc/solver/detail/backward_pass_kernels.hpp"
#include "support/benchmark_ocp.hpp"

namespace cfmpc {
namespace {

Eigen::MatrixXd randomMatrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = uniform(rng);
  return m;
}

template <int N>
void checkKernels(int n, double position_gain) {
  std::mt19937 rng(7 + n);
  const int nx = 2 * n, nu = n;
  const double dt = 0.025;
  ActionData d(nx, nu);
  d.euler.valid = true;
  d.euler.time_step = dt;
  d.euler.position_gain = position_gain;
  d.euler.acceleration_dx = 30.0 * randomMatrix(rng, n, nx);
  d.euler.acceleration_du = 5.0 * randomMatrix(rng, n, nu);
  d.Lx = randomMatrix(rng, nx, 1);
  d.Lu = randomMatrix(rng, nu, 1);
  d.Lxx = randomMatrix(rng, nx, nx);
  d.Lxx = (d.Lxx + d.Lxx.transpose()).eval();
  d.Lxu = randomMatrix(rng, nx, nu);
  d.Luu = randomMatrix(rng, nu, nu);
  Eigen::MatrixXd V = randomMatrix(rng, nx, nx);
  V = (V * V.transpose()).eval();
  const Eigen::VectorXd v = randomMatrix(rng, nx, 1);

  // F_x = E + G A_x, F_u = G A_u written out densely.
  Eigen::MatrixXd E = Eigen::MatrixXd::Identity(nx, nx);
  E.topRightCorner(n, n) = dt * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd G(nx, n);
  G << position_gain * Eigen::MatrixXd::Identity(n, n), dt * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Fx = E + G * d.euler.acceleration_dx, Fu = G * d.euler.acceleration_du;

  Eigen::MatrixXd VG(nx, n), VFx(nx, nx), GtVFx(n, nx), A_xT(nx, n), A_uT(nu, n), Qxx(nx, nx), Qxu(nx, nu),
      Quu(nu, nu), VFu(nx, nu), GtVFu(n, nu);
  Eigen::VectorXd Gtv(n), Qx(nx), Qu(nu);
  detail::NodeKernels<N>::expandEuler(d, V, v, {VG, VFx, GtVFx, A_xT, A_uT, Gtv}, {Qxx, Qxu, Quu, VFu, GtVFu, Qx, Qu});

  const auto close = [](const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected, const char* what) {
    EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + expected.cwiseAbs().maxCoeff())) << what;
  };
  close(Qx, d.Lx + Fx.transpose() * v, "Q_x");
  close(Qu, d.Lu + Fu.transpose() * v, "Q_u");
  close(Qxx, d.Lxx + Fx.transpose() * V * Fx, "Q_xx");
  close(Qxu, d.Lxu + Fx.transpose() * V * Fu, "Q_xu");
  close(Quu, d.Luu + Fu.transpose() * V * Fu, "Q_uu");

  const Eigen::MatrixXd K = randomMatrix(rng, nu, nx);
  const Eigen::VectorXd k = randomMatrix(rng, nu, 1);
  Eigen::VectorXd Vx(nx);
  Eigen::MatrixXd Vxx(nx, nx);
  detail::NodeKernels<N>::updateValue(Qx, Qxx, Qxu, k, K, Vx, Vxx);
  close(Vx, Qx + Qxu * k, "V_x");
  close(Vxx, Qxx + Qxu * K, "V_xx");
}

TEST(EulerStructure, FixedSizeKernelsMatchDenseProducts) {
  checkKernels<7>(7, 0.0);
  checkKernels<7>(7, 0.025 * 0.025);
  checkKernels<6>(6, 0.025 * 0.025);
}

TEST(EulerStructure, DynamicKernelsMatchDenseProducts) {
  for (int n : {1, 3, 7}) {
    checkKernels<Eigen::Dynamic>(n, 0.0);
    checkKernels<Eigen::Dynamic>(n, 0.025 * 0.025);
  }
}

struct SolverCase {
  int contacts;
  EulerIntegrator integrator;
};

class EulerStructureSolver : public ::testing::TestWithParam<SolverCase> {};

// The action fills F_x, F_u and the structure consistently, and the solver gives the same sweep,
// gains and step either way.
TEST_P(EulerStructureSolver, SameIterationWithAndWithoutTheStructure) {
  // The benchmark OCP (benchmark_ocp::make) with the integrator of this case.
  ContactOcpSettings s = benchmark_ocp::settings();
  s.integrator = GetParam().integrator;
  auto model = std::make_shared<const Model>(loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf"));
  const Eigen::VectorXd x0 = benchmark_ocp::initialState();
  Data data(*model);
  forwardKinematics(*model, data, x0.head(7));
  const Eigen::Vector3d target =
      framePlacement(*model, data, model->frameIndex("lwr_flange")).translation + Eigen::Vector3d(0.06, 0.06, -0.05);
  std::unique_ptr<ContactOcp> ocps[2];
  for (auto& ocp : ocps) {
    ocp = std::make_unique<ContactOcp>(model, s);
    ocp->problem().setInitialState(x0);
    for (int t = 0; t <= ocp->horizon(); ++t) ocp->setPositionReference(t, target);
    for (int i = 0; i < GetParam().contacts; ++i) ocp->contacts().set(benchmark_ocp::contact(*model, i));
  }
  // A guess with open gaps: every state at x₀ but moving, controls off gravity compensation.
  std::vector<Eigen::VectorXd> xs = ocps[0]->problem().initialStates(), us = ocps[0]->problem().zeroControls();
  for (size_t t = 0; t < xs.size(); ++t) xs[t].tail(7).setConstant(0.1 * static_cast<double>(t));
  for (auto& u : us) u << 5, 20, -3, 8, 1, -2, 0.5;

  // The action's F_x is E + G A_x at every running node.
  ShootingProblem& problem = ocps[0]->problem();
  problem.calc(xs, us);
  problem.calcDiff(xs, us);
  for (int t = 0; t < problem.horizon(); ++t) {
    const ActionData& d = problem.runningData(t);
    ASSERT_TRUE(d.euler.valid);
    Eigen::MatrixXd Fx = Eigen::MatrixXd::Identity(14, 14);
    Fx.topRightCorner(7, 7).diagonal().setConstant(d.euler.time_step);
    Fx.topRows(7) += d.euler.position_gain * d.euler.acceleration_dx;
    Fx.bottomRows(7) += d.euler.time_step * d.euler.acceleration_dx;
    EXPECT_LE((Fx - d.Fx).cwiseAbs().maxCoeff(), 1e-14 * d.Fx.cwiseAbs().maxCoeff()) << "node " << t;
    Eigen::MatrixXd Fu(14, 7);
    Fu << d.euler.position_gain * d.euler.acceleration_du, d.euler.time_step * d.euler.acceleration_du;
    EXPECT_LE((Fu - d.Fu).cwiseAbs().maxCoeff(), 1e-14 * d.Fu.cwiseAbs().maxCoeff()) << "node " << t;
  }

  BoxFddpSettings settings;
  settings.max_iterations = 1;
  settings.use_euler_structure = true;
  BoxFddp structured(ocps[0]->problem(), settings);
  settings.use_euler_structure = false;
  BoxFddp dense(ocps[1]->problem(), settings);
  for (int iteration = 0; iteration < 3; ++iteration) {
    const BoxFddpResult& a = iteration == 0 ? structured.solve(xs, us) : structured.solve();
    const BoxFddpResult& b = iteration == 0 ? dense.solve(xs, us) : dense.solve();
    ASSERT_EQ(a.status, b.status);
    EXPECT_NEAR(a.cost, b.cost, 1e-9 * std::abs(b.cost));
    EXPECT_EQ(a.step_length, b.step_length);

    for (size_t t = 0; t < structured.feedbackGains().size(); ++t) {
      const double scale_K = 1.0 + dense.feedbackGains()[t].cwiseAbs().maxCoeff();
      EXPECT_LE((structured.feedbackGains()[t] - dense.feedbackGains()[t]).cwiseAbs().maxCoeff(), 1e-9 * scale_K)
          << "K_" << t << " iteration " << iteration;
      const double scale_k = 1.0 + dense.feedforward()[t].cwiseAbs().maxCoeff();
      EXPECT_LE((structured.feedforward()[t] - dense.feedforward()[t]).cwiseAbs().maxCoeff(), 1e-9 * scale_k)
          << "k_" << t << " iteration " << iteration;
      const double scale_V = 1.0 + dense.valueHessians()[t].cwiseAbs().maxCoeff();
      EXPECT_LE((structured.valueHessians()[t] - dense.valueHessians()[t]).cwiseAbs().maxCoeff(), 1e-9 * scale_V)
          << "V_xx," << t << " iteration " << iteration;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Lwr, EulerStructureSolver,
    ::testing::Values(SolverCase{0, EulerIntegrator::SemiImplicit}, SolverCase{2, EulerIntegrator::SemiImplicit},
                      SolverCase{0, EulerIntegrator::Explicit}, SolverCase{2, EulerIntegrator::Explicit}),
    [](const ::testing::TestParamInfo<SolverCase>& info) {
      return std::to_string(info.param.contacts) + "_contacts_" +
             (info.param.integrator == EulerIntegrator::Explicit ? "explicit" : "semi_implicit");
    });

}  // namespace
}  // namespace cfmpc
