// The one change a built model takes in place (Model::setLinkInertia, for an identified payload): the
// algorithms see it at their next call, exactly as a model built with that inertia; a bad inertia or
// link is refused and changes nothing.

#include <gtest/gtest.h>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"

namespace cfmpc {
namespace {

TEST(Model, SetLinkInertiaActsAsAModelBuiltWithIt) {
  const Model nominal = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  const Inertia heavier = nominal.link(7).inertia + Inertia{1.2, Eigen::Vector3d(0.01, 0.0, 0.15), Eigen::Matrix3d::Zero()};
  Model changed = nominal;
  ASSERT_TRUE(changed.setLinkInertia(7, heavier));
  const Model built = nominal.withLinkInertia(7, heavier);
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.2, -0.6, 0.3, 1.1, -0.4, 0.7, 0.1).finished();
  Data a(changed), b(built);
  EXPECT_EQ(gravityTorque(changed, a, q), gravityTorque(built, b, q));
  EXPECT_EQ(crba(changed, a, q), crba(built, b, q));

  Inertia bad = heavier;
  bad.mass = -1.0;
  EXPECT_FALSE(changed.setLinkInertia(7, bad));
  EXPECT_FALSE(changed.setLinkInertia(0, heavier));  // the base is fixed
  EXPECT_FALSE(changed.setLinkInertia(8, heavier));
  bad = heavier;
  bad.rotational_inertia(0, 1) = 1.0;  // asymmetric
  EXPECT_FALSE(changed.setLinkInertia(7, bad));
  EXPECT_EQ(changed.link(7).inertia.mass, heavier.mass);  // unchanged by the refusals
}

}  // namespace
}  // namespace cfmpc
