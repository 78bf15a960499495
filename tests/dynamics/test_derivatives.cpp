// Every analytic derivative of the dynamics against central finite differences, on the LWR and on
// the second test chain, with and without external point forces (tolerance: see
// finite_difference.hpp). Forward dynamics is differenced with a larger step: the LWR's wrist makes
// M⁻¹ ill-conditioned (smallest eigenvalue of M ≈ 1e-4 kg m², q̈ up to 1e3 rad/s²), so rounding,
// ε κ(M) |q̈| / h, dominates below h ≈ 1e-4; at h = 1e-4 the truncation error is still ≈ 1e-8.

#include <gtest/gtest.h>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/forward_dynamics_derivatives.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/dynamics/rnea_derivatives.hpp"
#include "cfmpc/model/urdf.hpp"
#include "support/finite_difference.hpp"
#include "support/random_states.hpp"

namespace cfmpc {
namespace {

using test::centralDifference;
using test::relativeError;

constexpr double kTolerance = 1e-6;
constexpr int kStates = 20;

struct Case {
  std::string name;
  std::string urdf;
  std::string tip;
  int forces;  // number of random point forces
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.name; }

class DynamicsDerivatives : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    model_ = std::make_unique<Model>(loadUrdf(GetParam().urdf, UrdfOptions{"", GetParam().tip}));
  }
  std::vector<PointForce> randomForces(test::RandomStates& rnd) {
    std::vector<PointForce> forces;
    for (int i = 0; i < GetParam().forces; ++i)
      forces.push_back(PointForce{rnd.link(), rnd.vector3(0.1), rnd.vector3(20.0)});
    return forces;
  }
  std::unique_ptr<Model> model_;
};

TEST_P(DynamicsDerivatives, RneaMatchesFiniteDifferences) {
  const Model& model = *model_;
  Data data(model), fd_data(model);
  test::RandomStates rnd(model, 7);
  double worst = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rnd.configuration(), v = rnd.vector(), a = rnd.vector();
    const std::vector<PointForce> forces = randomForces(rnd);
    rneaDerivatives(model, data, q, v, a, forces);
    const Eigen::VectorXd tau = data.tau;
    EXPECT_LT(relativeError(tau, rnea(model, fd_data, q, v, a, forces)), 1e-12);
    const auto dq = centralDifference([&](const Eigen::VectorXd& x) { return Eigen::VectorXd(rnea(model, fd_data, x, v, a, forces)); }, q);
    const auto dv = centralDifference([&](const Eigen::VectorXd& x) { return Eigen::VectorXd(rnea(model, fd_data, q, x, a, forces)); }, v);
    const auto da = centralDifference([&](const Eigen::VectorXd& x) { return Eigen::VectorXd(rnea(model, fd_data, q, v, x, forces)); }, a);
    worst = std::max({worst, relativeError(data.dtau_dq, dq), relativeError(data.dtau_dv, dv), relativeError(data.M, da)});
    ASSERT_LT(relativeError(data.dtau_dq, dq), kTolerance) << "state " << s << "\nanalytic\n" << data.dtau_dq << "\nnumeric\n" << dq;
    ASSERT_LT(relativeError(data.dtau_dv, dv), kTolerance) << "state " << s << "\nanalytic\n" << data.dtau_dv << "\nnumeric\n" << dv;
    ASSERT_LT(relativeError(data.M, da), kTolerance) << "state " << s;
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST_P(DynamicsDerivatives, ForwardDynamicsMatchesFiniteDifferences) {
  const Model& model = *model_;
  Data data(model), fd_data(model);
  test::RandomStates rnd(model, 11);
  const auto fd = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& tau,
                      const std::vector<PointForce>& forces) {
    EXPECT_TRUE(forwardDynamics(model, fd_data, q, v, tau, forces));
    return Eigen::VectorXd(fd_data.ddq);
  };
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rnd.configuration(), v = rnd.vector();
    const Eigen::VectorXd tau = gravityTorque(model, fd_data, q) + rnd.vector(2.0);
    const std::vector<PointForce> forces = randomForces(rnd);
    ASSERT_TRUE(forwardDynamics(model, data, q, v, tau, forces));
    forwardDynamicsDerivatives(model, data, q, v, forces);
    constexpr double h = 1e-4;
    const auto dq = centralDifference([&](const Eigen::VectorXd& x) { return fd(x, v, tau, forces); }, q, h);
    const auto dv = centralDifference([&](const Eigen::VectorXd& x) { return fd(q, x, tau, forces); }, v, h);
    const auto dtau = centralDifference([&](const Eigen::VectorXd& x) { return fd(q, v, x, forces); }, tau, h);
    ASSERT_LT(relativeError(data.ddq_dq, dq), kTolerance) << "state " << s << "\nanalytic\n" << data.ddq_dq << "\nnumeric\n" << dq;
    ASSERT_LT(relativeError(data.ddq_dv, dv), kTolerance) << "state " << s;
    ASSERT_LT(relativeError(data.Minv, dtau), kTolerance) << "state " << s;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Models, DynamicsDerivatives,
    ::testing::Values(Case{"lwr", CFMPC_MODEL_DIR "/lwr4plus.urdf", "lwr_flange", 0},
                      Case{"lwr_with_forces", CFMPC_MODEL_DIR "/lwr4plus.urdf", "lwr_flange", 3},
                      Case{"iiwa14_with_forces", CFMPC_MODEL_DIR "/iiwa14.urdf", "iiwa_flange", 3},
                      Case{"test_chain", CFMPC_TEST_MODEL_DIR "/test_chain.urdf", "", 0},
                      Case{"test_chain_with_forces", CFMPC_TEST_MODEL_DIR "/test_chain.urdf", "", 3}),
    [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

}  // namespace
}  // namespace cfmpc

namespace cfmpc {
namespace {

// The gravity-only derivatives equal the general ones at v = 0, a = 0, and finite differences of g.
TEST(GravityTorqueDerivatives, MatchGeneralDerivativesAndFiniteDifferences) {
  for (const std::string urdf : {CFMPC_MODEL_DIR "/lwr4plus.urdf", CFMPC_TEST_MODEL_DIR "/test_chain.urdf"}) {
    const Model model = loadUrdf(urdf);
    Data data(model), general(model), fd(model);
    test::RandomStates rnd(model, 17);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
    for (int s = 0; s < 20; ++s) {
      const Eigen::VectorXd q = rnd.configuration();
      gravityTorqueDerivatives(model, data, q);
      rneaDerivatives(model, general, q, zero, zero);
      EXPECT_LT(test::relativeError(data.gravity_torque, general.tau), 1e-13) << urdf;
      EXPECT_LT(test::relativeError(data.dtau_dq, general.dtau_dq), 1e-13) << urdf;
      const auto numeric = test::centralDifference(
          [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(gravityTorque(model, fd, x)); }, q);
      EXPECT_LT(test::relativeError(data.dtau_dq, numeric), kTolerance) << urdf;
    }
  }
}

}  // namespace
}  // namespace cfmpc
