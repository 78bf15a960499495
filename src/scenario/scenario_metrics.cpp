// The figures of a scenario run, period by period (see scenario_metrics.hpp).

#include "cfmpc/scenario/scenario_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cfmpc {

ScenarioMetrics::ScenarioMetrics(const Scenario& scenario, const Model& model, long periods)
    : windows_(scenario.phases),
      body_(static_cast<size_t>(model.nq()) + 1, false),
      phases_(scenario.phases.size()),
      control_period_(scenario.plant.control_period),
      truly_in_contact_(static_cast<size_t>(model.nq()) + 1, 0),
      falsely_reported_(static_cast<size_t>(model.nq()) + 1, 0),
      onset_time_(static_cast<size_t>(model.nq()) + 1, std::numeric_limits<double>::quiet_NaN()) {
  running_.name = scenario.name;
  running_.contact_feedback = scenario.controller.use_contact_feedback;
  running_.update_mode = toString(scenario.update_mode);
  running_.plant = toString(scenario.plant_engine);
  running_.feedback_mode = toString(scenario.plant.feedback.mode);
  for (int k : scenario.body_links) body_[static_cast<size_t>(k)] = true;
  solve_times_.reserve(static_cast<size_t>(std::max(0L, periods)));
}

void ScenarioMetrics::sample(const PeriodRecord& record) {
  if (record.updated) {
    solve_times_.push_back(record.command->solve_time);
    iterations_sum_ += record.command->iterations;
    ++status_counts_[static_cast<size_t>(record.command->status)];
  }
  sampleContacts(record);
  sampleOnset(record);
  samplePhases(record);
  sampleFeedback(record);
}

void ScenarioMetrics::sampleFeedback(const PeriodRecord& record) {
  FeedbackAccuracySummary& a = running_.feedback_accuracy;
  const auto named = [&](int link) -> const ContactFeedback* {
    for (const ContactFeedback& f : record.feedback)
      if (f.link == link) return &f;
    return nullptr;
  };
  const Span<TrueContact> truth = record.step->contacts;
  const int count = static_cast<int>(truth.size());
  FeedbackCaseSummary* summary = count == 1 ? &a.one_contact : count == 2 ? &a.two_contacts : nullptr;
  FeedbackCase* sums = count == 1 ? &feedback_cases_[0] : count == 2 ? &feedback_cases_[1] : nullptr;
  if (summary) ++summary->periods;
  std::vector<char>& was = truly_in_contact_;
  for (size_t k = 1; k < was.size(); ++k) {
    const TrueContact* c = record.step->contactOf(static_cast<int>(k));
    const ContactFeedback* f = named(static_cast<int>(k));
    if (c && !was[k]) {  // an onset: pending until the feedback names the link
      ++a.onsets;
      onset_time_[k] = record.time;
    }
    if (c && f && !std::isnan(onset_time_[k])) {
      const double delay = record.time - onset_time_[k];
      ++a.detected_onsets;
      delay_sum_ += delay;
      a.detection_delay_max_ms = std::isnan(a.detection_delay_max_ms) ? 1e3 * delay : std::max(a.detection_delay_max_ms, 1e3 * delay);
      onset_time_[k] = std::numeric_limits<double>::quiet_NaN();
    }
    if (!c) onset_time_[k] = std::numeric_limits<double>::quiet_NaN();
    if (c && summary) {
      if (f) {
        ++summary->matched;
        sums->point_sum += (f->point - c->point).squaredNorm();
        sums->force_sum += (f->force - c->force).squaredNorm();
      } else {
        ++summary->missed;
      }
    }
    const bool falsely = f && !c;
    if (falsely && !falsely_reported_[k]) ++a.false_contacts;
    if (falsely) a.false_contact_time_s += control_period_;
    falsely_reported_[k] = falsely ? 1 : 0;
    was[k] = c ? 1 : 0;
  }
}

void ScenarioMetrics::sampleContacts(const PeriodRecord& record) {
  const double t = record.time;
  for (const TrueContact& c : record.step->contacts) {
    if (!body_[static_cast<size_t>(c.link)]) continue;
    const double magnitude = c.force.norm();
    if (std::isnan(running_.first_contact_time_s)) {
      running_.first_contact_time_s = t;
      running_.onset.link = c.link;
      running_.onset.time_s = t;
      running_.onset.approach_speed_m_s = c.depth_rate;
    }
    if (magnitude > running_.max_contact_force_N) {
      running_.max_contact_force_N = magnitude;
      running_.max_contact_force_link = c.link;
      running_.max_contact_force_time_s = t;
    }
  }
}

