#pragma once
// The built-in simulator (§IV): the plant, the static environment, scripted human hands and the
// contact-feedback channel, advanced one control period at a time. It shares only layers 1–2
// (model, dynamics) with the controller; what crosses between them is what crosses on the real
// robot: the state x = (q, v), the torque command, and contact feedback.
//
//   Simulator sim(model, environment, {hand}, settings);
//   sim.reset(q0, v0);
//   for (...) { const PlantStep& s = sim.step(command(s.q, s.v, s.feedback)); }
//
// Built once, it does not allocate in step(); with the same seed it repeats itself exactly.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/sim/contact_feedback_channel.hpp"
#include "cfmpc/sim/contact_material.hpp"
#include "cfmpc/sim/environment.hpp"
#include "cfmpc/sim/human_hand.hpp"
#include "cfmpc/sim/plant.hpp"
#include "cfmpc/sim/plant_settings.hpp"
#include "cfmpc/sim/rigid_body_plant.hpp"
#include "cfmpc/sim/true_contacts.hpp"

namespace cfmpc {

struct SimulatorSettings {
  PlantSettings plant;     // what every plant takes: timing, the model errors, the feedback channel
  JointStops joint_stops;  // the arm integrator's hard stops (rigid_body_plant.hpp)
  // Every contact material must be stable at the plant's sub-step with this margin, on this mass:
  // h ≤ bound(k, d, m) / margin (step_stability.hpp). The default is below the smallest effective
  // mass of any contact on either arm in models/ (rigid_body_plant.hpp); set it for another robot.
  double smallest_effective_mass = 0.05;  // [kg]
  double stability_margin = 2.0;          // [-], ≥ 1
};

class Simulator final : public Plant, private ExternalForces {
 public:
  // Throws std::invalid_argument naming a bad setting, obstacle or hand, in particular a contact
  // too stiff for the sub-step.
  Simulator(const Model& model, Environment environment, std::vector<HumanHand> hands = {},
            const SimulatorSettings& settings = {});

  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
             double time = 0.0) override;
  // One control period under `command` [N m], nv. No allocation.
  const PlantStep& step(const Eigen::Ref<const Eigen::VectorXd>& command) noexcept override;
  const PlantStep& last() const override { return result_; }
  // The model the plant was built from, without the model errors: the controller's.
  const Model& model() const override { return model_; }
  double controlPeriod() const override { return settings_.plant.control_period; }

  const RigidBodyPlant& plant() const { return plant_; }
  const Environment& environment() const { return environment_; }
  const std::vector<HumanHand>& hands() const { return hands_; }
  const TrueContacts& trueContacts() const { return contacts_; }
  const ContactFeedbackChannel& feedbackChannel() const { return channel_; }
  double time() const { return plant_.time(); }

 private:
  PointForces evaluate(double time, const Data& kinematics) noexcept override;
  void publish();
  void anchorHands(double time, const Data& kinematics);  // HumanHand::setRelativeToLink

  SimulatorSettings settings_;
  Model model_;
  RigidBodyPlant plant_;  // the arm with the model errors
  Environment environment_;
  std::vector<HumanHand> hands_;
  TrueContacts contacts_;
  ContactFeedbackChannel channel_;
  PlantStep result_;
  // The contacts evaluated at the end of a period are those of the next period's first sub-step.
  bool contacts_fresh_ = false;
  double contacts_time_ = 0.0;  // [s]
};

// Throws std::invalid_argument, naming `where`, if `material` is not stable at the plant's
// sub-step `sub_step` [s] with settings.stability_margin on settings.smallest_effective_mass
// (step_stability.hpp); the message names the sub-steps per control period it needs.
void checkContactStability(const ContactMaterial& material, const std::string& where, double sub_step,
                           const SimulatorSettings& settings);

}  // namespace cfmpc
