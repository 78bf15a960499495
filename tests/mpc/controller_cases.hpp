#pragma once
// Inputs shared by the controller's tests: an arm (tests/support/arms.hpp) at its test posture under
// the benchmark OCP's settings, a reference whose segments switch while the tests run and that can be made to read
// NaN, points on the links' collision surfaces, and a scripted sequence of updates in which
// contacts (0, 1, 2 and 7) appear, move to another point, move to another link and vanish, mixed
// with faults. Test glue only: it allocates freely; the tests measure Controller::update alone.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "support/arms.hpp"
#include "support/benchmark_ocp.hpp"

namespace cfmpc::test {

inline Eigen::Vector3d flangePosition(const Model& model, const Eigen::VectorXd& q) {
  Data d(model);
  forwardKinematics(model, d, q);
  return framePlacement(model, d, model.tipFrameIndex()).translation;
}

// The benchmark OCP's settings (tests/support/benchmark_ocp.hpp) on `arm`: its flange as the end effector.
inline ContactOcpSettings ocpSettings(const Arm& arm) {
  ContactOcpSettings s = benchmark_ocp::settings();
  s.end_effector_frame = arm.end_effector_frame;
  return s;
}

// The arm at rest at its test posture: x = (q, 0), 2n.
inline Eigen::VectorXd restState(const Arm& arm) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(14);
  x.head(7) = arm.posture;
  return x;
}

// A point on the surface of the link's first collision shape (a sphere or a cylinder about its z),
// at angle `angle` about the shape's z axis and height `height` (a fraction of the cylinder's
// half-length, ignored for a sphere), in the link frame.
inline Eigen::Vector3d surfacePointInLink(const Model& model, int link, double angle, double height = 0.0) {
  const CollisionShape& shape = model.link(link).collision_shapes.front();
  const double z = shape.type == ShapeType::Cylinder ? 0.5 * shape.length * height : 0.0;
  return shape.placement.act(Eigen::Vector3d(shape.radius * std::cos(angle), shape.radius * std::sin(angle), z));
}

// A reference that reads a piecewise one, or a fault in a time window: PiecewiseTrajectory rejects
// non-finite values at construction, a planner or a corrupted message does not ask first.
class FaultyReference : public ReferenceTrajectory {
 public:
  enum class Fault { None, NaNPosition, InfForce, NaNOrientation, NotARotation, FarPosition };
  explicit FaultyReference(std::vector<PiecewiseTrajectory::Segment> segments) : inner_(std::move(segments)) {}

  Reference at(double t) const override {
    Reference r = inner_.at(t);
    if (t < fault_start || t >= fault_end) return r;
    switch (fault) {
      case Fault::None: break;
      case Fault::NaNPosition: r.position.y() = std::numeric_limits<double>::quiet_NaN(); break;
      case Fault::InfForce: r.contact_force.x() = -std::numeric_limits<double>::infinity(); break;
      case Fault::NaNOrientation: r.orientation(1, 2) = std::numeric_limits<double>::quiet_NaN(); break;
      case Fault::NotARotation: r.orientation *= 2.0; break;
      case Fault::FarPosition: r.position.x() += 10.0; break;  // 10 m: out of reach
    }
    return r;
  }

  Fault fault = Fault::None;
  double fault_start = 0.0, fault_end = 0.0;  // [s], the window [start, end) that reads `fault`

 private:
  PiecewiseTrajectory inner_;
};

// Hold, line 9.8 cm to the benchmark target, a circle about it, hold: 1 ms updates cross a segment
// boundary every few tens of updates, and the 125 ms horizon always spans at least one.
inline std::vector<PiecewiseTrajectory::Segment> switchingSegments(const Eigen::Vector3d& start, const Eigen::Vector3d& target) {
  using S = PiecewiseTrajectory::Segment;
  S hold;
  hold.kind = PiecewiseTrajectory::Kind::Hold;
  hold.from = start;
  hold.end = 0.03;
  S line;
  line.kind = PiecewiseTrajectory::Kind::Line;
  line.start = 0.03;
  line.end = 0.07;
  line.from = start;
  line.to = target;
  S circle;
  circle.kind = PiecewiseTrajectory::Kind::Circle;
  circle.start = 0.07;
  circle.end = 0.12;
  circle.center = target - Eigen::Vector3d(0.0, 0.0, 0.02);
  circle.radius = 0.02;
  circle.phase = 0.5 * M_PI;  // starts at the target
  circle.contact_force = Eigen::Vector3d(-5.0, 0.0, 0.0);
  S last = hold;
  last.start = 0.12;
  last.end = 10.0;
  last.from = target;
  return {hold, line, circle, last};
}

// The controller of the tests on `arm`: the benchmark OCP (barrier on links 1..7 at 15 N), one solver
// iteration per update as in the scenarios, the switching reference, from the arm's posture at rest.
struct ControllerRig {
  explicit ControllerRig(const Arm& arm = lwr4plus(), int max_iterations = 1)
      : model(arm.model()), plant(*model), x(restState(arm)) {
    start = flangePosition(*model, x.head(7));
    target = start + Eigen::Vector3d(0.06, 0.06, -0.05);
    settings.ocp = ocpSettings(arm);
    settings.solver.max_iterations = max_iterations;
    reference = std::make_shared<FaultyReference>(switchingSegments(start, target));
    controller = std::make_unique<Controller>(model, settings, reference);
    kinematics = std::make_unique<Data>(*model);
  }

  // 1 ms of the plant under a constant torque: semi-implicit Euler at 0.25 ms. False if the
  // dynamics fail.
  bool plantStep(const Eigen::VectorXd& u) {
    const int n = model->nq();
    for (int k = 0; k < 4; ++k) {
      if (!forwardDynamics(*model, plant, x.head(n), x.tail(n), u)) return false;
      x.tail(n) += 2.5e-4 * plant.ddq;
      x.head(n) += 2.5e-4 * x.tail(n);
    }
    return true;
  }

