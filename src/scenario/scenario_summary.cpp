// summary.json and the printed figures of a scenario run (see scenario_summary.hpp).

#include "cfmpc/scenario/scenario_summary.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace cfmpc {
namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

const PhaseSummary* ScenarioSummary::phase(const std::string& phase_name) const {
  for (const PhaseSummary& p : phases)
    if (p.name == phase_name) return &p;
  return nullptr;
}

std::string toJson(const ScenarioSummary& s) {
  std::ostringstream j;
  j << "{\n  \"name\": " << quoted(s.name) << ",\n  \"contact_feedback\": " << (s.contact_feedback ? "true" : "false")
    << ",\n  \"update_mode\": " << quoted(s.update_mode) << ",\n  \"plant\": " << quoted(s.plant) << ",\n  \"duration_s\": " << number(s.duration)
    << ",\n  \"max_contact_force_N\": " << number(s.max_contact_force_N)
    << ",\n  \"max_contact_force_link\": " << s.max_contact_force_link
    << ",\n  \"max_contact_force_time_s\": " << number(s.max_contact_force_time_s)
    << ",\n  \"first_contact_time_s\": " << number(s.first_contact_time_s)
    << ",\n  \"onset\": {\"link\": " << s.onset.link << ", \"time_s\": " << number(s.onset.time_s)
    << ", \"approach_speed_m_s\": " << number(s.onset.approach_speed_m_s)
    << ", \"impact_peak_N\": " << number(s.onset.impact_peak_N)
    << ", \"max_after_impact_N\": " << number(s.onset.max_after_impact_N)
    << ", \"contacts_made\": " << s.onset.contacts_made << ", \"settled_time_s\": " << number(s.onset.settled_time_s)
    << ", \"losses_after_settling\": " << s.onset.losses_after_settling << "}"
    << ",\n  \"phases\": {";
  for (size_t p = 0; p < s.phases.size(); ++p) {
    const PhaseSummary& ph = s.phases[p];
    j << (p ? "," : "") << "\n    " << quoted(ph.name) << ": {\"start_s\": " << number(ph.start)
      << ", \"end_s\": " << number(ph.end) << ", \"samples\": " << ph.samples
      << ", \"position_rmse_cm\": " << number(ph.position_rmse_cm) << ", \"force_rmse_N\": " << number(ph.force_rmse_N)
      << ", \"max_human_force_N\": " << number(ph.max_human_force_N) << "}";
  }
  j << (s.phases.empty() ? "" : "\n  ") << "},\n  \"updates\": " << s.updates
    << ",\n  \"solve_time_median_ms\": " << number(s.solve_time_median_ms)
    << ",\n  \"solve_time_max_ms\": " << number(s.solve_time_max_ms)
    << ",\n  \"iterations_mean\": " << number(s.iterations_mean) << ",\n  \"status_counts\": {";
  for (size_t i = 0; i < s.status_counts.size(); ++i)
    j << (i ? ", " : "") << quoted(s.status_counts[i].first) << ": " << s.status_counts[i].second;
  const FeedbackAccuracySummary& a = s.feedback_accuracy;
  const auto contactCase = [&](const FeedbackCaseSummary& c) {
    std::ostringstream o;
    o << "{\"periods\": " << c.periods << ", \"matched\": " << c.matched << ", \"missed\": " << c.missed
      << ", \"point_rmse_cm\": " << number(c.point_rmse_cm) << ", \"force_rmse_N\": " << number(c.force_rmse_N) << "}";
    return o.str();
  };
  j << "},\n  \"torque_clamped_periods\": " << s.torque_clamped_periods
    << ",\n  \"plant_failed\": " << (s.plant_failed ? "true" : "false")
    << ",\n  \"feedback_mode\": " << quoted(s.feedback_mode)
    << ",\n  \"feedback_accuracy\": {\"one_contact\": " << contactCase(a.one_contact)
    << ", \"two_contacts\": " << contactCase(a.two_contacts) << ", \"onsets\": " << a.onsets
    << ", \"detected_onsets\": " << a.detected_onsets << ", \"detection_delay_mean_ms\": " << number(a.detection_delay_mean_ms)
    << ", \"detection_delay_max_ms\": " << number(a.detection_delay_max_ms) << ", \"false_contacts\": " << a.false_contacts
    << ", \"false_contact_time_s\": " << number(a.false_contact_time_s) << "}";
  const DisturbanceSummary& d = s.disturbance;
  if (d.present) {
    const auto links = [&](const std::vector<PayloadEstimate>& estimates) {
      std::ostringstream o;
      o << "[";
      for (size_t i = 0; i < estimates.size(); ++i) {
        const PayloadEstimate& e = estimates[i];
        o << (i ? ", " : "") << "{\"link\": " << e.link << ", \"mass_kg\": " << number(e.mass) << ", \"center_m\": ["
          << number(e.center.x()) << ", " << number(e.center.y()) << ", " << number(e.center.z())
          << "], \"mass_sigma_kg\": " << number(e.mass_sigma) << "}";
      }
      o << "]";
      return o.str();
    };
    j << ",\n  \"disturbance\": {\"after_tare\": " << links(d.after_tare) << ", \"at_end\": " << links(d.at_end)
      << ", \"truth\": " << links(d.truth) << ", \"final_disturbance_Nm\": [";
    for (Eigen::Index i = 0; i < d.final_disturbance.size(); ++i) j << (i ? ", " : "") << number(d.final_disturbance(i));
    j << "], \"learning_fraction\": " << number(d.learning_fraction) << "}";
  }
  j << "\n}\n";
  return j.str();
}

