// The MPC controller in closed loop with a plain forward-dynamics plant: it tracks, it ingests
// feedback as springs, it answers faults with a status and a finite, limited command, and its update
// allocates nothing. On each arm (tests/support/arms.hpp), but for the benchmark protocol's figures,
// measured on the LWR.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <functional>

#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/model/effort_limits.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "controller_cases.hpp"
#include "support/count_allocations.hpp"
#include "support/mpc_protocol.hpp"

namespace cfmpc {
namespace {

using test::Arm;
using test::flangePosition;
using test::surfacePointInLink;

std::shared_ptr<PiecewiseTrajectory> hold(const Eigen::Vector3d& p) {
  PiecewiseTrajectory::Segment s;
  s.kind = PiecewiseTrajectory::Kind::Hold;
  s.from = p;
  s.end = 100.0;
  return std::make_shared<PiecewiseTrajectory>(std::vector<PiecewiseTrajectory::Segment>{s});
}

// 1 ms of the plant under a constant torque: semi-implicit Euler at 0.25 ms.
void plantStep(const Model& model, Data& data, Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  const int n = model.nq();
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(forwardDynamics(model, data, x.head(n), x.tail(n), u));
    x.tail(n) += 2.5e-4 * data.ddq;
    x.head(n) += 2.5e-4 * x.tail(n);
  }
}

// The controller on an arm at rest at its posture, holding a target 9.8 cm from its flange.
struct Loop {
  explicit Loop(const Arm& arm = test::lwr4plus()) : model(arm.model()), plant(*model), x(test::restState(arm)) {
    target = flangePosition(*model, x.head(7)) + Eigen::Vector3d(0.06, 0.06, -0.05);
    settings.ocp = test::ocpSettings(arm);
    settings.solver.max_iterations = 1;
    controller = std::make_unique<Controller>(model, settings, hold(target));
  }
  std::shared_ptr<const Model> model;
  Data plant;
  Eigen::VectorXd x;
  Eigen::Vector3d target;
  ControllerSettings settings;
  std::unique_ptr<Controller> controller;
};

class ControllerOnEachArm : public ::testing::TestWithParam<Arm> {};

TEST_P(ControllerOnEachArm, TracksATargetInClosedLoop) {
  Loop loop(GetParam());
  for (int i = 0; i < 1000; ++i) {
    const Command& c = loop.controller->update(1e-3 * i, loop.x, {});
    ASSERT_EQ(c.status, ControllerStatus::Ok) << "update " << i;
    ASSERT_TRUE((c.torque.array().abs() <= loop.model->effortLimit().array()).all());
    plantStep(*loop.model, loop.plant, loop.x, c.torque);
  }
  // The benchmark OCP's target 9.8 cm away is reached to well under a millimetre within a second.
  EXPECT_LT((flangePosition(*loop.model, loop.x.head(7)) - loop.target).norm(), 1e-3);
}

TEST_P(ControllerOnEachArm, NonFiniteStateGivesGravityCompensationThenRecovers) {
  Loop loop(GetParam());
  loop.controller->update(0.0, loop.x, {});
  Eigen::VectorXd bad = loop.x;
  bad(9) = std::numeric_limits<double>::quiet_NaN();
  const Command& c = loop.controller->update(1e-3, bad, {});
  EXPECT_EQ(c.status, ControllerStatus::NonFiniteState);
  Data d(*loop.model);
  const Eigen::VectorXd g = gravityTorque(*loop.model, d, loop.x.head(7));
  Eigen::VectorXd clamped_g(loop.model->nv());
  clampToEffortLimits(*loop.model, g, clamped_g);
  EXPECT_TRUE(c.torque.isApprox(clamped_g));
  EXPECT_TRUE(c.feedback_gain.isZero(0.0));
  EXPECT_EQ(loop.controller->update(2e-3, loop.x, {}).status, ControllerStatus::Ok);
}

TEST_P(ControllerOnEachArm, FeedbackBecomesSpringsAndBadFeedbackIsRejected) {
  Loop loop(GetParam());
  Data d(*loop.model);
  forwardKinematics(*loop.model, d, loop.x.head(7));
  // On link 3's cylinder, halfway along it (the LWR's at (0.065, 0, 0.1) in the link frame).
  const Eigen::Vector3d on_link3 = pointPosition(d, 3, surfacePointInLink(*loop.model, 3, 0.0));
  const ContactFeedback good{3, on_link3, Eigen::Vector3d(-8.0, 0.0, 0.0)};
  std::vector<ContactFeedback> feedback{good};
  const Command& c1 = loop.controller->update(0.0, loop.x, feedback);
  EXPECT_EQ(c1.status, ControllerStatus::Ok);
  EXPECT_EQ(c1.active_contacts, 1);
  EXPECT_TRUE(loop.controller->ocp().contacts().isActive(3));

  // A NaN for the same link: rejected, the last spring kept.
  feedback[0].force(0) = std::numeric_limits<double>::quiet_NaN();
  const Command& c2 = loop.controller->update(1e-3, loop.x, feedback);
  EXPECT_EQ(c2.status, ControllerStatus::FeedbackRejected);
  EXPECT_EQ(c2.feedback_status[3], ContactFeedbackStatus::NonFinite);
  EXPECT_EQ(c2.active_contacts, 1);
  EXPECT_TRUE(c2.torque.allFinite());

  // An unknown link, a point 30 cm off link 5, a duplicate, and 10 kN: all rejected.
  feedback = {good, ContactFeedback{9, on_link3, Eigen::Vector3d(1, 0, 0)},
              ContactFeedback{5, on_link3 + Eigen::Vector3d(0.3, 0.3, 0.3), Eigen::Vector3d(5, 0, 0)}, good,
              ContactFeedback{6, pointPosition(d, 6, surfacePointInLink(*loop.model, 6, 0.0)), Eigen::Vector3d(1e4, 0, 0)}};
  const Command& c3 = loop.controller->update(2e-3, loop.x, feedback);
  EXPECT_EQ(c3.status, ControllerStatus::FeedbackRejected);
  EXPECT_EQ(c3.rejected_feedback, 4);
  EXPECT_EQ(c3.feedback_status[5], ContactFeedbackStatus::FarFromLink);
  EXPECT_EQ(c3.feedback_status[6], ContactFeedbackStatus::ExcessiveForce);
  EXPECT_EQ(c3.active_contacts, 1);

  // A force too small to give a direction frees the link; no feedback at all frees every link.
  feedback = {ContactFeedback{3, on_link3, Eigen::Vector3d(0.1, 0.0, 0.0)}};
  EXPECT_EQ(loop.controller->update(3e-3, loop.x, feedback).active_contacts, 0);
  loop.controller->update(4e-3, loop.x, std::vector<ContactFeedback>{good});
  EXPECT_EQ(loop.controller->update(5e-3, loop.x, {}).active_contacts, 0);
}

// The force-direction filter (ControllerSettings::force_direction_time_constant): the spring's
// normal is m/‖m‖ for the low-passed unit vector m ← m + α (λ̃/|λ̃| − m), α = 1 − e^(−Δt/τ_f); its
// magnitude and its point are the feedback's own; a contact that (re)appears starts from its
// measurement.
TEST_P(ControllerOnEachArm, ForceDirectionFilterLowPassesTheSpringNormalOnly) {
  Loop loop(GetParam());
  const double tau = 0.02, k_env = loop.settings.environment_stiffness;
  loop.settings.force_direction_time_constant = tau;
  Controller controller(loop.model, loop.settings, hold(loop.target));
  Data d(*loop.model);
  forwardKinematics(*loop.model, d, loop.x.head(7));
  const Eigen::Vector3d local_a = surfacePointInLink(*loop.model, 3, 0.0), local_b = surfacePointInLink(*loop.model, 3, 0.5 * M_PI, 0.2);
  const Eigen::Vector3d point_a = pointPosition(d, 3, local_a), point_b = pointPosition(d, 3, local_b);
  const auto spring = [&] { return controller.ocp().contacts().onLink(3); };
  const auto normal = [](const SpringContact& s) -> Eigen::Vector3d { return s.frame_rotation.col(2); };

  // First feedback: the spring is the paper's, built from it unfiltered.
  const ContactFeedback first{3, point_a, Eigen::Vector3d(-8.0, 0.0, 0.0)};
  controller.update(0.0, loop.x, std::vector<ContactFeedback>{first});
  EXPECT_TRUE(normal(spring()).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));

