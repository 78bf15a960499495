// The closed loop of a scenario, its figures and its files (see scenario_runner.hpp).

#include "cfmpc/sim/scenario_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"

namespace cfmpc {
namespace {

// ControllerStatus has these many values, Ok .. SolverFailed, counted by their index.
constexpr int kControllerStatusCount = static_cast<int>(ControllerStatus::SolverFailed) + 1;

// Columns of log.csv, 1-based as gnuplot counts them.
struct LogLayout {
  explicit LogLayout(int n) : n(n) {}
  int n;
  int time() const { return 1; }
  int endEffector(int axis) const { return 2 + 3 * n + axis; }
  int reference(int axis) const { return 5 + 3 * n + axis; }
  int linkStart(int link) const { return 8 + 3 * n + 14 * (link - 1); }
  int trueForceNorm(int link) const { return linkStart(link) + 6; }
  int feedbackForceNorm(int link) const { return linkStart(link) + 13; }
};

// Intervals [start, end) in which a count was ≥ a level, merged across gaps shorter than `bridge`.
struct Intervals {
  std::vector<std::pair<double, double>> spans;
  bool open = false;
  void sample(bool on, double t, double period, double bridge) {
    if (on && !open) {
      if (!spans.empty() && t - spans.back().second < bridge) spans.back().second = t + period;
      else spans.emplace_back(t, t + period);
      open = true;
    } else if (on) {
      spans.back().second = t + period;
    } else {
      open = false;
    }
  }
};

struct PhaseAccumulator {
  double position_sum = 0.0, force_sum = 0.0, human_max = 0.0;
  int samples = 0;
};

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

void writePlots(const std::filesystem::path& dir, const Scenario& scenario, const LogLayout& layout,
                const std::vector<bool>& link_touched, const Intervals& one, const Intervals& two,
                const std::vector<double>& solve_times, std::ostream* progress) {
  // Solve-time histogram, binned here: gnuplot's own binning needs the whole log, and the log may be
  // decimated while every update's time matters.
  {
    std::vector<double> us(solve_times.size());
    std::transform(solve_times.begin(), solve_times.end(), us.begin(), [](double s) { return s * 1e6; });
    std::sort(us.begin(), us.end());
    const double top = us.empty() ? 1.0 : std::max(1.0, us[static_cast<size_t>(0.995 * (us.size() - 1))] * 1.2);
    const int bins = 60;
    std::vector<int> counts(bins + 1, 0);  // the last bin: everything above `top`
    for (double u : us) ++counts[static_cast<size_t>(std::min<double>(bins, std::floor(u / top * bins)))];
    std::ofstream h(dir / "solve_time_histogram.dat");
    h << "# bin centre [us], updates; the last row counts all updates above " << top << " us\n";
    for (int b = 0; b <= bins; ++b) h << (b + 0.5) * top / bins << " " << counts[static_cast<size_t>(b)] << "\n";
  }
  const double limit = scenario.controller.ocp.barrier.weight > 0.0 ? scenario.controller.ocp.barrier.maximum_force : 15.0;
  std::ofstream gp(dir / "plots.gp");
  gp << "# Plots of " << scenario.name << " (written by cfmpc_scenario; rerun with `gnuplot plots.gp` here).\n"
     << "set datafile separator ','\nset terminal pngcairo size 1200,500 font ',11'\nset grid\n";
  gp << "set output 'contact_force.png'\nset title 'Contact-force magnitude (shaded: in contact; darker: two or more contacts)'\n"
     << "set xlabel 'time [s]'\nset ylabel '|{/Symbol l}| [N]'\nset xrange [0:" << scenario.duration << "]\n";
  int object = 1;
  for (const auto& s : one.spans)
    gp << "set object " << object++ << " rect from " << s.first << ", graph 0 to " << s.second
       << ", graph 1 fc rgb '#e4e4e4' fs solid noborder behind\n";
  for (const auto& s : two.spans)
    gp << "set object " << object++ << " rect from " << s.first << ", graph 0 to " << s.second
       << ", graph 1 fc rgb '#bcbcbc' fs solid noborder behind\n";
  gp << "plot " << limit << " with lines dt 2 lw 2 lc rgb 'red' title '" << limit << " N limit'";
  for (int k = 1; k <= layout.n; ++k) {
    if (!link_touched[static_cast<size_t>(k)]) continue;
    gp << ", 'log.csv' using 1:" << layout.trueForceNorm(k) << " with lines lw 2 title 'link " << k << " (true)'"
       << ", 'log.csv' using 1:" << layout.feedbackForceNorm(k) << " with lines dt 3 title 'link " << k << " (fed back)'";
  }
  gp << "\nunset object\nunset title\n";
  gp << "set output 'end_effector.png'\nset terminal pngcairo size 1200,900 font ',11'\nset multiplot layout 3,1 title "
        "'End-effector position p_{ee} and reference p_{des}'\n";
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (a < 2) gp << "unset xlabel\n";
    else gp << "set xlabel 'time [s]'\n";
    gp << "set ylabel '" << axes[a] << " [m]'\nplot 'log.csv' using 1:" << layout.endEffector(a)
       << " with lines lw 2 title 'p_{ee}', 'log.csv' using 1:" << layout.reference(a)
       << " with lines dt 2 lw 2 title 'p_{des}'\n";
  }
  gp << "unset multiplot\n";
  gp << "set terminal pngcairo size 900,500 font ',11'\nset output 'solve_time_histogram.png'\nset datafile separator whitespace\n"
     << "set title 'Controller update time (" << solve_times.size() << " updates)'\nset xlabel 'update time [us]'\n"
     << "set ylabel 'updates'\nset xrange [*:*]\nset style fill solid 0.6\n"
     << "plot 'solve_time_histogram.dat' using 1:2 with boxes notitle\n";
  gp.close();
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    if (progress) *progress << "gnuplot not found: wrote plots.gp but no PNG (install gnuplot-nox)\n";
    return;
  }
  const std::string command = "cd '" + dir.string() + "' && gnuplot plots.gp";
  if (std::system(command.c_str()) != 0 && progress) *progress << "gnuplot failed on " << (dir / "plots.gp").string() << "\n";
}

}  // namespace