std::string toText(const ScenarioSummary& s) {
  std::ostringstream t;
  t << std::fixed << std::setprecision(2);
  t << s.name << (s.contact_feedback ? " (with contact feedback, " : " (without contact feedback, ") << s.update_mode
    << ", " << s.plant << " plant), " << s.duration << " s simulated" << (s.plant_failed ? " — STOPPED: the plant failed" : "") << "\n";
  t << "  max contact force on the body: " << s.max_contact_force_N << " N";
  if (s.max_contact_force_link > 0) t << " (link " << s.max_contact_force_link << " at " << s.max_contact_force_time_s << " s)";
  if (std::isfinite(s.first_contact_time_s)) t << ", first contact at " << s.first_contact_time_s << " s";
  if (s.onset.link > 0)
    t << "\n  onset on link " << s.onset.link << ": approach " << s.onset.approach_speed_m_s * 1e3 << " mm/s, impact (first "
      << ContactOnsetSummary::kImpactWindow * 1e3 << " ms) " << s.onset.impact_peak_N << " N, after it "
      << s.onset.max_after_impact_N << " N; contacts made " << s.onset.contacts_made << ", lost after settling "
      << s.onset.losses_after_settling;
  t << "\n";
  for (const PhaseSummary& p : s.phases) {
    t << "  phase " << p.name << " [" << p.start << ", " << p.end << ") s: position RMSE " << p.position_rmse_cm << " cm";
    if (std::isfinite(p.force_rmse_N)) t << ", force RMSE " << p.force_rmse_N << " N";
    if (std::isfinite(p.max_human_force_N)) t << ", max human force " << p.max_human_force_N << " N";
    t << "\n";
  }
  t << std::setprecision(3) << "  updates " << s.updates << ": solve time median " << s.solve_time_median_ms << " ms, max "
    << s.solve_time_max_ms << " ms, iterations mean " << s.iterations_mean << "; status";
  for (const auto& c : s.status_counts) t << " " << c.first << " " << c.second;
  t << "; torque clamped in " << s.torque_clamped_periods << " periods\n";
  const FeedbackAccuracySummary& a = s.feedback_accuracy;
  t << "  feedback (" << s.feedback_mode << "): one contact " << a.one_contact.point_rmse_cm << " cm / " << a.one_contact.force_rmse_N
    << " N (" << a.one_contact.missed << " of " << a.one_contact.matched + a.one_contact.missed << " missed), two contacts "
    << a.two_contacts.point_rmse_cm << " cm / " << a.two_contacts.force_rmse_N << " N (" << a.two_contacts.missed << " of "
    << a.two_contacts.matched + a.two_contacts.missed << " missed); onsets detected " << a.detected_onsets << " of " << a.onsets
    << ", delay mean " << a.detection_delay_mean_ms << " ms, max " << a.detection_delay_max_ms << " ms; false contacts "
    << a.false_contacts << " (" << a.false_contact_time_s << " s)\n";
  return t.str();
}

}  // namespace cfmpc