  // 1 ms later the force has turned by 90° to 10 N along −y and the point has moved.
  const ContactFeedback turned{3, point_b, Eigen::Vector3d(0.0, -10.0, 0.0)};
  controller.update(1e-3, loop.x, std::vector<ContactFeedback>{turned});
  const double alpha = 1.0 - std::exp(-1e-3 / tau);
  const Eigen::Vector3d expected = (Eigen::Vector3d(-1, 0, 0) + alpha * (Eigen::Vector3d(0, -1, 0) - Eigen::Vector3d(-1, 0, 0))).normalized();
  const SpringContact s = spring();
  EXPECT_TRUE(normal(s).isApprox(expected, 1e-12)) << normal(s).transpose();
  EXPECT_TRUE(s.stiffness.isApprox(k_env * expected * expected.transpose(), 1e-12));
  EXPECT_TRUE(s.point_in_link.isApprox(local_b, 1e-12));                                   // the point as measured
  EXPECT_TRUE(s.environment_point.isApprox(point_b + expected * (10.0 / k_env), 1e-12));  // |λ̃| as measured
  EXPECT_NEAR(s.force(point_b).norm(), 10.0, 1e-9);

  // Held for 0.2 s = 10 τ_f: m = d_new + e^(−10) (d_old − d_new), 6.4e-5 from the new direction.
  for (int i = 2; i <= 201; ++i) controller.update(1e-3 * i, loop.x, std::vector<ContactFeedback>{turned});
  EXPECT_LT((normal(spring()) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-4);
  EXPECT_GT((normal(spring()) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-6);  // a low-pass, not a switch

  // The contact vanishes for one update; when it comes back it starts from its measurement.
  controller.update(0.202, loop.x, {});
  EXPECT_FALSE(controller.ocp().contacts().isActive(3));
  controller.update(0.203, loop.x, std::vector<ContactFeedback>{first});
  EXPECT_TRUE(normal(spring()).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));

  // The same update held twice at one time (Δt = 0) leaves the filter where it was. A reversal
  // (180°) shrinks m along its line; once ‖m‖ < ½ (after τ_f ln(4/3), 6 updates) the filter restarts
  // from the measurement instead of averaging to nothing.
  controller.update(0.203, loop.x, std::vector<ContactFeedback>{first});
  EXPECT_TRUE(normal(spring()).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  const ContactFeedback reversed{3, point_a, Eigen::Vector3d(8.0, 0.0, 0.0)};
  for (int i = 0; i < 5; ++i) {
    controller.update(0.204 + 1e-3 * i, loop.x, std::vector<ContactFeedback>{reversed});
    EXPECT_TRUE(normal(spring()).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12)) << "update " << i;
  }
  controller.update(0.209, loop.x, std::vector<ContactFeedback>{reversed});
  EXPECT_TRUE(normal(spring()).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));

