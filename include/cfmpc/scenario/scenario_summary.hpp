#pragma once
// The figures of one scenario run (paper §IV): the largest true contact force on the body, the
// first contact and what followed it, per phase the end-effector position and contact-force RMSEs
// and the largest force of the human, and the controller's update statistics. ScenarioMetrics
// (scenario_metrics.hpp) accumulates them; toJson is summary.json, toText the runner's printout.

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace cfmpc {

struct PhaseSummary {
  std::string name;
  double start = 0.0, end = 0.0;  // [s]
  int samples = 0;                // control periods in the window
  double position_rmse_cm = std::numeric_limits<double>::quiet_NaN();   // see ScenarioPhase
  double force_rmse_N = std::numeric_limits<double>::quiet_NaN();       // NaN: no force_link
  double max_human_force_N = std::numeric_limits<double>::quiet_NaN();  // NaN: no human_link
};

// The first true contact on a body link and what followed on that link. The first 50 ms are the
// impact, which no controller can know in advance; after them the contact force is the
// controller's doing, and a contact that has lasted 0.5 s should not be lost again.
struct ContactOnsetSummary {
  static constexpr double kImpactWindow = 0.05;  // [s]
  static constexpr double kSettledAfter = 0.5;   // [s]
  int link = 0;                                  // 0: no body contact
  double time_s = std::numeric_limits<double>::quiet_NaN();
  double approach_speed_m_s = std::numeric_limits<double>::quiet_NaN();  // δ̇ of the contact point at the touch
  double impact_peak_N = 0.0;       // largest ‖λ‖ on the link within kImpactWindow of the touch
  double max_after_impact_N = 0.0;  // largest ‖λ‖ on the link after it
  int contacts_made = 0;            // how often the link came into contact (1: it never let go)
  double settled_time_s = std::numeric_limits<double>::quiet_NaN();  // when a contact had first lasted kSettledAfter
  int losses_after_settling = 0;    // contacts of the link ended after settled_time_s
};

struct ScenarioSummary {
  std::string name;
  bool contact_feedback = true;
  std::string update_mode;
  std::string plant;  // the engine: builtin or mujoco
  double duration = 0.0;  // [s] simulated
  // The largest ‖λ‖ of a true contact on one of the scenario's body_links, over all control periods.
  double max_contact_force_N = 0.0;
  int max_contact_force_link = 0;  // 0: no contact
  double max_contact_force_time_s = std::numeric_limits<double>::quiet_NaN();
  double first_contact_time_s = std::numeric_limits<double>::quiet_NaN();  // first true contact on a body link
  ContactOnsetSummary onset;
  std::vector<PhaseSummary> phases;
  int updates = 0;
  double solve_time_median_ms = 0.0, solve_time_max_ms = 0.0;
  double iterations_mean = 0.0;
  std::vector<std::pair<std::string, int>> status_counts;  // ControllerStatus name → updates
  int torque_clamped_periods = 0;  // control periods in which the plant clamped the command
  bool plant_failed = false;       // the plant rejected a command or its dynamics failed: the run stopped

  // The phase of that name, or nullptr.
  const PhaseSummary* phase(const std::string& name) const;
};

// summary.json: every field, non-finite numbers as null.
std::string toJson(const ScenarioSummary& summary);
// The figures as a few readable lines.
std::string toText(const ScenarioSummary& summary);

}  // namespace cfmpc