ScenarioSummary runScenario(const Scenario& scenario, const RunOptions& options) {
  const auto model = std::make_shared<const Model>(loadUrdf(scenario.model_path));
  const int n = model->nq();
  auto references = std::make_shared<const PiecewiseTrajectory>(scenario.reference);
  Controller controller(model, scenario.controller, references);
  std::vector<HumanHand> hands;
  for (const ScenarioHand& h : scenario.hands) {
    hands.emplace_back(*model, h.link, h.radius, h.material, h.path, h.interpolation);
    if (h.relative_to_link) hands.back().setRelativeToLink(h.point_in_link, h.anchor_time);
  }
  Simulator simulator(*model, Environment(scenario.obstacles), hands, scenario.simulator);
  simulator.reset(scenario.initial_q, scenario.initial_v);

  const double period = scenario.simulator.plant.control_period;
  const long ticks = std::lround(scenario.duration / period);
  const int ee_frame = model->frameIndex(scenario.controller.ocp.end_effector_frame);
  const LogLayout layout(n);
  Data data(*model);

  std::vector<bool> body(static_cast<size_t>(n) + 1, false);
  for (int k : scenario.body_links) body[static_cast<size_t>(k)] = true;

  ScenarioSummary summary;
  summary.name = scenario.name;
  summary.contact_feedback = scenario.controller.use_contact_feedback;
  summary.update_mode = toString(scenario.update_mode);
  std::vector<PhaseAccumulator> phases(scenario.phases.size());
  std::vector<double> solve_times;
  solve_times.reserve(static_cast<size_t>(ticks));
  double iterations_sum = 0.0;
  std::vector<int> status_counts(kControllerStatusCount, 0);
  std::vector<bool> link_touched(static_cast<size_t>(n) + 1, false);
  Intervals one_contact, two_contacts;
  bool onset_in_contact = false;     // the onset link was in contact at the previous period
  double onset_contact_start = 0.0;  // [s] when its current contact began

  std::FILE* log = nullptr;
  std::filesystem::path dir;
  if (!options.output_directory.empty()) {
    dir = options.output_directory;
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    log = std::fopen((dir / "log.csv").string().c_str(), "w");
    if (!log) throw std::runtime_error("cannot write " + (dir / "log.csv").string());
    std::fprintf(log, "time");
    for (const char* group : {"q", "v", "u"})
      for (int i = 1; i <= n; ++i) std::fprintf(log, ",%s%d", group, i);
    std::fprintf(log, ",ee_x,ee_y,ee_z,ref_x,ref_y,ref_z");
    for (int k = 1; k <= n; ++k)
      for (const char* group : {"true", "feedback"})
        std::fprintf(log, ",link%d_%s_point_x,link%d_%s_point_y,link%d_%s_point_z,link%d_%s_force_x,link%d_%s_force_y,"
                          "link%d_%s_force_z,link%d_%s_force_norm",
                     k, group, k, group, k, group, k, group, k, group, k, group, k, group);
    std::fprintf(log, ",solve_time_ms,iterations,status,active_contacts,updated\n");
  }

  // The command in force and, in real-time emulation, the one being computed.
  Command active(n), pending(n);
  gravityTorque(*model, data, scenario.initial_q);
  active.torque = data.gravity_torque;
  active.state.head(n) = scenario.initial_q;
  long pending_ready = -1;  // tick from which `pending` applies; −1: the controller is idle
  Eigen::VectorXd x(2 * n), torque(n);
  const SimulatorStep* step = &simulator.last();
  double last_progress = 0.0;

  for (long i = 0; i < ticks; ++i) {
    const double t = static_cast<double>(i) * period;
    x << step->q, step->v;
    bool updated = false;
    if (scenario.update_mode == UpdateMode::LockStep) {
      active = controller.update(t, x, step->feedback);
      updated = true;
    } else {
      if (pending_ready >= 0 && i >= pending_ready) {
        active = pending;
        pending_ready = -1;
      }
      if (pending_ready < 0) {
        pending = controller.update(t, x, step->feedback);
        const long delay = std::max(1L, static_cast<long>(std::ceil(pending.solve_time / period - 1e-9)));
        pending_ready = i + delay;
        updated = true;
      }
    }
    const Command& latest = scenario.update_mode == UpdateMode::LockStep ? active : pending;
    if (updated) {
      solve_times.push_back(latest.solve_time);
      iterations_sum += latest.iterations;
      ++status_counts[static_cast<size_t>(latest.status)];
    }
    if (scenario.feedback_policy) controller.feedbackPolicy(active, x, torque);
    else torque = active.torque;

    // Figures at t, from the state and the true contacts at t.
    forwardKinematics(*model, data, step->q);
    const Eigen::Vector3d ee = framePlacement(*model, data, ee_frame).translation;
    const Reference reference = references->at(t);
    int in_contact = 0;
    for (const TrueContact& c : step->contacts) {
      link_touched[static_cast<size_t>(c.link)] = true;
      ++in_contact;
      if (!body[static_cast<size_t>(c.link)]) continue;
      const double magnitude = c.force.norm();
      if (std::isnan(summary.first_contact_time_s)) {
        summary.first_contact_time_s = t;
        summary.onset.link = c.link;
        summary.onset.time_s = t;
        summary.onset.approach_speed_m_s = c.depth_rate;
      }
      if (magnitude > summary.max_contact_force_N) {
        summary.max_contact_force_N = magnitude;
        summary.max_contact_force_link = c.link;
        summary.max_contact_force_time_s = t;
      }
    }
    if (summary.onset.link > 0) {
      ContactOnsetSummary& o = summary.onset;
      const TrueContact* c = simulator.trueContacts().ofLink(o.link);
      if (c && !onset_in_contact) {
        ++o.contacts_made;
        onset_contact_start = t;
      }
      if (c) {
        const double magnitude = c->force.norm();
        if (t < o.time_s + ContactOnsetSummary::kImpactWindow - 1e-9) o.impact_peak_N = std::max(o.impact_peak_N, magnitude);
        else o.max_after_impact_N = std::max(o.max_after_impact_N, magnitude);
        if (std::isnan(o.settled_time_s) && t - onset_contact_start >= ContactOnsetSummary::kSettledAfter - 1e-9)
          o.settled_time_s = t;
      } else if (onset_in_contact && !std::isnan(o.settled_time_s)) {
        ++o.losses_after_settling;
      }
      onset_in_contact = c != nullptr;
    }
    one_contact.sample(in_contact >= 1, t, period, 0.05);
    two_contacts.sample(in_contact >= 2, t, period, 0.05);
    for (size_t p = 0; p < phases.size(); ++p) {
      const ScenarioPhase& phase = scenario.phases[p];
      if (t < phase.start - 1e-9 || t >= phase.end - 1e-9) continue;
      PhaseAccumulator& a = phases[p];
      ++a.samples;
      for (int axis : phase.position_axes) a.position_sum += std::pow(ee(axis) - reference.position(axis), 2);
      if (phase.force_link > 0) {
        const TrueContact* c = simulator.trueContacts().ofLink(phase.force_link);
        const Eigen::Vector3d force = c ? c->force : Eigen::Vector3d::Zero();
        for (int axis : phase.force_axes) a.force_sum += std::pow(force(axis) - reference.contact_force(axis), 2);
      }
      if (phase.human_link > 0)
        if (const TrueContact* c = simulator.trueContacts().ofLink(phase.human_link))
          a.human_max = std::max(a.human_max, c->force.norm());
    }

    if (log && i % scenario.log_every == 0) {
      std::fprintf(log, "%.4f", t);
      for (int j = 0; j < n; ++j) std::fprintf(log, ",%.6g", step->q(j));
      for (int j = 0; j < n; ++j) std::fprintf(log, ",%.6g", step->v(j));
      for (int j = 0; j < n; ++j) std::fprintf(log, ",%.6g", torque(j));
      for (int a = 0; a < 3; ++a) std::fprintf(log, ",%.6g", ee(a));
      for (int a = 0; a < 3; ++a) std::fprintf(log, ",%.6g", reference.position(a));
      for (int k = 1; k <= n; ++k) {
        const TrueContact* c = simulator.trueContacts().ofLink(k);
        const ContactFeedback* f = nullptr;
        for (const ContactFeedback& candidate : step->feedback)
          if (candidate.link == k) f = &candidate;
        const auto write = [&](const Eigen::Vector3d* point, const Eigen::Vector3d* force) {
          for (int a = 0; a < 3; ++a) std::fprintf(log, point ? ",%.6g" : ",nan", point ? (*point)(a) : 0.0);
          for (int a = 0; a < 3; ++a) std::fprintf(log, force ? ",%.6g" : ",nan", force ? (*force)(a) : 0.0);
          std::fprintf(log, force ? ",%.6g" : ",nan", force ? force->norm() : 0.0);
        };
        write(c ? &c->point : nullptr, c ? &c->force : nullptr);
        write(f ? &f->point : nullptr, f ? &f->force : nullptr);
      }
      std::fprintf(log, ",%.6g,%d,%s,%d,%d\n", latest.solve_time * 1e3, latest.iterations, toString(latest.status),
                   latest.active_contacts, updated ? 1 : 0);
    }

    if (options.observer) {
      PeriodRecord record;
      record.tick = i;
      record.time = t;
      record.measured_state = &x;
      record.feedback = step->feedback;
      record.command = &latest;
      record.updated = updated;
      record.applied_torque = &torque;
      record.step = step;
      options.observer(record);
    }

    step = &simulator.step(torque);
    if (step->plant && step->plant->any_torque_clamped) ++summary.torque_clamped_periods;
    if (step->status != PlantStatus::Ok) {
      summary.plant_failed = true;
      summary.duration = t;
      break;
    }
    summary.duration = t + period;
    if (options.progress && summary.duration >= last_progress + 1.0 - 1e-9) {
      last_progress = std::floor(summary.duration + 1e-9);
      *options.progress << scenario.name << ": t = " << std::fixed << std::setprecision(1) << summary.duration << " / "
                        << scenario.duration << " s, contacts " << in_contact << ", max body |λ| so far "
                        << std::setprecision(2) << summary.max_contact_force_N << " N, last update "
                        << std::setprecision(0) << latest.solve_time * 1e6 << " us\n"
                        << std::defaultfloat;
    }
  }
  if (log) std::fclose(log);

  summary.updates = static_cast<int>(solve_times.size());
  if (!solve_times.empty()) {
    std::vector<double> sorted = solve_times;
    std::sort(sorted.begin(), sorted.end());
    const size_t m = sorted.size() / 2;
    summary.solve_time_median_ms = 1e3 * (sorted.size() % 2 ? sorted[m] : 0.5 * (sorted[m - 1] + sorted[m]));
    summary.solve_time_max_ms = 1e3 * sorted.back();
    summary.iterations_mean = iterations_sum / static_cast<double>(solve_times.size());
  }
  for (int s = 0; s < kControllerStatusCount; ++s)
    if (status_counts[static_cast<size_t>(s)] > 0)
      summary.status_counts.emplace_back(toString(static_cast<ControllerStatus>(s)), status_counts[static_cast<size_t>(s)]);
  for (size_t p = 0; p < phases.size(); ++p) {
    const ScenarioPhase& phase = scenario.phases[p];
    const PhaseAccumulator& a = phases[p];
    PhaseSummary out;
    out.name = phase.name;
    out.start = phase.start;
    out.end = phase.end;
    out.samples = a.samples;
    if (a.samples > 0) {
      out.position_rmse_cm = 100.0 * std::sqrt(a.position_sum / a.samples);
      if (phase.force_link > 0) out.force_rmse_N = std::sqrt(a.force_sum / a.samples);
      if (phase.human_link > 0) out.max_human_force_N = a.human_max;
    }
    summary.phases.push_back(out);
  }

  if (!dir.empty()) {
    std::ofstream json(dir / "summary.json");
    json << toJson(summary);
    if (!json) throw std::runtime_error("cannot write " + (dir / "summary.json").string());
    if (options.plots) writePlots(dir, scenario, layout, link_touched, one_contact, two_contacts, solve_times, options.progress);
  }
  return summary;
}

std::string toJson(const ScenarioSummary& s) {
  std::ostringstream j;
  j << "{\n  \"name\": " << quoted(s.name) << ",\n  \"contact_feedback\": " << (s.contact_feedback ? "true" : "false")
    << ",\n  \"update_mode\": " << quoted(s.update_mode) << ",\n  \"duration_s\": " << number(s.duration)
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
  j << "},\n  \"torque_clamped_periods\": " << s.torque_clamped_periods
    << ",\n  \"plant_failed\": " << (s.plant_failed ? "true" : "false") << "\n}\n";
  return j.str();
}

std::string toText(const ScenarioSummary& s) {
  std::ostringstream t;
  t << std::fixed << std::setprecision(2);
  t << s.name << (s.contact_feedback ? " (with contact feedback, " : " (without contact feedback, ") << s.update_mode
    << "), " << s.duration << " s simulated" << (s.plant_failed ? " — STOPPED: the plant failed" : "") << "\n";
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
  return t.str();
}

}  // namespace cfmpc