  // τ_f = 0 is the paper: every estimate as it comes.
  loop.settings.force_direction_time_constant = 0.0;
  Controller paper(loop.model, loop.settings, hold(loop.target));
  paper.update(0.0, loop.x, std::vector<ContactFeedback>{first});
  paper.update(1e-3, loop.x, std::vector<ContactFeedback>{turned});
  EXPECT_TRUE(paper.ocp().contacts().onLink(3).frame_rotation.col(2).isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));
}

TEST(Controller, RejectsABadForceDirectionTimeConstant) {
  Loop loop;
  for (const double bad : {-0.01, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    loop.settings.force_direction_time_constant = bad;
    try {
      Controller controller(loop.model, loop.settings, hold(loop.target));
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("force_direction_time_constant"), std::string::npos) << e.what();
    }
  }
}

// Rigid contacts (ControllerSettings::contact_model, docs/notes/rigid-contacts.md): one-sided springs
// that outlive their feedback by the persistence, and stiffness estimated from the feedback between
// k_env and m_eff (ω_max/Δt)².
TEST_P(ControllerOnEachArm, OneSidedSpringsPersistAfterTheirFeedbackEnds) {
  Loop loop(GetParam());
  loop.settings.contact_model.smoothing_force = 1.0;
  loop.settings.contact_model.persistence = 0.1;
  Controller controller(loop.model, loop.settings, hold(loop.target));
  Data d(*loop.model);
  forwardKinematics(*loop.model, d, loop.x.head(7));
  const ContactFeedback touch{3, pointPosition(d, 3, surfacePointInLink(*loop.model, 3, 0.0)), Eigen::Vector3d(-8.0, 0.0, 0.0)};
  const ContactSet& set = controller.ocp().contacts();
  controller.update(0.0, loop.x, std::vector<ContactFeedback>{touch});
  ASSERT_TRUE(set.isActive(3));
  EXPECT_TRUE(set.onLink(3).oneSided());
  EXPECT_NEAR((set.onLink(3).force(touch.point) - touch.force).norm(), 0.0, 1e-12);
  // No feedback, or one too weak to orient a spring: kept until 0.1 s after the last accepted one.
  const ContactFeedback faint{3, touch.point, Eigen::Vector3d(-0.1, 0.0, 0.0)};
  const Command& weak = controller.update(0.05, loop.x, std::vector<ContactFeedback>{faint});
  EXPECT_EQ(weak.feedback_status[3], ContactFeedbackStatus::BelowForceThreshold);
  EXPECT_TRUE(set.isActive(3));
  controller.update(0.1, loop.x, {});
  EXPECT_TRUE(set.isActive(3));
  EXPECT_EQ(controller.lastCommand().active_contacts, 1);
  controller.update(0.101, loop.x, {});
  EXPECT_FALSE(set.isActive(3));
  // Without persistence (the paper) a link without feedback is free at once.
  loop.settings.contact_model.persistence = 0.0;
  Controller paper(loop.model, loop.settings, hold(loop.target));
  paper.update(0.0, loop.x, std::vector<ContactFeedback>{touch});
  paper.update(1e-3, loop.x, {});
  EXPECT_FALSE(paper.ocp().contacts().isActive(3));
}