void ScenarioMetrics::sampleOnset(const PeriodRecord& record) {
  ContactOnsetSummary& o = running_.onset;
  if (o.link == 0) return;
  const double t = record.time;
  const TrueContact* c = record.step->contactOf(o.link);
  if (c && !onset_in_contact_) {
    ++o.contacts_made;
    onset_contact_start_ = t;
  }
  if (c) {
    const double magnitude = c->force.norm();
    if (t < o.time_s + ContactOnsetSummary::kImpactWindow - 1e-9) o.impact_peak_N = std::max(o.impact_peak_N, magnitude);
    else o.max_after_impact_N = std::max(o.max_after_impact_N, magnitude);
    if (std::isnan(o.settled_time_s) && t - onset_contact_start_ >= ContactOnsetSummary::kSettledAfter - 1e-9)
      o.settled_time_s = t;
  } else if (onset_in_contact_ && !std::isnan(o.settled_time_s)) {
    ++o.losses_after_settling;
  }
  onset_in_contact_ = c != nullptr;
}

// Per window: Σ over its periods of ‖p_ee − p_des‖² on position_axes and ‖λ − λ_des‖² on
// force_axes (λ zero out of contact), for the RMSEs of ScenarioPhase.
void ScenarioMetrics::samplePhases(const PeriodRecord& record) {
  const double t = record.time;
  const Eigen::Vector3d& ee = *record.end_effector;
  const Reference& reference = *record.reference;
  for (size_t p = 0; p < phases_.size(); ++p) {
    const ScenarioPhase& window = windows_[p];
    if (t < window.start - 1e-9 || t >= window.end - 1e-9) continue;
    Phase& a = phases_[p];
    ++a.samples;
    for (int axis : window.position_axes) a.position_sum += std::pow(ee(axis) - reference.position(axis), 2);
    if (window.force_link > 0) {
      const TrueContact* c = record.step->contactOf(window.force_link);
      const Eigen::Vector3d force = c ? c->force : Eigen::Vector3d::Zero();
      for (int axis : window.force_axes) a.force_sum += std::pow(force(axis) - reference.contact_force(axis), 2);
    }
    if (window.human_link > 0)
      if (const TrueContact* c = record.step->contactOf(window.human_link)) a.human_max = std::max(a.human_max, c->force.norm());
  }
}

void ScenarioMetrics::sampleStep(double time, double period, const PlantStep& result) {
  if (result.report && result.report->any_torque_clamped) ++running_.torque_clamped_periods;
  if (result.status != PlantStatus::Ok) {
    running_.plant_failed = true;
    running_.duration = time;
  } else {
    running_.duration = time + period;
  }
}

ScenarioSummary ScenarioMetrics::summary() const {
  ScenarioSummary summary = running_;
  summary.updates = static_cast<int>(solve_times_.size());
  if (!solve_times_.empty()) {
    std::vector<double> sorted = solve_times_;
    std::sort(sorted.begin(), sorted.end());
    const size_t m = sorted.size() / 2;
    summary.solve_time_median_ms = 1e3 * (sorted.size() % 2 ? sorted[m] : 0.5 * (sorted[m - 1] + sorted[m]));
    summary.solve_time_max_ms = 1e3 * sorted.back();
    summary.iterations_mean = iterations_sum_ / static_cast<double>(solve_times_.size());
  }
  for (int s = 0; s < kControllerStatusCount; ++s)
    if (status_counts_[static_cast<size_t>(s)] > 0)
      summary.status_counts.emplace_back(toString(static_cast<ControllerStatus>(s)), status_counts_[static_cast<size_t>(s)]);
  FeedbackAccuracySummary& accuracy = summary.feedback_accuracy;
  FeedbackCaseSummary* cases[2] = {&accuracy.one_contact, &accuracy.two_contacts};
  for (int c = 0; c < 2; ++c)
    if (cases[c]->matched > 0) {
      cases[c]->point_rmse_cm = 100.0 * std::sqrt(feedback_cases_[c].point_sum / cases[c]->matched);
      cases[c]->force_rmse_N = std::sqrt(feedback_cases_[c].force_sum / cases[c]->matched);
    }
  if (accuracy.detected_onsets > 0) accuracy.detection_delay_mean_ms = 1e3 * delay_sum_ / accuracy.detected_onsets;
  for (size_t p = 0; p < phases_.size(); ++p) {
    const ScenarioPhase& window = windows_[p];
    const Phase& a = phases_[p];
    PhaseSummary out;
    out.name = window.name;
    out.start = window.start;
    out.end = window.end;
    out.samples = a.samples;
    if (a.samples > 0) {
      out.position_rmse_cm = 100.0 * std::sqrt(a.position_sum / a.samples);
      if (window.force_link > 0) out.force_rmse_N = std::sqrt(a.force_sum / a.samples);
      if (window.human_link > 0) out.max_human_force_N = a.human_max;
    }
    summary.phases.push_back(out);
  }
  return summary;
}

}  // namespace cfmpc
