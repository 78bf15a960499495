// BaseWrenchObserver (estimation/base_wrench_observer.hpp) on the LWR: its momentum against the sum
// of every link's own, its weight against the masses' sum, its discrete first-order response to a
// constant external wrench at rest, the settings' checks and the refusal of non-finite samples. Free
// motion and a push on a plant are tested with the plants' base wrench (tests/sim, tests/mujoco).

#include "cfmpc/estimation/base_wrench_observer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/model/urdf.hpp"

namespace cfmpc {
namespace {

const Model& lwr() {
  static const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  return model;
}

Eigen::VectorXd genericQ() { return (Eigen::VectorXd(7) << 0.3, 0.6, -0.4, -1.2, 0.5, 0.8, 0.2).finished(); }

// The weight of every link, the base's included, from the masses and centres one by one.
Vector6d weightOf(const Model& model, const Eigen::VectorXd& q) {
  Data data(model);
  forwardKinematics(model, data, q);
  Vector6d w = Vector6d::Zero();
  for (int k = 0; k < model.numLinks(); ++k) {
    const Inertia& I = model.link(k).inertia;
    const Eigen::Vector3d force = I.mass * model.gravity(), at = data.link_placement[static_cast<size_t>(k)].act(I.com);
    w.head<3>() += force;
    w.tail<3>() += at.cross(force);
  }
  return w;
}

TEST(BaseWrenchObserver, MomentumIsTheSumOfTheLinksOwn) {
  const Model& model = lwr();
  Data data(model);
  const Eigen::VectorXd q = genericQ();
  const Eigen::VectorXd v = (Eigen::VectorXd(7) << 0.7, -1.1, 0.4, 0.9, -1.3, 0.5, 1.6).finished();
  forwardKinematics(model, data, q, v);
  Vector6d expected = Vector6d::Zero();
  for (int k = 1; k < model.numLinks(); ++k)
    expected += model.link(k).inertia.transformed(data.link_placement[static_cast<size_t>(k)]).matrix() *
                data.link_velocity[static_cast<size_t>(k)];
  BaseWrenchObserver observer(model);
  observer.reset(q, v);
  const Vector6d h = observer.momentumMatrix() * v;
  EXPECT_LE((h - expected).norm(), 1e-12 * expected.norm()) << h.transpose() << "\n" << expected.transpose();
  EXPECT_LE((observer.weight() - weightOf(model, q)).norm(), 1e-12 * weightOf(model, q).norm());
}

TEST(BaseWrenchObserver, AConstantWrenchAtRestIsAFirstOrderLag) {
  const Model& model = lwr();
  const Eigen::VectorXd q = genericQ(), v = Eigen::VectorXd::Zero(7);
  MomentumObserverSettings settings;
  settings.gain = 100.0;
  settings.sample_period = 1e-3;
  BaseWrenchObserver observer(model, settings);
  observer.reset(q, v);
  // At rest ḣ = 0: the sensor reads the weight and the push, W_s = W_g + W_ext.
  const Eigen::Vector3d point(0.2, -0.1, 0.6), force(8.0, -3.0, -12.0);
  Vector6d external;
  external << force, point.cross(force);
  const Vector6d reading = weightOf(model, q) + external;
  const double pole = 1.0 - settings.gain * settings.sample_period;
  double worst = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const Vector6d& r = observer.update(q, v, reading);
    worst = std::max(worst, (r - (1.0 - std::pow(pole, k)) * external).norm());
  }
  EXPECT_LE(worst, 1e-9);
}

TEST(BaseWrenchObserver, BadSettingsAndNonFiniteSamples) {
  const Model& model = lwr();
  MomentumObserverSettings bad;
  bad.gain = 2000.0;  // gain * period = 2
  EXPECT_THROW(BaseWrenchObserver(model, bad), std::invalid_argument);
  BaseWrenchObserver observer(model);
  EXPECT_THROW(observer.reset(Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(7)), std::invalid_argument);
  const Eigen::VectorXd q = genericQ(), v = Eigen::VectorXd::Zero(7);
  observer.reset(q, v);
  Vector6d reading = weightOf(model, q);
  reading(2) += 5.0;
  observer.update(q, v, reading);
  const Vector6d before = observer.residual();
  Vector6d broken = reading;
  broken(4) = std::numeric_limits<double>::quiet_NaN();
  observer.update(q, v, broken);
  EXPECT_FALSE(observer.ok());
  EXPECT_EQ(observer.residual(), before);
  observer.update(q, v, reading);
  EXPECT_TRUE(observer.ok());
}

}  // namespace
}  // namespace cfmpc