// A large force that appears at once where the link stood still the update before is a rigid
// contact: the first spring already has the upper bound m_eff (ω_max/Δt)², m_eff = 1/(nᵀ J M⁻¹ Jᵀ n)
// at x̃ (checked here against a direct solve). Growing force at a fixed configuration keeps it there.
// With the estimate off, k_env.
TEST_P(ControllerOnEachArm, EstimatedStiffnessOfARigidContactIsTheNodesBound) {
  Loop loop(GetParam());
  loop.settings.contact_model.estimate_stiffness = true;
  loop.settings.contact_model.maximum_step_frequency = 1.3;
  Controller controller(loop.model, loop.settings, hold(loop.target));
  const Model& model = *loop.model;
  Data d(model);
  const Eigen::VectorXd q = loop.x.head(7);
  forwardKinematics(model, d, q);
  const Eigen::Vector3d local = surfacePointInLink(model, 3, 0.0), n(-1.0, 0.0, 0.0);
  const Eigen::Vector3d point = pointPosition(d, 3, local);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, 7);
  pointJacobian(d, 3, local, J);
  crba(model, d, q);
  const Eigen::VectorXd b = J.transpose() * n;
  const double effective_mass = 1.0 / b.dot(d.M.ldlt().solve(b));
  const double bound = effective_mass * std::pow(1.3 / loop.settings.ocp.time_step, 2);
  ASSERT_GT(bound, loop.settings.environment_stiffness);
  controller.update(0.0, loop.x, {});
  for (int i = 1; i <= 5; ++i) {
    // 60 N at once, then more: c ≤ (ε²/k_env)/(ε² + 60²/2) = 3.9e-6 m/N, stiffer than the bound.
    controller.update(1e-3 * i, loop.x, std::vector<ContactFeedback>{{3, point, -(56.0 + 4.0 * i) * n}});
    EXPECT_NEAR(controller.ocp().contacts().onLink(3).environment_stiffness, bound, 1e-9 * bound) << "update " << i;
  }
  loop.settings.contact_model.estimate_stiffness = false;
  Controller fixed(loop.model, loop.settings, hold(loop.target));
  fixed.update(0.0, loop.x, std::vector<ContactFeedback>{{3, point, -4.0 * n}});
  EXPECT_EQ(fixed.ocp().contacts().onLink(3).environment_stiffness, loop.settings.environment_stiffness);
}