  // Feedback on `link` at a surface point given as in surfacePointInLink, at the configuration x,
  // pushing the link inwards with `magnitude` newtons.
  ContactFeedback feedbackOn(int link, double angle, double height, double magnitude) {
    forwardKinematics(*model, *kinematics, x.head(model->nq()));
    const Eigen::Vector3d local = surfacePointInLink(*model, link, angle, height);
    const CollisionShape& shape = model->link(link).collision_shapes.front();
    const Eigen::Vector3d outward_local = shape.placement.rotation * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
    const Transform& placement = kinematics->link_placement[static_cast<size_t>(link)];
    return ContactFeedback{link, placement.act(local), -magnitude * (placement.rotation * outward_local)};
  }

  bool withinLimits(const Eigen::VectorXd& torque) const {
    return torque.allFinite() && (torque.array().abs() <= model->effortLimit().array()).all();
  }

  std::shared_ptr<const Model> model;
  Data plant;
  Eigen::VectorXd x;  // 2n, the plant's state
  Eigen::Vector3d start, target;
  ControllerSettings settings;
  std::shared_ptr<FaultyReference> reference;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<Data> kinematics;  // for placing feedback points
};

// One update of the scripted sequence: what the controller is given and what it must answer.
struct ScriptedUpdate {
  std::string what;
  Eigen::VectorXd state;                  // 2n, measured
  std::vector<ContactFeedback> feedback;
  int expected_contacts = -1;             // active springs expected after the update; −1: not checked
  ControllerStatus expected_status = ControllerStatus::Ok;
};

// The step of the script at update i (1 ms apart), built at the rig's current plant state: blocks
// of 6 updates with 0 contacts, 1 on link 3, the same link at another point, link 5 instead, links
// 3 and 7, all seven links, none, then faults (NaN force, an unknown link, a NaN and an Inf state,
// a reference reading NaN), and good updates again. The reference switches segments at 30, 70 and
// 120 ms. Updates past the script repeat it.
inline ScriptedUpdate scriptedUpdate(ControllerRig& rig, int i) {
  ScriptedUpdate u;
  u.state = rig.x;
  const int block = (i / 6) % 14;
  const double t = 1e-3 * i;
  rig.reference->fault = FaultyReference::Fault::None;
  switch (block) {
    case 0: u.what = "no contact"; u.expected_contacts = 0; break;
    case 1:
      u.what = "contact appears on link 3";
      u.feedback = {rig.feedbackOn(3, 0.0, 0.2, 6.0)};
      u.expected_contacts = 1;
      break;
    case 2:
      u.what = "contact moves to another point of link 3";
      u.feedback = {rig.feedbackOn(3, 1.5, -0.5, 8.0)};
      u.expected_contacts = 1;
      break;
    case 3:
      u.what = "contact moves to link 5";
      u.feedback = {rig.feedbackOn(5, 0.7, 0.0, 7.0)};
      u.expected_contacts = 1;
      break;
    case 4:
      u.what = "two contacts, links 3 and 7";
      u.feedback = {rig.feedbackOn(3, 0.0, 0.2, 6.0), rig.feedbackOn(7, 3.0, 0.0, 10.0)};
      u.expected_contacts = 2;
      break;
    case 5:
      u.what = "seven contacts";
      for (int link = 1; link <= 7; ++link) u.feedback.push_back(rig.feedbackOn(link, 0.9 * link, 0.0, 3.0 + link));
      u.expected_contacts = 7;
      break;
    case 6: u.what = "contacts vanish"; u.expected_contacts = 0; break;
    case 7:
      u.what = "NaN force on link 4 beside good feedback on link 2";
      u.feedback = {rig.feedbackOn(2, 0.3, 0.0, 6.0), rig.feedbackOn(4, 0.3, 0.0, 6.0)};
      u.feedback[1].force.y() = std::numeric_limits<double>::quiet_NaN();
      u.expected_contacts = 1;
      u.expected_status = ControllerStatus::FeedbackRejected;
      break;
    case 8:
      u.what = "feedback for links 0 and 8";
      u.feedback = {rig.feedbackOn(2, 0.3, 0.0, 6.0), rig.feedbackOn(2, 0.3, 0.0, 6.0)};
      u.feedback[0].link = 0;
      u.feedback[1].link = 8;
      u.expected_contacts = 0;
      u.expected_status = ControllerStatus::FeedbackRejected;
      break;
    case 9:
      u.what = i % 2 ? "NaN joint velocity" : "Inf joint position";
      if (i % 2) u.state(9) = std::numeric_limits<double>::quiet_NaN();
      else u.state(2) = std::numeric_limits<double>::infinity();
      u.feedback = {rig.feedbackOn(3, 0.0, 0.2, 6.0)};
      u.expected_status = ControllerStatus::NonFiniteState;
      break;
    case 10:
      u.what = "reference reads NaN inside the horizon";
      rig.reference->fault = FaultyReference::Fault::NaNPosition;
      rig.reference->fault_start = t + 0.04;  // node 2 of 5, at t + 50 ms
      rig.reference->fault_end = t + 0.06;
      u.expected_status = ControllerStatus::InvalidReference;
      break;
    default:
      u.what = "good updates after the faults";
      u.feedback = {rig.feedbackOn(6, 0.0, 0.0, 5.0)};
      u.expected_contacts = 1;
      break;
  }
  return u;
}

constexpr int kScriptedUpdates = 6 * 14 + 6 * 14;  // the script twice: the second pass sees warm state

}  // namespace cfmpc::test
