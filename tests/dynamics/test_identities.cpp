// Dynamics against a closed form and against identities that hold for any correct implementation:
// the planar double pendulum's textbook equations, RNEA(q, v, FD(q, v, τ)) = τ, M symmetric positive
// definite and equal to ∂τ/∂a, and the energy balance dE/dt = vᵀτ + Σ λ·ṙ along a trajectory.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "support/random_states.hpp"

namespace cfmpc {
namespace {

const std::string kLwr = CFMPC_MODEL_DIR "/lwr4plus.urdf";

// Two links hanging along −z from joints about +y; angles from the downward vertical.
struct DoublePendulum {
  double m1 = 1.3, m2 = 0.8, l1 = 0.9, lc1 = 0.4, lc2 = 0.35, I1 = 0.07, I2 = 0.03, g = 9.81;

  Model model() const {
    Joint j1, j2;
    j1.name = "shoulder";
    j1.axis = j2.axis = Eigen::Vector3d::UnitY();
    j2.name = "elbow";
    j2.placement.translation = Eigen::Vector3d(0, 0, -l1);
    const auto inertia = [](double m, double lc, double I) {
      return Inertia{m, Eigen::Vector3d(0, 0, -lc), Eigen::Vector3d(0.5 * I, I, 0.5 * I).asDiagonal()};
    };
    return ModelBuilder("double_pendulum").addLink("upper", j1, inertia(m1, lc1, I1)).addLink("lower", j2, inertia(m2, lc2, I2)).build();
  }

  // τ = M(q) q̈ + c(q, q̇) + g(q) (e.g. Spong, Hutchinson & Vidyasagar, Robot Modeling and Control, §7.3).
  Eigen::Vector2d inverseDynamics(const Eigen::Vector2d& q, const Eigen::Vector2d& v, const Eigen::Vector2d& a) const {
    const double c2 = std::cos(q(1)), s2 = std::sin(q(1));
    Eigen::Matrix2d M;
    M(0, 0) = m1 * lc1 * lc1 + I1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I2;
    M(0, 1) = M(1, 0) = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2;
    M(1, 1) = m2 * lc2 * lc2 + I2;
    const double h = m2 * l1 * lc2 * s2;
    const Eigen::Vector2d coriolis(-h * (2 * v(0) * v(1) + v(1) * v(1)), h * v(0) * v(0));
    const Eigen::Vector2d gravity((m1 * lc1 + m2 * l1) * g * std::sin(q(0)) + m2 * lc2 * g * std::sin(q(0) + q(1)),
                                  m2 * lc2 * g * std::sin(q(0) + q(1)));
    return M * a + coriolis + gravity;
  }
};

TEST(DoublePendulum, RneaMatchesTextbookEquations) {
  const DoublePendulum p;
  const Model model = p.model();
  Data data(model);
  test::RandomStates rnd(model, 3);
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = rnd.configuration(), v = rnd.vector(3.0), a = rnd.vector(5.0);
    const Eigen::Vector2d expected = p.inverseDynamics(q, v, a);
    EXPECT_LT((rnea(model, data, q, v, a) - expected).norm(), 1e-12 * (1.0 + expected.norm())) << "state " << s;
  }
}

class ModelIdentities : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = std::make_unique<Model>(loadUrdf(GetParam())); }
  std::unique_ptr<Model> model_;
};

TEST_P(ModelIdentities, InverseOfForwardDynamicsIsIdentity) {
  const Model& model = *model_;
  Data data(model);
  test::RandomStates rnd(model, 5);
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = rnd.configuration(), v = rnd.vector();
    const Eigen::VectorXd tau = gravityTorque(model, data, q) + rnd.vector(5.0);
    std::vector<PointForce> forces{{rnd.link(), rnd.vector3(0.1), rnd.vector3(30.0)}};
    ASSERT_TRUE(forwardDynamics(model, data, q, v, tau, forces));
    const Eigen::VectorXd a = data.ddq;
    // Rounding in q̈ is amplified by κ(M) ≈ 1e4 on the LWR; τ recovers to ≈ 1e-11 of its scale.
    EXPECT_LT((rnea(model, data, q, v, a, forces) - tau).norm(), 1e-10 * (1.0 + tau.norm())) << "state " << s;
  }
}

// The same operations on the same placements: equal to the last bit, whether the kinematics come
// from another Data or from data itself.
TEST_P(ModelIdentities, ForwardDynamicsFromKinematicsIsForwardDynamics) {
  const Model& model = *model_;
  Data data(model), kinematics(model), reference(model);
  test::RandomStates rnd(model, 7);
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = rnd.configuration(), v = rnd.vector(), tau = rnd.vector(5.0);
    std::vector<PointForce> forces{{rnd.link(), rnd.vector3(0.1), rnd.vector3(30.0)}};
    ASSERT_TRUE(forwardDynamics(model, reference, q, v, tau, forces));
    forwardKinematics(model, kinematics, q);
    ASSERT_TRUE(forwardDynamicsFromKinematics(model, data, kinematics, v, tau, forces));
    EXPECT_EQ(data.ddq, reference.ddq) << "state " << s;
    EXPECT_EQ(data.M, reference.M) << "state " << s;
    forwardKinematics(model, data, q);
    ASSERT_TRUE(forwardDynamicsFromKinematics(model, data, data, v, tau, forces));
    EXPECT_EQ(data.ddq, reference.ddq) << "state " << s;
  }
}

