#pragma once
// The built-in simulator (§IV): the plant, the static environment, scripted human hands and the
// contact-feedback channel, advanced one control period at a time. It shares only layers 1–2
// (model, dynamics) with the controller; what crosses between them is what crosses on the real
// robot: the state x = (q, v), the torque command, and contact feedback.
//
//   Simulator sim(model, environment, {hand}, settings);
//   sim.reset(q0, v0);
//   for (...) { const SimulatorStep& s = sim.step(command(s.q, s.v, s.feedback)); }
//
// Built once, it does not allocate in step(); with the same seed it repeats itself exactly.

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfmpc/model/model.hpp"
#include "cfmpc/ocp/contact_feedback.hpp"
#include "cfmpc/sim/contact_feedback_channel.hpp"
#include "cfmpc/sim/environment.hpp"
#include "cfmpc/sim/human_hand.hpp"
#include "cfmpc/sim/plant.hpp"
#include "cfmpc/sim/step_stability.hpp"
#include "cfmpc/sim/true_contact.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

struct SimulatorSettings {
  PlantSettings plant;
  ContactFeedbackChannelSettings feedback;  // its update_period is set to plant.control_period
  // Every contact material must be stable at the plant's sub-step with this margin, on this mass:
  // h ≤ bound(k, d, m) / margin (step_stability.hpp). 0.05 kg is below the smallest effective
  // mass of any contact on the LWR, 0.076 kg (plant.hpp); set it for another robot.
  double smallest_effective_mass = 0.05;  // [kg]
  double stability_margin = 2.0;          // [-], ≥ 1
};

// What one control period produced; valid until the next step().
struct SimulatorStep {
  double time = 0.0;                    // [s], at the end of the period
  PlantStatus status = PlantStatus::Ok;
  Eigen::VectorXd q, v;                 // n [rad], n [rad/s]: the state at `time`
  Span<TrueContact> contacts;           // the true contacts at `time`, one per link in contact
  Span<ContactFeedback> feedback;       // the feedback available at `time` (held between deliveries)
  const PlantReport* plant = nullptr;   // torque clamping, joint limits
};

class Simulator final : private ExternalForces {
 public:
  // Throws std::invalid_argument naming a bad setting, obstacle or hand, in particular a contact
  // too stiff for the sub-step.
  Simulator(const Model& model, Environment environment, std::vector<HumanHand> hands = {},
            const SimulatorSettings& settings = {});

  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, double time = 0.0);
  // One control period under `command` [N m], n. No allocation.
  const SimulatorStep& step(const Eigen::Ref<const Eigen::VectorXd>& command);

  const Model& model() const { return plant_.model(); }
  const Plant& plant() const { return plant_; }
  const Environment& environment() const { return environment_; }
  const std::vector<HumanHand>& hands() const { return hands_; }
  const TrueContacts& trueContacts() const { return contacts_; }
  const ContactFeedbackChannel& feedbackChannel() const { return channel_; }
  const SimulatorStep& last() const { return result_; }
  double time() const { return plant_.time(); }

 private:
  PointForces evaluate(double time, const Data& kinematics) override;
  void publish();
  void anchorHands(double time, const Data& kinematics);  // HumanHand::setRelativeToLink

  SimulatorSettings settings_;
  Plant plant_;
  Environment environment_;
  std::vector<HumanHand> hands_;
  TrueContacts contacts_;
  ContactFeedbackChannel channel_;
  SimulatorStep result_;
  // The contacts evaluated at the end of a period are those of the next period's first sub-step.
  bool contacts_fresh_ = false;
  double contacts_time_ = 0.0;  // [s]
};

namespace detail {

inline ContactFeedbackChannelSettings channelSettingsFor(const SimulatorSettings& settings) {
  ContactFeedbackChannelSettings s = settings.feedback;
  s.update_period = settings.plant.control_period;
  return s;
}

inline void checkContactStability(const ContactMaterial& material, const std::string& where, double sub_step,
                                  const SimulatorSettings& settings) {
  const double bound = semiImplicitEulerStepBound(material.stiffness, material.damping, settings.smallest_effective_mass);
  if (sub_step > bound / settings.stability_margin) {
    const double period = settings.plant.control_period;
    const double needed = std::ceil(period * settings.stability_margin / bound);
    const auto g = [](double v) {
      char text[32];
      std::snprintf(text, sizeof text, "%g", v);
      return std::string(text);
    };
    throw std::invalid_argument(where + ": stiffness " + g(material.stiffness) + " N/m with damping " + g(material.damping) +
                                " N s/m is stable on " + g(settings.smallest_effective_mass) +
                                " kg only for sub-steps up to " + g(bound * 1e3) + " ms; the plant's sub-step " +
                                g(sub_step * 1e3) + " ms exceeds that over the margin " + g(settings.stability_margin) +
                                ": raise the plant's sub-steps per control period (PlantSettings::sub_steps, plant.sub_steps "
                                "in a scenario) to at least " + g(needed) + ", or soften the contact");
  }
}

}  // namespace detail

