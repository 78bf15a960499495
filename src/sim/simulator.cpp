// See cfmpc/sim/simulator.hpp.

#include "cfmpc/sim/simulator.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "cfmpc/sim/step_stability.hpp"

namespace cfmpc {
void checkContactStability(const ContactMaterial& material, const std::string& where, double sub_step,
                           const SimulatorSettings& settings) {
  if (material.engine_default)
    throw std::invalid_argument(where + ": its material is the engine's own rigid contact (stiffness: mujoco_default), "
                                "which only the MuJoCo plant has; the built-in plant needs a stiffness in N/m");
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

Simulator::Simulator(const Model& model, Environment environment, std::vector<HumanHand> hands,
                     const SimulatorSettings& settings)
    : settings_(settings),
      model_(model),
      plant_(model, settings.plant, settings.joint_stops),
      environment_(std::move(environment)),
      hands_(std::move(hands)),
      contacts_(model, environment_.size() + static_cast<int>(hands_.size())),
      channel_(model, settings.plant.channelSettings()) {
  if (!(std::isfinite(settings_.smallest_effective_mass) && settings_.smallest_effective_mass > 0.0))
    throw std::invalid_argument("SimulatorSettings: smallest_effective_mass = " +
                                std::to_string(settings_.smallest_effective_mass) + ", expected finite and > 0 kg");
  if (!(std::isfinite(settings_.stability_margin) && settings_.stability_margin >= 1.0))
    throw std::invalid_argument("SimulatorSettings: stability_margin = " + std::to_string(settings_.stability_margin) +
                                ", expected finite and >= 1");
  for (const Obstacle& o : environment_.obstacles())
    checkContactStability(o.material, "obstacle '" + o.name + "'", plant_.subStep(), settings_);
  for (size_t h = 0; h < hands_.size(); ++h) {
    if (hands_[h].link() >= model.numLinks())
      throw std::invalid_argument("human hand " + std::to_string(h) + ": link = " + std::to_string(hands_[h].link()) +
                                  ", expected 1.." + std::to_string(model.numLinks() - 1));
    checkContactStability(hands_[h].material(), "human hand " + std::to_string(h), plant_.subStep(), settings_);
  }
  result_.q = Eigen::VectorXd::Zero(model.nq());
  result_.v = Eigen::VectorXd::Zero(model.nv());
  reset(result_.q, result_.v, 0.0);
}

void Simulator::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                      double time) {
  plant_.reset(q, v, time);
  for (HumanHand& hand : hands_) hand.clearAnchor();
  anchorHands(time, plant_.data());
  contacts_.clearStickPoints();
  contacts_.evaluate(plant_.model(), plant_.data(), environment_, hands_, time, plant_.subStep());
  contacts_fresh_ = true;
  contacts_time_ = time;
  channel_.reset(time);
  channel_.update(time, contacts_.active(), JointSensing{plant_.q(), plant_.v(), plant_.report().joint_torque, &plant_.report().base_wrench});
  result_.status = PlantStatus::Ok;
  publish();
}

void Simulator::anchorHands(double time, const Data& kinematics) {
  for (HumanHand& hand : hands_)
    if (hand.needsAnchor(time)) hand.anchor(kinematics.link_placement[static_cast<size_t>(hand.link())]);
}

PointForces Simulator::evaluate(double time, const Data& kinematics) noexcept {
  anchorHands(time, kinematics);
  if (!(contacts_fresh_ && time == contacts_time_))
    contacts_.evaluate(plant_.model(), kinematics, environment_, hands_, time, plant_.subStep());
  contacts_fresh_ = false;
  return contacts_.pointForces();
}

const PlantStep& Simulator::step(const Eigen::Ref<const Eigen::VectorXd>& command) noexcept {
  const PlantReport& report = plant_.step(command, this);
  result_.status = report.status;
  anchorHands(plant_.time(), plant_.data());
  contacts_.evaluate(plant_.model(), plant_.data(), environment_, hands_, plant_.time(), plant_.subStep());
  contacts_fresh_ = true;
  contacts_time_ = plant_.time();
  channel_.update(plant_.time(), contacts_.active(), JointSensing{plant_.q(), plant_.v(), report.joint_torque, &report.base_wrench});
  publish();
  return result_;
}

void Simulator::publish() {
  result_.time = plant_.time();
  result_.q = plant_.q();
  result_.v = plant_.v();
  result_.contacts = contacts_.active();
  result_.feedback = channel_.feedback();
  result_.report = &plant_.report();
}

}  // namespace cfmpc
