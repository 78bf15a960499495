#pragma once
// The figures of one scenario run (paper §IV): the largest true contact force on the body, the
// first contact and what followed it, per phase the end-effector position and contact-force RMSEs
// and the largest force of the human, and the controller's update statistics. ScenarioMetrics
// (scenario_metrics.hpp) accumulates them; toJson is summary.json, toText the runner's printout.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "cfmpc/estimation/gravity_parameter_estimator.hpp"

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

// The contact feedback the controller was given against the true contacts (of every link), the
// figures MCP-EP reports: per contact case — control periods with one true contact, with
// two — the RMSE of the point and of the force over the contact-periods whose link the feedback
// named; how long after a link came into contact its feedback first named it; and feedback on links
// with no true contact.
struct FeedbackCaseSummary {
  int periods = 0;   // control periods with this many true contacts
  int matched = 0;   // of their contact-periods, those the feedback named the link of
  int missed = 0;    // and those it did not
  double point_rmse_cm = std::numeric_limits<double>::quiet_NaN();  // over the matched ones
  double force_rmse_N = std::numeric_limits<double>::quiet_NaN();
};

struct FeedbackAccuracySummary {
  FeedbackCaseSummary one_contact, two_contacts;
  int onsets = 0;                // a link came into contact
  int detected_onsets = 0;       // and its feedback named it before the contact ended
  double detection_delay_mean_ms = std::numeric_limits<double>::quiet_NaN();
  double detection_delay_max_ms = std::numeric_limits<double>::quiet_NaN();
  int false_contacts = 0;        // episodes of feedback on a link without a true contact
  double false_contact_time_s = 0.0;
};

// What the offset-free MPC's estimate (estimation/disturbance_estimator.hpp) learned, where the
// scenario runs it: each identified link's mass and first-moment error as a point mass (link frame),
// at the end of the tare and of the run, beside what the plant really added to that link (its
// payload and mass scale, from the scenario's model errors), and the d̂ handed on at the end.
struct DisturbanceSummary {
  bool present = false;
  std::vector<PayloadEstimate> after_tare, at_end;
  std::vector<PayloadEstimate> truth;  // mass and center the plant's errors add to each link
  Eigen::VectorXd final_disturbance;   // nv [N m]
  double learning_fraction = 0.0;      // of the control periods after the tare, those that learned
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
  std::string feedback_mode;       // ground_truth, estimator or proprioceptive
  FeedbackAccuracySummary feedback_accuracy;
  DisturbanceSummary disturbance;  // in summary.json only where present

  // The phase of that name, or nullptr.
  const PhaseSummary* phase(const std::string& name) const;
};

// summary.json: every field, non-finite numbers as null.
std::string toJson(const ScenarioSummary& summary);
// The figures as a few readable lines.
std::string toText(const ScenarioSummary& summary);

}  // namespace cfmpc