inline Simulator::Simulator(const Model& model, Environment environment, std::vector<HumanHand> hands,
                            const SimulatorSettings& settings)
    : settings_(settings),
      plant_(model, settings.plant),
      environment_(std::move(environment)),
      hands_(std::move(hands)),
      contacts_(model),
      channel_(model.nq(), detail::channelSettingsFor(settings)) {
  if (!(std::isfinite(settings_.smallest_effective_mass) && settings_.smallest_effective_mass > 0.0))
    throw std::invalid_argument("SimulatorSettings: smallest_effective_mass = " +
                                std::to_string(settings_.smallest_effective_mass) + ", expected finite and > 0 kg");
  if (!(std::isfinite(settings_.stability_margin) && settings_.stability_margin >= 1.0))
    throw std::invalid_argument("SimulatorSettings: stability_margin = " + std::to_string(settings_.stability_margin) +
                                ", expected finite and >= 1");
  for (const Obstacle& o : environment_.obstacles())
    detail::checkContactStability(o.material, "obstacle '" + o.name + "'", plant_.subStep(), settings_);
  for (size_t h = 0; h < hands_.size(); ++h) {
    if (hands_[h].link() > model.nq())
      throw std::invalid_argument("human hand " + std::to_string(h) + ": link = " + std::to_string(hands_[h].link()) +
                                  ", expected 1.." + std::to_string(model.nq()));
    detail::checkContactStability(hands_[h].material(), "human hand " + std::to_string(h), plant_.subStep(), settings_);
  }
  result_.q = Eigen::VectorXd::Zero(model.nq());
  result_.v = Eigen::VectorXd::Zero(model.nq());
  reset(result_.q, result_.v, 0.0);
}

inline void Simulator::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                             double time) {
  plant_.reset(q, v, time);
  for (HumanHand& hand : hands_) hand.clearAnchor();
  anchorHands(time, plant_.data());
  contacts_.evaluate(plant_.model(), plant_.data(), environment_, hands_, time, plant_.subStep());
  contacts_fresh_ = true;
  contacts_time_ = time;
  channel_.reset(time);
  channel_.update(time, contacts_.active());
  result_.status = PlantStatus::Ok;
  publish();
}

inline void Simulator::anchorHands(double time, const Data& kinematics) {
  for (HumanHand& hand : hands_)
    if (hand.needsAnchor(time)) hand.anchor(kinematics.link_placement[static_cast<size_t>(hand.link())]);
}

inline PointForces Simulator::evaluate(double time, const Data& kinematics) {
  anchorHands(time, kinematics);
  if (!(contacts_fresh_ && time == contacts_time_))
    contacts_.evaluate(plant_.model(), kinematics, environment_, hands_, time, plant_.subStep());
  contacts_fresh_ = false;
  return contacts_.pointForces();
}

inline const SimulatorStep& Simulator::step(const Eigen::Ref<const Eigen::VectorXd>& command) {
  const PlantReport& report = plant_.step(command, this);
  result_.status = report.status;
  anchorHands(plant_.time(), plant_.data());
  contacts_.evaluate(plant_.model(), plant_.data(), environment_, hands_, plant_.time(), plant_.subStep());
  contacts_fresh_ = true;
  contacts_time_ = plant_.time();
  channel_.update(plant_.time(), contacts_.active());
  publish();
  return result_;
}

inline void Simulator::publish() {
  result_.time = plant_.time();
  result_.q = plant_.q();
  result_.v = plant_.v();
  result_.contacts = contacts_.active();
  result_.feedback = channel_.feedback();
  result_.plant = &plant_.report();
}

}  // namespace cfmpc