TEST_P(ModelIdentities, MassMatrixIsSymmetricPositiveDefiniteAndIsDtauDa) {
  const Model& model = *model_;
  Data data(model);
  test::RandomStates rnd(model, 9);
  const int n = model.nv();
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = rnd.configuration(), v = rnd.vector();
    const Eigen::MatrixXd M = crba(model, data, q);
    EXPECT_LT((M - M.transpose()).norm(), 1e-15 * M.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0);
    // RNEA is affine in a with slope M: column j of M is RNEA(e_j) − RNEA(0).
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    const Eigen::VectorXd bias = rnea(model, data, q, v, zero);
    for (int j = 0; j < n; ++j) {
      const Eigen::VectorXd column = rnea(model, data, q, v, Eigen::VectorXd::Unit(n, j)) - bias;
      EXPECT_LT((column - M.col(j)).norm(), 1e-12 * (1.0 + M.norm()));
    }
  }
}

// E = ½ vᵀ M v + V(q), V = −Σ m_k gᵀ c_k. Along the motion, dE/dt = vᵀτ + Σ λᵢ·ṙᵢ; a classical
// Runge–Kutta integration over 0.5 s keeps its own error below 1e-10 of E with h = 2e-5 s: the
// torques drive the light wrist to q̈ ≈ 1e3 rad/s², and the error was seen to fall 16-fold per halving
// of h (7.5e-4, 4.1e-5, 2.4e-6 J at h = 2e-4, 1e-4, 5e-5), as a fourth-order method's should.
TEST_P(ModelIdentities, EnergyBalanceAlongATrajectory) {
  const Model& model = *model_;
  Data data(model);
  const int n = model.nv();
  test::RandomStates rnd(model, 13);
  const PointForce push{model.nq(), Eigen::Vector3d(0.0, 0.0, 0.03), Eigen::Vector3d(4.0, -3.0, 2.0)};
  const std::vector<PointForce> forces{push};
  const Eigen::VectorXd q0 = rnd.configuration(), v0 = rnd.vector(0.5);
  const auto torque = [&](double t) {
    Eigen::VectorXd tau(n);
    for (int i = 0; i < n; ++i) tau(i) = 3.0 * std::sin(2.0 * t + i);
    return tau;
  };
  const auto energy = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    double potential = 0.0;
    forwardKinematics(model, data, q);
    for (int k = 1; k <= n; ++k) {
      const Inertia& I = model.link(k).inertia;
      potential -= I.mass * model.gravity().dot(data.link_placement[static_cast<size_t>(k)].act(I.com));
    }
    return 0.5 * v.dot(crba(model, data, q) * v) + potential;
  };
  const auto power = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    forwardKinematics(model, data, q, v);
    return v.dot(torque(t)) + push.force.dot(pointVelocity(data, push.link, push.point));
  };
  // The work done is integrated as one more state, so it gets Runge–Kutta's fourth order too.
  const auto f = [&](double t, const Eigen::VectorXd& x) {
    Eigen::VectorXd dx(2 * n + 1);
    EXPECT_TRUE(forwardDynamics(model, data, x.head(n), x.segment(n, n), torque(t), forces));
    dx << x.segment(n, n), data.ddq, power(t, x.head(n), x.segment(n, n));
    return dx;
  };
  Eigen::VectorXd x(2 * n + 1);
  x << q0, v0, 0.0;
  const double h = 2e-5, E0 = energy(q0, v0);
  double t = 0.0;
  for (int step = 0; step < static_cast<int>(0.5 / h + 0.5); ++step) {
    const Eigen::VectorXd k1 = f(t, x), k2 = f(t + h / 2, x + h / 2 * k1), k3 = f(t + h / 2, x + h / 2 * k2),
                          k4 = f(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;
  }
  const double E1 = energy(x.head(n), x.segment(n, n)), work = x(2 * n);
  EXPECT_LT(std::abs((E1 - E0) - work), 1e-9 * (std::abs(E0) + std::abs(E1)))
      << "E0 " << E0 << " E1 " << E1 << " work " << work;
}

INSTANTIATE_TEST_SUITE_P(Models, ModelIdentities,
                         ::testing::Values(kLwr, std::string(CFMPC_MODEL_DIR "/iiwa14.urdf"),
                                           std::string(CFMPC_TEST_MODEL_DIR "/test_chain.urdf")),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.index == 0 ? std::string("lwr") : info.index == 1 ? std::string("iiwa14") : std::string("test_chain");
                         });

}  // namespace
}  // namespace cfmpc
