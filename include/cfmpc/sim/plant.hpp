#pragma once
// What a closed loop drives (paper Fig. 5, the robot's side): a plant that takes a joint-torque
// command, holds it for one control period, and reports what the period produced — the state
// x = (q, v), the torque it really applied, the true contacts per link and the contact feedback
// the controller may see. The scenario layer, its metrics, logs and plots, and the soak test know
// a plant only through this interface; the built-in simulator (simulator.hpp) is one, a MuJoCo
// plant another.
//
//   plant.reset(q0, v0);
//   for (...) { const PlantStep& s = plant.step(command(s.q, s.v, s.feedback)); }
//
// A plant is built (and sized) once; reset() may throw on a bad state, step() never throws and does
// not allocate: a bad command or a failed integration is a PlantStatus. A plant that imitates a
// contact estimator feeds its true contacts through a ContactFeedbackChannel
// (contact_feedback_channel.hpp) and hands on the channel's feedback.

#include <Eigen/Core>

#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/messages/true_contact.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

enum class PlantStatus {
  Ok,
  InvalidCommand,  // the command has the wrong size or is not finite: the state did not advance
  DynamicsFailed,  // the integration failed (M not positive definite, a non-finite state): the state is left as it was
};

// The joint and base side of one control period.
struct PlantReport {
  PlantStatus status = PlantStatus::Ok;
  Eigen::VectorXd applied_torque;                        // nv [N m], the command after clamping to the effort limits
  // nv [N m], what joint torque sensors on the link side read, averaged over the period: the torque
  // the joints pass to the links (applied torque less damping and friction, plus joint-limit stops,
  // less the rotor inertia's share), with no contact force in it.
  Eigen::VectorXd joint_torque;
  // 6 [N; N m], what a force/torque sensor between the mount and the base link reads, averaged over
  // the period like joint_torque: the wrench the robot (base link included) exerts on its mount,
  // force then moment about the base frame's origin, in the base frame (link 0's frame, cfmpc's world
  // frame). At rest without contact the force is m_total g, downwards; in motion the momentum rate
  // and the contacts' wrenches enter (dynamics/base_wrench.hpp). No noise.
  Eigen::Matrix<double, 6, 1> base_wrench = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Array<bool, Eigen::Dynamic, 1> torque_clamped;  // nv, the command exceeded the effort limit
  Eigen::Array<bool, Eigen::Dynamic, 1> beyond_limit;    // nv, past a position limit at some sub-step
  bool any_torque_clamped = false;
  bool any_beyond_limit = false;
};

// What one control period produced; valid until the next step() or reset().
struct PlantStep {
  double time = 0.0;                    // [s], at the end of the period
  PlantStatus status = PlantStatus::Ok;  // the period's (report->status when the report says more)
  Eigen::VectorXd q;                    // nq [rad], the state at `time`
  Eigen::VectorXd v;                    // nv [rad/s]
  Span<TrueContact> contacts;           // the true contacts at `time`, at most one per link
  Span<ContactFeedback> feedback;       // the feedback available at `time` (held between deliveries)
  const PlantReport* report = nullptr;  // the sensors' readings, torque clamping, joint limits; owned by the plant

  // The true contact on `link` at `time`, or nullptr.
  const TrueContact* contactOf(int link) const {
    for (const TrueContact& c : contacts)
      if (c.link == link) return &c;
    return nullptr;
  }
};

class Plant {
 public:
  virtual ~Plant() = default;

  // The robot the plant simulates, as cfmpc models it (its joint order is the command's).
  virtual const Model& model() const = 0;
  // [s]: each step() advances this much.
  virtual double controlPeriod() const = 0;

  // Sets the state (q: nq, v: nv) at `time`; throws std::invalid_argument on a state of the wrong size
  // or not finite. (Overrides repeat the default time, 0.)
  virtual void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                     double time = 0.0) = 0;
  // One control period under `command` [N m], nv. No allocation, no throw.
  virtual const PlantStep& step(const Eigen::Ref<const Eigen::VectorXd>& command) noexcept = 0;
  // The latest step (or the reset state, as a step of status Ok).
  virtual const PlantStep& last() const = 0;
};

}  // namespace cfmpc
