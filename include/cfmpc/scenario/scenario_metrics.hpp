#pragma once
// The figures of a scenario run (scenario_summary.hpp), accumulated one control period at a time:
//   ScenarioMetrics metrics(scenario, model, periods);
//   for (...) { metrics.sample(record); const PlantStep& s = plant.step(u); metrics.sampleStep(record.time, period, s); }
//   ScenarioSummary summary = metrics.summary();
// The figures at t are taken from the state and the true contacts at t (the record's step).

#include <array>
#include <vector>

#include "cfmpc/model/model.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "cfmpc/scenario/period_record.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/scenario/scenario_summary.hpp"
#include "cfmpc/sim/plant.hpp"

namespace cfmpc {

class ScenarioMetrics {
 public:
  // `periods`: the control periods the run will take at most (the solve times are reserved for them).
  ScenarioMetrics(const Scenario& scenario, const Model& model, long periods);

  // The period of `record`, before the plant steps.
  void sample(const PeriodRecord& record);
  // The plant's step over [time, time + period), which produced `result`.
  void sampleStep(double time, double period, const PlantStep& result);

  // [s] simulated so far.
  double duration() const { return running_.duration; }
  // [N] the largest true ‖λ‖ on a body link so far.
  double maxContactForce() const { return running_.max_contact_force_N; }
  // [s] every update's solve time, in order.
  const std::vector<double>& solveTimes() const { return solve_times_; }

  ScenarioSummary summary() const;

 private:
  struct Phase {
    double position_sum = 0.0, force_sum = 0.0, human_max = 0.0;  // Σ e_p² [m²], Σ e_λ² [N²], max ‖λ‖ [N]
    int samples = 0;
  };

  void sampleContacts(const PeriodRecord& record);
  void sampleOnset(const PeriodRecord& record);
  void samplePhases(const PeriodRecord& record);
  void sampleFeedback(const PeriodRecord& record);

  struct FeedbackCase {
    double point_sum = 0.0, force_sum = 0.0;  // Σ ‖r̃ − r‖² [m²], Σ ‖λ̃ − λ‖² [N²] over matched contact-periods
  };

  std::vector<ScenarioPhase> windows_;  // the scenario's phases
  ScenarioSummary running_;             // the figures taken period by period; summary() adds the rest
  std::vector<bool> body_;              // n+1, per link: one of the scenario's body_links
  std::vector<Phase> phases_;           // per window
  std::vector<double> solve_times_;     // per update [s]
  double iterations_sum_ = 0.0;
  std::array<int, kControllerStatusCount> status_counts_{};  // per ControllerStatus
  bool onset_in_contact_ = false;       // the onset link was in contact at the previous period
  double onset_contact_start_ = 0.0;    // [s] when its current contact began
  // Feedback accuracy.
  double control_period_ = 1e-3;        // [s]
  FeedbackCase feedback_cases_[2];      // one, two true contacts
  std::vector<char> truly_in_contact_;  // n+1, per link, at the previous period
  std::vector<char> falsely_reported_;  // n+1, per link, at the previous period
  std::vector<double> onset_time_;      // n+1, [s] when the link's contact began; NaN once detected
  double delay_sum_ = 0.0;              // [s]
};

}  // namespace cfmpc
