// The size checks at the dynamics entry points (cfmpc/dynamics/argument_size.hpp): the message they
// abort with names the function, the argument, its size and the expected one. The message is tested
// directly, so that it is checked in the Release build too; the death tests, which need the checks
// compiled in, run where NDEBUG is not defined (debug and sanitizer builds).

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "cfmpc/dynamics/argument_size.hpp"
#include "cfmpc/dynamics/coriolis_transpose.hpp"
#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/forward_dynamics_derivatives.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/dynamics/rnea_derivatives.hpp"
#include "cfmpc/model/urdf.hpp"

namespace cfmpc {
namespace {

const std::string kLwr = CFMPC_MODEL_DIR "/lwr4plus.urdf";

TEST(ArgumentSize, MessageNamesTheFunctionTheArgumentAndBothSizes) {
  const Model model = loadUrdf(kLwr);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq() - 1);
  EXPECT_EQ(argumentSizeError("forwardKinematics", {{"q", q.size(), model.nq()}}),
            "forwardKinematics: q has size 6, expected 7");
}

TEST(ArgumentSize, NamesTheFirstMismatchOnly) {
  EXPECT_EQ(argumentSizeError("rnea", {{"q", 7, 7}, {"v", 8, 7}, {"a", 0, 7}}), "rnea: v has size 8, expected 7");
}

TEST(ArgumentSize, EmptyWhenEverySizeMatches) {
  EXPECT_EQ(argumentSizeError("rnea", {{"q", 7, 7}, {"v", 7, 7}, {"a", 7, 7}}), "");
  EXPECT_EQ(argumentSizeError("gravityTorqueFromKinematics", {}), "");
}

#ifndef NDEBUG
// Each public entry point with one argument of the wrong size, and the message it must abort with.
struct WrongCall {
  std::string message;
  std::function<void()> call;
};

TEST(ArgumentSizeDeathTest, EveryEntryPointAbortsNamingTheWrongArgument) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const Model model = loadUrdf(kLwr);
  const Model shorter = ModelBuilder(model.name()).addLink("only", model.joint(1), model.link(1).inertia).build();
  Data data(model), shorter_data(shorter);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(model.nq()), x6 = Eigen::VectorXd::Zero(model.nq() - 1);
  Eigen::VectorXd out6 = Eigen::VectorXd::Zero(model.nv() - 1);
  Eigen::MatrixXd J3x6 = Eigen::MatrixXd::Zero(3, model.nv() - 1), J5x7 = Eigen::MatrixXd::Zero(5, model.nv());
  Eigen::VectorXd b6 = Eigen::VectorXd::Zero(model.nv() - 1);
  const std::vector<WrongCall> calls = {
      {"forwardKinematics: q has size 6, expected 7", [&] { forwardKinematics(model, data, x6); }},
      {"forwardKinematics: v has size 6, expected 7", [&] { forwardKinematics(model, data, x, x6); }},
      {"forwardKinematics: data has size 7, expected 1", [&] { forwardKinematics(shorter, data, x.head(1)); }},
      {"pointJacobian: J \\(columns\\) has size 6, expected 7",
       [&] { pointJacobian(data, 7, Eigen::Vector3d::Zero(), J3x6); }},
      {"frameJacobian: J \\(rows\\) has size 5, expected 6", [&] { frameJacobian(model, data, 0, J5x7); }},
      {"rnea: q has size 6, expected 7", [&] { rnea(model, data, x6, x, x); }},
      {"rnea: a has size 6, expected 7", [&] { rnea(model, data, x, x, x6); }},
      {"nonLinearEffects: v has size 6, expected 7", [&] { nonLinearEffects(model, data, x, x6); }},
      {"gravityTorque: q has size 6, expected 7", [&] { gravityTorque(model, data, x6); }},
      {"gravityTorqueFromKinematics: data has size 7, expected 1", [&] { gravityTorqueFromKinematics(shorter, data); }},
      {"crba: q has size 6, expected 7", [&] { crba(model, data, x6); }},
      {"forwardDynamics: q has size 6, expected 7", [&] { forwardDynamics(model, data, x6, x, x); }},
      {"forwardDynamics: tau has size 6, expected 7", [&] { forwardDynamics(model, data, x, x, x6); }},
      {"forwardDynamicsFromKinematics: v has size 6, expected 7",
       [&] { forwardDynamicsFromKinematics(model, data, data, x6, x); }},
      {"forwardDynamicsFromKinematics: kinematics has size 1, expected 7",
       [&] { forwardDynamicsFromKinematics(model, data, shorter_data, x, x); }},
      {"forwardDynamicsDerivatives: v has size 6, expected 7", [&] { forwardDynamicsDerivatives(model, data, x, x6); }},
      {"rneaDerivatives: v has size 6, expected 7", [&] { rneaDerivatives(model, data, x, x6, x); }},
      {"gravityTorqueDerivatives: q has size 6, expected 7", [&] { gravityTorqueDerivatives(model, data, x6); }},
      {"gravityTorqueDerivativesFromKinematics: data has size 7, expected 1",
       [&] { gravityTorqueDerivativesFromKinematics(shorter, data); }},
      {"coriolisTransposeTimesVelocity: out has size 6, expected 7",
       [&] { coriolisTransposeTimesVelocity(model, data, x, x, out6); }},
      {"choleskyForwardSolveInPlace: b has size 6, expected 7",
       [&] { choleskyForwardSolveInPlace(data.mass_matrix_factor, b6); }},
  };
  for (const WrongCall& c : calls) EXPECT_DEATH(c.call(), c.message) << c.message;
}
#endif  // NDEBUG: the checks are compiled out, so there is nothing to die of (scripts/test-sanitized.sh runs this)

}  // namespace
}  // namespace cfmpc