TEST(Controller, RejectsBadContactModelSettings) {
  const auto rejected = [](const std::function<void(ContactModelSettings&)>& change, const std::string& key) {
    Loop loop;
    change(loop.settings.contact_model);
    try {
      Controller controller(loop.model, loop.settings, hold(loop.target));
      ADD_FAILURE() << "accepted a bad " << key;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  rejected([](ContactModelSettings& c) { c.smoothing_force = -1.0; }, "smoothing_force");
  rejected([](ContactModelSettings& c) { c.persistence = std::nan(""); }, "persistence");
  rejected([](ContactModelSettings& c) { c.persistence = 0.2; }, "one-sided");  // a two-sided spring cannot persist
  rejected([](ContactModelSettings& c) { c.prior_force = 0.0; }, "prior_force");
  rejected([](ContactModelSettings& c) { c.maximum_step_frequency = -2.0; }, "maximum_step_frequency");
  rejected([](ContactModelSettings& c) { c.friction_coefficient = -0.5; }, "friction_coefficient");
  rejected([](ContactModelSettings& c) { c.friction_coefficient = 0.5; }, "one-sided");  // a cone needs λ_n > 0
  rejected([](ContactModelSettings& c) { c.tangential_stiffness_ratio = 0.0; }, "tangential_stiffness_ratio");
  rejected([](ContactModelSettings& c) { c.maximum_stick_ratio = 1.0; }, "maximum_stick_ratio");
  rejected([](ContactModelSettings& c) { c.sliding_speed = std::nan(""); }, "sliding_speed");
}

// Friction at the contact (ContactModelSettings::friction_coefficient): a contact at rest sticks, on
// the link's surface normal, with the prior's cone or the one its force needs; one whose point moves
// along the surface slides; on an edge of the link's shapes the force gives the normal, less its
// kinetic friction where the point slides.
TEST_P(ControllerOnEachArm, FrictionSpringsStickOnTheSurfaceNormalAndSlideWhenThePointMoves) {
  Loop loop(GetParam());
  loop.settings.contact_model.smoothing_force = 1.0;
  loop.settings.contact_model.friction_coefficient = 0.5;
  Controller controller(loop.model, loop.settings, hold(loop.target));
  const Model& model = *loop.model;
  Data d(model);
  forwardKinematics(model, d, loop.x.head(7));
  // On link 3's cylinder (the LWR's: radius 6.5 cm about the link's z), whose outward normal there is
  // the cylinder's x.
  const Eigen::Matrix3d R3 = d.link_placement[3].rotation * model.link(3).collision_shapes.front().placement.rotation;
  const Eigen::Vector3d point = pointPosition(d, 3, surfacePointInLink(model, 3, 0.0));
  const Eigen::Vector3d inward = -R3.col(0), along = R3.col(2);
  const ContactSet& set = controller.ocp().contacts();
  Eigen::VectorXd x = loop.x;
  x.tail(7).setZero();
  const ContactFeedback stuck{3, point, 10.0 * inward + 3.0 * along};  // 30 % of λ_n: inside 0.9 μ = 45 %
  controller.update(0.0, x, std::vector<ContactFeedback>{stuck});
  ASSERT_TRUE(set.isActive(3));
  const SpringContact& spring = set.onLink(3);
  EXPECT_TRUE(spring.frictional());
  EXPECT_FALSE(spring.slides);
  EXPECT_TRUE(spring.normal().isApprox(inward, 1e-12));
  EXPECT_EQ(spring.friction_coefficient, 0.5);
  EXPECT_NEAR((spring.force(point) - stuck.force).norm(), 0.0, 1e-12);
  // A tangential force of 60 % of λ_n is more than the prior's cone holds: μ is raised to 0.6 / 0.9.
  const ContactFeedback gripping{3, point, 10.0 * inward + 6.0 * along};
  controller.update(1e-3, x, std::vector<ContactFeedback>{gripping});
  EXPECT_NEAR(set.onLink(3).friction_coefficient, 0.6 / 0.9, 1e-12);
  EXPECT_NEAR((set.onLink(3).force(point) - gripping.force).norm(), 0.0, 1e-12);
  // Joint 1 turning at 0.1 rad/s moves the point along the surface at ≈ 1 cm/s: it slides.
  x(7) = 0.1;
  controller.update(2e-3, x, std::vector<ContactFeedback>{stuck});
  EXPECT_TRUE(set.onLink(3).slides);
  EXPECT_FALSE(set.onLink(3).frictional());
  EXPECT_TRUE(set.onLink(3).normal().isApprox(inward, 1e-12));
  EXPECT_NEAR((set.onLink(3).force(point) - stuck.force).norm(), 0.0, 1e-12);
  // On the rim of link 7's flange cylinder (the LWR's: radius 4 cm, its face at z = 7.8 cm) the
  // surface normal is no normal: the spring is oriented by λ̃.
  x(7) = 0.0;
  const CollisionShape& flange = model.link(7).collision_shapes.front();
  const Eigen::Vector3d rim_in_link = flange.placement.act(Eigen::Vector3d(flange.radius, 0.0, 0.5 * flange.length));
  const Eigen::Vector3d rim = pointPosition(d, 7, rim_in_link);
  const Eigen::Vector3d pushed =
      -d.link_placement[7].rotation * flange.placement.rotation * Eigen::Vector3d(1.0, 0.0, 1.0).normalized();
  controller.update(3e-3, x, std::vector<ContactFeedback>{{7, rim, 8.0 * pushed}});
  EXPECT_TRUE(set.onLink(7).normal().isApprox(pushed, 1e-12));
  EXPECT_NEAR((set.onLink(7).force(rim) - 8.0 * pushed).norm(), 0.0, 1e-12);
  // The rim sliding (joint 1 at 0.2 rad/s) under kinetic friction against its motion: the normal is λ̃
  // less its part along the motion, the wall's, not λ̃'s direction; a motion of the surface plane
  // leaves the spring's depth unchanged.
  x(7) = 0.2;
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, 7);
  pointJacobian(d, 7, rim_in_link, J);
  const Eigen::Vector3d motion = (J * x.tail(7)).normalized();
  const Eigen::Vector3d wall = pushed - pushed.dot(motion) * motion;  // ⟂ the motion
  const Eigen::Vector3d dragged = 10.0 * wall.normalized() - 4.0 * motion;  // μ = 0.4
  controller.update(4e-3, x, std::vector<ContactFeedback>{{7, rim, dragged}});
  const SpringContact& sliding = set.onLink(7);
  EXPECT_TRUE(sliding.slides);
  EXPECT_TRUE(sliding.normal().isApprox(wall.normalized(), 1e-12)) << sliding.normal().transpose();
  EXPECT_NEAR((sliding.force(rim) - dragged).norm(), 0.0, 1e-12);
  EXPECT_NEAR(sliding.depth(rim + 0.01 * motion), sliding.depth(rim), 1e-15);
  // A force along the motion is no kinetic friction (a push): λ̃'s direction again.
  const Eigen::Vector3d pushed_along = 10.0 * wall.normalized() + 4.0 * motion;
  controller.update(5e-3, x, std::vector<ContactFeedback>{{7, rim, pushed_along}});
  EXPECT_TRUE(set.onLink(7).normal().isApprox(pushed_along.normalized(), 1e-12));
  // With μ₀ = 0 the springs are the normal-only ones of before.
  loop.settings.contact_model.friction_coefficient = 0.0;
  Controller normal_only(loop.model, loop.settings, hold(loop.target));
  normal_only.update(0.0, x, std::vector<ContactFeedback>{stuck});
  EXPECT_FALSE(normal_only.ocp().contacts().onLink(3).frictional());
  EXPECT_FALSE(normal_only.ocp().contacts().onLink(3).slides);
  EXPECT_TRUE(normal_only.ocp().contacts().onLink(3).normal().isApprox(stuck.force.normalized(), 1e-12));
}

TEST_P(ControllerOnEachArm, WithoutContactFeedbackTheOcpHasNoContacts) {
  Loop loop(GetParam());
  loop.settings.use_contact_feedback = false;
  Controller controller(loop.model, loop.settings, hold(loop.target));
  Data d(*loop.model);
  forwardKinematics(*loop.model, d, loop.x.head(7));
  const ContactFeedback f{3, pointPosition(d, 3, surfacePointInLink(*loop.model, 3, 0.0)), Eigen::Vector3d(-8, 0, 0)};
  EXPECT_EQ(controller.update(0.0, loop.x, std::vector<ContactFeedback>{f}).active_contacts, 0);
}

// Allocation counting needs malloc interposed, which a sanitizer build cannot do (tests/CMakeLists.txt).
#ifndef CFMPC_TEST_NO_ALLOCATION_COUNTING
TEST(CountAllocations, SeesHeapAllocations) {
  test::CountAllocations counter;
  auto v = std::make_unique<Eigen::VectorXd>(100);
  EXPECT_GE(counter.count(), 2);  // the object and Eigen's storage
}

// update() after construction allocates nothing, with contacts appearing, moving between links and
// vanishing (0, 1, 2 and 7 contacts), and with faults; with and without the force-direction filter.
TEST_P(ControllerOnEachArm, UpdateAllocatesNothing) {
  Loop loop(GetParam());
  Data d(*loop.model);
  forwardKinematics(*loop.model, d, loop.x.head(7));
  std::vector<std::vector<ContactFeedback>> sets(4);
  const int links[] = {3, 7, 1, 2, 4, 5, 6};
  const int counts[] = {0, 1, 2, 7};
  for (int s = 0; s < 4; ++s)
    for (int i = 0; i < counts[s]; ++i) {
      const int link = links[i];
      const Eigen::Vector3d p = pointPosition(d, link, loop.model->link(link).collision_shapes.front().placement.translation +
                                                            Eigen::Vector3d(0.06, 0, 0));
      sets[static_cast<size_t>(s)].push_back(ContactFeedback{link, p, Eigen::Vector3d(-6.0, 1.0 + i, 2.0)});
    }
  Eigen::VectorXd bad = loop.x;
  bad(0) = std::numeric_limits<double>::infinity();
  Eigen::VectorXd u(7);
  for (const double time_constant : {0.0, 0.02, -1.0, -2.0}) {
    // −1: the rigid-contact model of obstacle.yaml (one-sided, persisting, estimated stiffness);
    // −2: with its friction model as well (stuck springs at rest, sliding ones while the arm moves:
    // the state's velocity alternates below).
    loop.settings.force_direction_time_constant = std::max(0.0, time_constant);
    loop.settings.contact_model.smoothing_force = time_constant < 0.0 ? 1.0 : 0.0;
    loop.settings.contact_model.persistence = time_constant < 0.0 ? 0.3 : 0.0;
    loop.settings.contact_model.estimate_stiffness = time_constant < 0.0;
    loop.settings.contact_model.friction_coefficient = time_constant < -1.5 ? 0.5 : 0.0;
    Eigen::VectorXd moving = loop.x;
    moving(7) = 0.2;
    Controller controller(loop.model, loop.settings, hold(loop.target));
    controller.update(0.0, loop.x, sets[1]);
    long allocations = 0;
    {
      test::CountAllocations counter;
      for (int i = 1; i < 60; ++i) {
        const auto& feedback = sets[static_cast<size_t>(i % 4)];
        const Command& c = controller.update(1e-3 * i, i == 30 ? bad : (i % 3 == 0 ? moving : loop.x), feedback);
        controller.computePolicyTorque(c, loop.x, u);
      }
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << "force_direction_time_constant " << time_constant;
  }
}
#endif  // CFMPC_TEST_NO_ALLOCATION_COUNTING

// The benchmark's MPC protocol (tests/support/mpc_protocol.hpp) with both springs, warm-started as the
// protocol says (the previous solution as it was) and as the scenarios do (moved forward by the
// elapsed 1 ms). The barrier's curvature steps from 0 to 2c at b λ_max and the solution keeps some
// nodes just below it, so a Gauss–Newton model built there sees no barrier and its full step can
// land deep inside; the closer the guess, the rarer that is. Measured: previous solution, 242 of 299
// updates take α = 1 and 54 cut it below 0.1, converged in 1.28 iterations on average; interpolated,
// 135 and 127, converged in 2.04.
// LWR-only: the benchmark problem (docs/benchmark-ocp.md) is the LWR's, and these step counts were measured on it.
struct ProtocolSteps {
  int updates = 0, full_steps = 0, short_steps = 0;
  double iterations = 0.0;
};

ProtocolSteps replayProtocol(int iterations, WarmStart warm_start) {
  ControllerSettings settings = bench::protocolSettings(iterations);
  settings.warm_start = warm_start;
  const bench::Recording recording = bench::recordEpisode(CFMPC_MODEL_DIR "/lwr4plus.urdf", 2, settings);
  Controller controller(recording.model, recording.settings, recording.references);
  ProtocolSteps steps;
  for (size_t k = 0; k < recording.updates.size(); ++k) {
    const bench::RecordedUpdate& in = recording.updates[k];
    const Command& command = controller.update(in.time, in.state, in.feedback);
    EXPECT_EQ(command.torque, in.torque) << "update " << k << " does not replay the recording";
    if (k == 0) continue;  // the cold start
    const BoxFddpResult& result = controller.solver().result();
    ++steps.updates;
    steps.full_steps += result.step_length == 1.0;
    steps.short_steps += result.step_length < 0.1;
    steps.iterations += result.iterations;
  }
  steps.iterations /= steps.updates;
  return steps;
}

TEST(Controller, TwoSpringBenchmarkWarmStartedFromThePreviousSolutionTakesFullSteps) {
  const ProtocolSteps previous = replayProtocol(1, WarmStart::PreviousSolution);
  const ProtocolSteps interpolated = replayProtocol(1, WarmStart::Interpolated);
  EXPECT_GE(previous.full_steps, 3 * previous.updates / 4);
  EXPECT_LE(interpolated.full_steps, previous.updates / 2) << "the interpolated guess got closer: revisit the default";
  const ProtocolSteps converged = replayProtocol(10, WarmStart::PreviousSolution);
  EXPECT_LE(converged.iterations, 1.4);
  RecordProperty("full_steps_previous_solution", previous.full_steps);
  RecordProperty("full_steps_interpolated", interpolated.full_steps);
  RecordProperty("converged_iterations_previous_solution", std::to_string(converged.iterations));
}

INSTANTIATE_TEST_SUITE_P(Arms, ControllerOnEachArm, ::testing::ValuesIn(test::arms()), test::ArmName());

}  // namespace
}  // namespace cfmpc
