#pragma once
// One control period of a scenario run as the runner saw it, before the plant steps: what the
// controller was given and returned, what goes to the plant, and the plant's state and true
// contacts at the period's start. The log (scenario_log.hpp), the metrics (scenario_metrics.hpp),
// the plots (scenario_plots.hpp) and RunOptions::observer all read it; its pointers are valid for
// the call they are handed to.

#include <Eigen/Core>

#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "cfmpc/mpc/reference_trajectory.hpp"
#include "cfmpc/sim/plant.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

struct PeriodRecord {
  long tick = 0;
  double time = 0.0;                                // [s]
  const Eigen::VectorXd* measured_state = nullptr;  // nq + nv, x̃ = (q, v) the controller was given
  Span<ContactFeedback> feedback;                   // the feedback it was given
  const Command* command = nullptr;                 // the latest update's result (new if `updated`)
  bool updated = false;                             // an update ran in this period
  const Eigen::VectorXd* applied_torque = nullptr;  // nv [N m], what goes to the plant
  const PlantStep* step = nullptr;                  // the plant's state at `time` (true contacts)
  const Eigen::Vector3d* end_effector = nullptr;    // p_ee [m], world, of the controller's end-effector frame at `time`
  const Reference* reference = nullptr;             // the reference at `time`
};

}  // namespace cfmpc
