// The gravity regressor (dynamics/gravity_regressor.hpp) against the gravity torque itself: g(q) is
// linear in the links' masses and first moments, so for any change Δφ of them, on the LWR and on
// the second test chain (prismatic, continuous and fixed joints), g(q; φ + Δφ) − g(q; φ) = Y(q) Δφ
// and g(q; φ) = Y(q) φ (every link at once), to rounding (1e-12 relative to the torques, |g| ≤ 100 N m).

#include <gtest/gtest.h>

#include "cfmpc/dynamics/gravity_regressor.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "support/random_states.hpp"

namespace cfmpc {
namespace {

constexpr double kTolerance = 1e-12;

std::vector<Model> models() {
  return {loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf"),
          loadUrdf(CFMPC_TEST_MODEL_DIR "/test_chain.urdf", UrdfOptions{"base_link", "tool_tip"})};
}

// The model with link k's mass and first moment changed by Δφ_k (its rotational inertia kept).
Model withParameters(const Model& model, const std::vector<int>& links, const Eigen::VectorXd& delta) {
  Model result = model;
  for (size_t i = 0; i < links.size(); ++i) {
    const Inertia& old = model.link(links[i]).inertia;
    const Eigen::Vector4d phi = gravityParameters(old) + delta.segment<4>(4 * static_cast<Eigen::Index>(i));
    Inertia changed = old;
    changed.mass = phi(0);
    changed.com = phi.tail<3>() / phi(0);
    result = result.withLinkInertia(links[i], changed);
  }
  return result;
}

TEST(GravityRegressor, IsTheChangeOfTheGravityTorque) {
  for (const Model& model : models()) {
    test::RandomStates random(model, 7);
    std::vector<int> links;
    for (int k = 1; k <= model.nq(); ++k)
      if (model.link(k).inertia.mass > 0.0) links.push_back(k);
    Data data(model);
    Eigen::MatrixXd Y(model.nv(), 4 * static_cast<Eigen::Index>(links.size()));
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd delta(Y.cols());
      for (size_t i = 0; i < links.size(); ++i) {
        // Up to ±10 % of the link's mass, and its center moved by up to 2 cm.
        const double m = model.link(links[i]).inertia.mass;
        const Eigen::Vector3d shift = random.vector3(0.02);
        const double dm = 0.1 * m * random.vector(1.0)(0);
        delta.segment<4>(4 * static_cast<Eigen::Index>(i)) << dm,
            (m + dm) * (model.link(links[i]).inertia.com + shift) - m * model.link(links[i]).inertia.com;
      }
      const Model changed = withParameters(model, links, delta);
      Data changed_data(changed);
      const Eigen::VectorXd q = random.configuration();
      const Eigen::VectorXd before = gravityTorque(model, data, q);
      const Eigen::VectorXd after = gravityTorque(changed, changed_data, q);
      forwardKinematics(model, data, q);
      gravityRegressor(model, data, links, Y);
      const double scale = 1.0 + before.cwiseAbs().maxCoeff();
      EXPECT_LE((after - before - Y * delta).cwiseAbs().maxCoeff(), kTolerance * scale) << model.name() << " trial " << trial;
      Eigen::VectorXd phi(Y.cols());
      for (size_t i = 0; i < links.size(); ++i)
        phi.segment<4>(4 * static_cast<Eigen::Index>(i)) = gravityParameters(model.link(links[i]).inertia);
      EXPECT_LE((before - Y * phi).cwiseAbs().maxCoeff(), kTolerance * scale) << model.name() << " trial " << trial;
    }
  }
}

// A link that no joint lifts against gravity at this configuration has a zero column: the LWR's
// first link turns about the vertical, so its own weight loads no joint.
TEST(GravityRegressor, TheBaseLinkOfAVerticalAxisLoadsNoJoint) {
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  Data data(model);
  test::RandomStates random(model, 3);
  Eigen::MatrixXd Y(model.nv(), 4);
  for (int trial = 0; trial < 5; ++trial) {
    forwardKinematics(model, data, random.configuration());
    gravityRegressor(model, data, {1}, Y);
    EXPECT_LE(Y.cwiseAbs().maxCoeff(), 1e-12);
  }
}

}  // namespace
}  // namespace cfmpc
