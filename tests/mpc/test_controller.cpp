// The MPC controller in closed loop with a plain forward-dynamics plant: it tracks, it ingests
// feedback as springs, it answers faults with a status and a finite, limited command, and its update
// allocates nothing.

#include <gtest/gtest.h>

#include "benchmark_ocp.hpp"
#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "mpc_protocol.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "support/count_allocations.hpp"

namespace cfmpc {
namespace {

std::shared_ptr<const Model> lwr() {
  static const auto model = std::make_shared<const Model>(loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf"));
  return model;
}

Eigen::Vector3d flangePosition(const Model& model, const Eigen::VectorXd& q) {
  Data d(model);
  forwardKinematics(model, d, q);
  return framePlacement(model, d, model.frameIndex("lwr_flange")).translation;
}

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

struct Loop {
  Loop() : model(lwr()), plant(*model), x(benchmark_ocp::initialState()) {
    target = flangePosition(*model, x.head(7)) + Eigen::Vector3d(0.06, 0.06, -0.05);
    settings.ocp = benchmark_ocp::settings();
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

TEST(Controller, TracksATargetInClosedLoop) {
  Loop loop;
  for (int i = 0; i < 1000; ++i) {
    const Command& c = loop.controller->update(1e-3 * i, loop.x, {});
    ASSERT_EQ(c.status, ControllerStatus::Ok) << "update " << i;
    ASSERT_TRUE((c.torque.array().abs() <= loop.model->effortLimit().array()).all());
    plantStep(*loop.model, loop.plant, loop.x, c.torque);
  }
  // The benchmark OCP's target 9.8 cm away is reached to well under a millimetre within a second.
  EXPECT_LT((flangePosition(*loop.model, loop.x.head(7)) - loop.target).norm(), 1e-3);
}

TEST(Controller, NonFiniteStateGivesGravityCompensationThenRecovers) {
  Loop loop;
  loop.controller->update(0.0, loop.x, {});
  Eigen::VectorXd bad = loop.x;
  bad(9) = std::numeric_limits<double>::quiet_NaN();
  const Command& c = loop.controller->update(1e-3, bad, {});
  EXPECT_EQ(c.status, ControllerStatus::NonFiniteState);
  Data d(*loop.model);
  const Eigen::VectorXd g = gravityTorque(*loop.model, d, loop.x.head(7));
  EXPECT_TRUE(c.torque.isApprox(g.cwiseMax(-loop.model->effortLimit()).cwiseMin(loop.model->effortLimit())));
  EXPECT_TRUE(c.feedback_gain.isZero(0.0));
  EXPECT_EQ(loop.controller->update(2e-3, loop.x, {}).status, ControllerStatus::Ok);
}

TEST(Controller, FeedbackBecomesSpringsAndBadFeedbackIsRejected) {
  Loop loop;
  Data d(*loop.model);
  forwardKinematics(*loop.model, d, loop.x.head(7));
  const Eigen::Vector3d on_link3 = pointPosition(d, 3, Eigen::Vector3d(0.065, 0.0, 0.1));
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
              ContactFeedback{6, pointPosition(d, 6, Eigen::Vector3d(0.07, 0, 0)), Eigen::Vector3d(1e4, 0, 0)}};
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

TEST(Controller, WithoutContactFeedbackTheOcpHasNoContacts) {
  Loop loop;
  loop.settings.use_contact_feedback = false;
  Controller controller(loop.model, loop.settings, hold(loop.target));
  Data d(*loop.model);
  forwardKinematics(*loop.model, d, loop.x.head(7));
  const ContactFeedback f{3, pointPosition(d, 3, Eigen::Vector3d(0.065, 0, 0.1)), Eigen::Vector3d(-8, 0, 0)};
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
// vanishing (0, 1, 2 and 7 contacts), and with faults.
TEST(Controller, UpdateAllocatesNothing) {
  Loop loop;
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
      sets[static_cast<size_t>(s)].push_back(ContactFeedback{link, p, Eigen::Vector3d(-6.0, 1.0, 2.0)});
    }
  Eigen::VectorXd bad = loop.x;
  bad(0) = std::numeric_limits<double>::infinity();
  Eigen::VectorXd u(7);
  loop.controller->update(0.0, loop.x, sets[1]);
  long allocations = 0;
  {
    test::CountAllocations counter;
    for (int i = 1; i < 60; ++i) {
      const auto& feedback = sets[static_cast<size_t>(i % 4)];
      const Command& c = loop.controller->update(1e-3 * i, i == 30 ? bad : loop.x, feedback);
      loop.controller->feedbackPolicy(c, loop.x, u);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
}
#endif  // CFMPC_TEST_NO_ALLOCATION_COUNTING

// The benchmark's MPC protocol (benchmarks/mpc_protocol.hpp) with both springs, warm-started as the
// protocol says (the previous solution as it was) and as the scenarios do (moved forward by the
// elapsed 1 ms). The barrier's curvature steps from 0 to 2c at b λ_max and the solution keeps some
// nodes just below it, so a Gauss–Newton model built there sees no barrier and its full step can
// land deep inside; the closer the guess, the rarer that is. Measured: previous solution, 242 of 299
// updates take α = 1 and 54 cut it below 0.1, converged in 1.28 iterations on average; interpolated,
// 135 and 127, converged in 2.04.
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

}  // namespace
}  // namespace cfmpc
