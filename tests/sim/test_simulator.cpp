// The simulator as a whole: the human hand's force depends on how the arm yields, several sources
// on one link combine as documented, friction sticks and slides by its law, the feedback it
// emits passes the controller's own plausibility check, a contact too stiff for the sub-step is
// refused, and it repeats itself for a seed. Also the hand's scripted path on its own.
// LWR-only: the expected depths, forces and points are worked out by hand from the LWR's shapes.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/ocp/contact_feedback_check.hpp"
#include "cfmpc/sim/simulator.hpp"

namespace cfmpc {
namespace {

const std::string kLwr = CFMPC_MODEL_DIR "/lwr4plus.urdf";
const Eigen::VectorXd kPose = (Eigen::VectorXd(7) << 0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0).finished();

// ---- the hand's path ----

TEST(SimHumanHand, FollowsItsWaypoints) {
  const Model model = loadUrdf(kLwr);
  const std::vector<HandWaypoint> path{{1.0, Eigen::Vector3d(0, 0, 0)}, {3.0, Eigen::Vector3d(0.2, 0, 0)}};
  const HumanHand linear(model, 3, 0.04, ContactMaterial{}, path, HandInterpolation::Linear);
  const HumanHand smooth(model, 3, 0.04, ContactMaterial{}, path, HandInterpolation::Smooth);
  EXPECT_EQ(linear.position(0.0), path[0].position);  // holds before the first waypoint
  EXPECT_EQ(linear.position(5.0), path[1].position);  // and after the last
  EXPECT_NEAR((linear.position(1.5) - Eigen::Vector3d(0.05, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((linear.velocity(1.5) - Eigen::Vector3d(0.1, 0, 0)).norm(), 0.0, 1e-15);
  // Smoothstep 3s² − 2s³: s(0.25) = 0.15625, ds/du = 6u(1 − u) = 1.125 over 2 s.
  EXPECT_NEAR((smooth.position(1.5) - Eigen::Vector3d(0.2 * 0.15625, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((smooth.velocity(1.5) - Eigen::Vector3d(0.2 * 1.125 / 2.0, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(smooth.velocity(1.0 + 1e-9).norm(), 0.0, 1e-9);  // starts and stops at rest
  EXPECT_EQ(smooth.velocity(0.5), Eigen::Vector3d::Zero());
  // Velocity is the derivative of position.
  for (const double t : {1.3, 2.2, 2.9}) {
    const Eigen::Vector3d numeric = (smooth.position(t + 1e-6) - smooth.position(t - 1e-6)) / 2e-6;
    EXPECT_LT((numeric - smooth.velocity(t)).norm(), 1e-8) << "t = " << t;
  }
}

TEST(SimHumanHand, ConfigurationErrorsNameTheBadValue) {
  const Model model = loadUrdf(kLwr);
  const std::vector<HandWaypoint> path{{0.0, Eigen::Vector3d::Zero()}};
  EXPECT_THROW(HumanHand(model, 8, 0.04, ContactMaterial{}, path), std::invalid_argument);
  EXPECT_THROW(HumanHand(model, 3, -0.04, ContactMaterial{}, path), std::invalid_argument);
  EXPECT_THROW(HumanHand(model, 3, 0.04, ContactMaterial{}, {}), std::invalid_argument);
  try {
    HumanHand(model, 3, 0.04, ContactMaterial{}, {{1.0, Eigen::Vector3d::Zero()}, {1.0, Eigen::Vector3d::UnitX()}});
    FAIL() << "equal waypoint times accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint 1 time"), std::string::npos) << e.what();
  }
}

// ---- the hand against a stiff and a yielding arm ----

// The hand (r = 4 cm, 1e3 N/m, 10 N s/m, as a hand pressing) approaches link 3's cylinder from
// the side, to 3 cm inside where the link was, holds, and withdraws. The arm is held either by
// gravity compensation and a stiff joint PD (ω = 60 rad/s about kPose), or by gravity compensation
// alone, so that it yields. Returns the hand's mean force while it holds.
double meanHoldForce(bool stiff, double& largest_force) {
  const Model model = loadUrdf(kLwr);
  Data data(model);
  forwardKinematics(model, data, kPose);
  const CollisionShape& cylinder = model.link(3).collision_shapes.front();
  const Transform axis_frame = data.link_placement[3] * cylinder.placement;
  const Eigen::Vector3d side = axis_frame.rotation.col(1);  // normal to the link's axis
  const Eigen::Vector3d center = axis_frame.translation;
  const double radius = 0.04, touching = cylinder.radius + radius;
  ContactMaterial hand_material;
  hand_material.stiffness = 1e3;
  hand_material.damping = 10.0;
  const HumanHand hand(model, 3, radius, hand_material,
                       {{0.2, center + (touching + 0.05) * side},
                        {1.2, center + (touching - 0.03) * side},
                        {2.2, center + (touching - 0.03) * side},
                        {2.7, center + (touching + 0.05) * side}});
  SimulatorSettings settings;
  settings.plant.feedback.mode = FeedbackMode::GroundTruth;
  Simulator sim(model, Environment{}, {hand}, settings);
  sim.reset(kPose, Eigen::VectorXd::Zero(7));
  const Eigen::MatrixXd M = crba(model, data, kPose);
  Eigen::VectorXd command(7);
  double sum = 0.0;
  int samples = 0;
  largest_force = 0.0;
  for (int i = 0; i < 3000; ++i) {
    command = gravityTorque(model, data, sim.last().q);
    if (stiff) command += 3600.0 * M * (kPose - sim.last().q) - 120.0 * M * sim.last().v;
    const PlantStep& s = sim.step(command);
    EXPECT_EQ(s.status, PlantStatus::Ok);
    EXPECT_LE(s.contacts.size(), 1u);
    double force = 0.0;
    if (!s.contacts.empty()) {
      EXPECT_EQ(s.contacts[0].link, 3);
      EXPECT_EQ(s.contacts[0].source, -1);
      force = s.contacts[0].force.norm();
      // The feedback (ground truth here) is what the controller accepts: a point on link 3.
      forwardKinematics(model, data, s.q);
      EXPECT_EQ(checkContactFeedback(model, data, s.feedback[0]), force >= ContactFeedbackLimits{}.minimum_force
                                                                       ? ContactFeedbackStatus::Accepted
                                                                       : ContactFeedbackStatus::BelowForceThreshold);
    }
    largest_force = std::max(largest_force, force);
    if (s.time > 1.3 && s.time < 2.2) {
      sum += force;
      ++samples;
    }
  }
  return sum / samples;
}

TEST(SimHumanHand, ForceDependsOnHowTheArmYields) {
  double stiff_peak, yielding_peak;
  const double stiff = meanHoldForce(true, stiff_peak), yielding = meanHoldForce(false, yielding_peak);
  RecordProperty("stiff_hold_force_N", std::to_string(stiff));
  RecordProperty("yielding_hold_force_N", std::to_string(yielding));
  // A rigid link would feel k · 3 cm = 30 N; the stiff arm gives way a little.
  EXPECT_GT(stiff, 20.0);
  EXPECT_LT(stiff, 30.0);
  // The yielding arm is pushed away: far less force, though the hand goes just as deep.
  EXPECT_LT(yielding, 0.25 * stiff);
  EXPECT_LT(yielding_peak, stiff_peak);
}

// ---- several sources on one link ----

TEST(SimTrueContacts, SourcesOnOneLinkSumAtTheDeepestPoint) {
  // Link 4's cylinder (axis z, centre 0.1 m up its frame, r = 0.065) at rest, pressed by a ball from
  // its +y side 5 mm deep and by another from its +x side 3 mm deep: the link gets one contact,
  // with both forces, k δ along each ball's normal, applied at the deeper ball's point.
  const Model model = loadUrdf(kLwr);
  Data data(model);
  forwardKinematics(model, data, kPose, Eigen::VectorXd::Zero(7));
  const Transform& link = data.link_placement[4];
  const double R = 0.05;
  ContactMaterial a, b;
  a.stiffness = 2e3;
  b.stiffness = 5e3;
  Environment environment;
  environment.add(Obstacle::sphere("b", link.act(Eigen::Vector3d(0.065 + R - 0.003, 0, 0.12)), R, b));
  environment.add(Obstacle::sphere("a", link.act(Eigen::Vector3d(0, 0.065 + R - 0.005, 0.1)), R, a));
  TrueContacts contacts(model);
  contacts.evaluate(model, data, environment, {}, 0.0, 1e-4);
  ASSERT_EQ(contacts.active().size(), 1u);
  const TrueContact& c = contacts.active()[0];
  EXPECT_EQ(c.link, 4);
  EXPECT_EQ(c.pressing_sources, 2);
  EXPECT_EQ(c.source, 1);  // "a", the deeper
  EXPECT_NEAR(c.depth, 0.005, 1e-12);
  const Eigen::Vector3d expected = a.stiffness * 0.005 * -link.rotation.col(1) + b.stiffness * 0.003 * -link.rotation.col(0);
  EXPECT_LT((c.force - expected).norm(), 1e-9) << c.force.transpose() << " vs " << expected.transpose();
  EXPECT_LT((c.point - link.act(Eigen::Vector3d(0, 0.065, 0.1))).norm(), 1e-12);
  EXPECT_LT((c.point_in_link - Eigen::Vector3d(0, 0.065, 0.1)).norm(), 1e-12);
  ASSERT_EQ(contacts.pointForces().size(), 1u);
  EXPECT_EQ(contacts.pointForces()[0].force, c.force);
  EXPECT_EQ(contacts.ofLink(4), &contacts.active()[0]);
  EXPECT_EQ(contacts.ofLink(3), nullptr);
}

TEST(SimTrueContacts, OnlyTheLinksDeepestShapeTouchesAnObstacle) {
  // The arm upright under a ceiling at z = 0.2 (solid above). Link 1's cylinder reaches z = 0.31
  // (0.11 m into it), its sphere, centred at 0.3105 with r = 0.07, reaches 0.3805 (0.1805 m): only
  // the sphere counts, k · 0.1805 m, at its top.
  const Model model = loadUrdf(kLwr);
  Data data(model);
  forwardKinematics(model, data, Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7));
  ContactMaterial soft;
  soft.stiffness = 1e3;
  Environment environment;
  environment.add(Obstacle::plane("ceiling", Eigen::Vector3d(0, 0, 0.2), -Eigen::Vector3d::UnitZ(), soft));
  TrueContacts contacts(model);
  contacts.evaluate(model, data, environment, {}, 0.0, 1e-4);
  const TrueContact* c = contacts.ofLink(1);
  ASSERT_NE(c, nullptr);
  EXPECT_NEAR(c->depth, 0.1805, 1e-12);
  EXPECT_EQ(c->pressing_sources, 1);
  EXPECT_LT((c->force - Eigen::Vector3d(0, 0, -180.5)).norm(), 1e-9);
  EXPECT_LT((c->point - Eigen::Vector3d(0, 0, 0.3805)).norm(), 1e-12);
}

// The stick–slip law (true_contacts.hpp), evaluated at a sequence of states: link 1's sphere (r = 0.07)
// 1 cm into a wall at x = 0.06 facing −x (λ_n = 100 N, μ = 0.5: the cone holds 50 N), spun by joint 1
// at ω = ±1 rad/s. Its contact point stands still while its surface slides along y at ω r: the
// stretch grows by ω r Δt, the stick spring (k_t = k = 1e4 N/m, no damping) pulls back k_t r θ while
// that is below 50 N (θ turned so far), holds 50 N beyond it (sliding), and from there a turn back by
// δθ lowers it by k_t r δθ at once (stuck again). A contact that ends forgets its stretch.
TEST(SimTrueContacts, FrictionSticksBelowTheConeAndSlidesAtItsEdge) {
  const Model model = loadUrdf(kLwr);
  ContactMaterial wall;
  wall.stiffness = 1e4;
  wall.damping = 0.0;
  wall.friction_coefficient = 0.5;
  Environment environment;
  environment.add(Obstacle::plane("wall", Eigen::Vector3d(0.06, 0, 0), -Eigen::Vector3d::UnitX(), wall));
  RigidBodyPlant plant(model);  // M's factor, as the plant leaves it, for the step's bound on k_t
  plant.reset(Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7));
  Data data(model);
  data.mass_matrix_factor = plant.data().mass_matrix_factor;
  TrueContacts contacts(model, environment.size());
  double time = 0.0;
  const auto forceAfter = [&](double dt, double omega) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
    v(0) = omega;
    forwardKinematics(model, data, Eigen::VectorXd::Zero(7), v);
    time += dt;
    contacts.evaluate(model, data, environment, {}, time, 1e-4);
    const TrueContact* c = contacts.ofLink(1);
    EXPECT_NE(c, nullptr);
    return c ? c->force : Eigen::Vector3d::Zero().eval();
  };
  const double k = 1e4, r = 0.07;
  EXPECT_NEAR(forceAfter(0.0, 1.0).y(), 0.0, 1e-12);  // stuck where it touched
  double turned = 0.0;
  for (const double dt : {0.005, 0.015, 0.03}) {
    turned += dt;
    const Eigen::Vector3d f = forceAfter(dt, 1.0);
    EXPECT_NEAR(f.x(), -100.0, 1e-9);
    EXPECT_NEAR(f.y(), -k * r * turned, 1e-9) << turned;
    EXPECT_LT(std::abs(f.y()), 50.0) << turned;
  }
  // Beyond 50 N / (k r) = 0.0714 rad it slides at the cone's edge.
  for (const double dt : {0.03, 0.07, 0.15}) {
    const Eigen::Vector3d f = forceAfter(dt, 1.0);
    EXPECT_NEAR(f.y(), -50.0, 1e-9) << dt;
  }
  // Turned back by 0.05 rad: stuck again, 35 N less.
  EXPECT_NEAR(forceAfter(0.05, -1.0).y(), -50.0 + k * r * 0.05, 1e-9);
  // The wall gone for an evaluation, then back: stuck afresh.
  time += 0.01;
  contacts.evaluate(model, data, Environment{}, {}, time, 1e-4);
  EXPECT_EQ(contacts.ofLink(1), nullptr);
  EXPECT_NEAR(forceAfter(0.01, 1.0).y(), 0.0, 1e-12);
}

// ---- configuration ----

TEST(Simulator, RefusesAContactTooStiffForTheStep) {
  ContactMaterial steel;
  steel.stiffness = 1e8;
  Environment environment;
  environment.add(Obstacle::plane("steel", Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::UnitZ(), steel));
  try {
    Simulator sim(loadUrdf(kLwr), environment);
    FAIL() << "accepted a 1e8 N/m contact at a 0.1 ms step";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle 'steel'"), std::string::npos) << e.what();
  }
  SimulatorSettings settings;
  settings.plant.sub_steps = 200;  // 5 µs: now it is within the bound
  EXPECT_NO_THROW(Simulator(loadUrdf(kLwr), environment, {}, settings));
}


// ---- determinism ----

TEST(Simulator, RepeatsItselfForASeedAndTheNoiseNeverTouchesThePlant) {
  const Model model = loadUrdf(kLwr);
  const auto run = [&](std::uint64_t seed, std::vector<double>& states, std::vector<double>& feedback) {
    ContactMaterial table;
    Environment environment;
    environment.add(Obstacle::box("table", Eigen::Vector3d(-0.6, 0.0, 0.25), Eigen::Matrix3d::Identity(),
                                  Eigen::Vector3d(0.3, 0.4, 0.25), table));
    SimulatorSettings settings;
    settings.plant.feedback.seed = seed;
    Simulator sim(model, environment, {}, settings);
    Eigen::VectorXd q = kPose;
    q(1) = 0.9;
    sim.reset(q, Eigen::VectorXd::Zero(7));
    Data data(model);
    for (int i = 0; i < 1500; ++i) {
      const PlantStep& s = sim.step(0.8 * gravityTorque(model, data, sim.last().q));
      states.insert(states.end(), s.q.data(), s.q.data() + 7);
      for (const ContactFeedback& f : s.feedback) feedback.push_back(f.force.x() + f.point.z());
    }
  };
  std::vector<double> q1, f1, q2, f2, q3, f3;
  run(1, q1, f1);
  run(1, q2, f2);
  run(2, q3, f3);
  EXPECT_GT(f1.size(), 200u);  // the arm sagged onto the table
  EXPECT_EQ(q1, q2);
  EXPECT_EQ(f1, f2);
  EXPECT_EQ(q1, q3);  // a different seed: the same motion, other noise
  EXPECT_NE(f1, f3);
}

}  // namespace
}  // namespace cfmpc
