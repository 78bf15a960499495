#pragma once
// What every plant is built with, whichever engine integrates it: the control period the command
// is held over, the integration sub-steps within it, the errors of the real arm that only the plant
// knows, and the contact feedback it hands on. The built-in simulator (simulator.hpp) and the MuJoCo
// plant (mujoco/mujoco_plant_settings.hpp) each add only what is their engine's own.

#include <string>

#include "cfmpc/model/model.hpp"
#include "cfmpc/sim/contact_feedback_channel.hpp"
#include "cfmpc/sim/model_errors.hpp"

namespace cfmpc {

struct PlantSettings {
  static constexpr int kMaximumSubSteps = 1000;

  double control_period = 1e-3;  // [s], each step() holds the command over it (the paper's 1 kHz, §IV)
  int sub_steps = 10;            // integration steps per control period, 1..kMaximumSubSteps
  ModelErrors model_errors;      // the real arm's, unknown to the controller
  ContactFeedbackChannelSettings feedback;  // its update_period is taken to be control_period

  double subStep() const { return control_period / sub_steps; }  // [s]
  // The feedback channel's settings, updated once per control period.
  ContactFeedbackChannelSettings channelSettings() const {
    ContactFeedbackChannelSettings settings = feedback;
    settings.update_period = control_period;
    return settings;
  }
  // Throws std::invalid_argument naming `where`, the field and the bad value: a control period not
  // finite and > 0, sub-steps outside 1..kMaximumSubSteps, bad model errors (ModelErrors::validate).
  void validate(const Model& model, const std::string& where) const;
};

}  // namespace cfmpc
