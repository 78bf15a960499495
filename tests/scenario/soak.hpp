#pragma once
// A soak of the hybrid scenario, for what only a long run shows (drift, growth, a rare bad update):
// examples/scenarios/hybrid.yaml, its wall contact and its circle laps repeated for as long as
// asked, lock-step, with random human presses on random links, on the scenario's plant (makePlant)
// through the Plant interface, watched every control period through RunOptions::observer. Used by
// test_soak.cpp (short) and by cfmpc_soak (soak_main.cpp, the full 10 minutes).
//
// The presses (fixed seed): one every 8–20 s (start to start), on a link drawn from 2..6, 1–4 s long,
// by a hand like hybrid.yaml's (a 5 cm sphere of 1000 N/m, 10 N s/m) coming along a random direction
// perpendicular to the link's axis onto a random point of its collision surface and pressing 2 cm
// into it: 20 N if the arm did not yield. The hand reaches for the link where it is: its path is
// relative to that surface point, placed in the world where the link is at the moment of the touch
// (HumanHand::setRelativeToLink), then fixed there, as a person pushing a point in space. It comes
// 10 cm in 1 s (away, touching nothing, until it is placed), presses to full depth over the ramp (default 2 s, as hybrid.yaml's hand comes in over
// 2 s), holds, releases the same way and withdraws 1 m.
//
// Depends on cfmpc's public headers and the standard library only.

#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/scenario/scenario_plant.hpp"
#include "cfmpc/scenario/scenario_runner.hpp"

namespace cfmpc::soak {

struct SoakOptions {
  std::string scenario_file;      // hybrid.yaml
  double duration = 600.0;        // [s] simulated
  unsigned seed = 1;
  double press_interval_min = 8.0, press_interval_max = 20.0;  // [s] start to start
  double press_duration_min = 1.0, press_duration_max = 4.0;   // [s] at full depth, between the ramps
  int press_link_min = 2, press_link_max = 6;
  double hand_stiffness = 1000.0;   // [N/m]
  double hand_damping = 10.0;       // [N s/m]
  double hand_radius = 0.05;        // [m]
  double rigid_arm_force = 20.0;    // [N]: the press depth is rigid_arm_force / hand_stiffness
  double press_ramp = 2.0;          // [s] from touching to full depth, and back
  double rss_start = 60.0;          // [s] simulated: RSS is sampled every rss_every from here
  double rss_every = 10.0;          // [s] simulated
  std::ostream* progress = nullptr;  // a line per simulated minute
};

struct PressRecord {
  int link = 0;
  double start = 0.0, end = 0.0;  // [s], touch to release of the scripted path (where the link was when the hand set off)
  double max_force = 0.0;         // [N], the largest true |λ| of this hand on its link
  double max_force_time = std::numeric_limits<double>::quiet_NaN();
  double contact_time = 0.0;      // [s] in contact
  Eigen::Vector3d point_in_link = Eigen::Vector3d::Zero();  // where the hand touches, link frame [m]
  Eigen::Vector3d push_in_link = Eigen::Vector3d::Zero();   // the hand's push there, link frame, unit
  // ‖Jᵀd‖ at the touch (d the push in the world, J the point's Jacobian) [m/rad]: how far the point
  // can move along the push per radian of joint motion, at best. Yielding δ takes at least
  // δ / this of joint motion, before the end-effector task is counted (docs/notes/soak.md).
  double yield_per_radian = std::numeric_limits<double>::quiet_NaN();
};

struct SoakReport {
  double simulated = 0.0;     // [s]
  double wall_seconds = 0.0;
  std::vector<PressRecord> presses;
  std::map<std::string, long> statuses;  // ControllerStatus name → updates
  long updates = 0;
  long non_finite_periods = 0;      // periods with NaN/Inf in the measured state, the command or the applied torque
  double first_non_finite_time = std::numeric_limits<double>::quiet_NaN();
  double max_other_body_force = 0.0;  // [N] largest true |λ| on links 1..6 not from a hand (the wall)
  std::vector<std::pair<double, long>> rss;  // (simulated time [s], resident set [bytes])
  ScenarioSummary summary;

  double maxPressForce() const {
    double m = 0.0;
    for (const PressRecord& p : presses) m = std::max(m, p.max_force);
    return m;
  }
  // Presses that started within the run, and how many of them reached their link (> 1 N).
  int pressesScheduled() const {
    return static_cast<int>(std::count_if(presses.begin(), presses.end(), [&](const PressRecord& p) { return p.start <= simulated; }));
  }
  int pressesReached() const {
    return static_cast<int>(std::count_if(presses.begin(), presses.end(),
                                          [&](const PressRecord& p) { return p.start <= simulated && p.max_force > 1.0; }));
  }
  long rssGrowth() const { return rss.size() < 2 ? 0 : rss.back().second - rss.front().second; }
  long rssMaxGrowth() const {
    long m = 0;
    for (const auto& s : rss) m = std::max(m, s.second - (rss.empty() ? 0 : rss.front().second));
    return m;
  }
};

namespace detail {

inline long residentBytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return -1;
  long size = 0, resident = 0;
  const int read = std::fscanf(f, "%ld %ld", &size, &resident);
  std::fclose(f);
  return read == 2 ? resident * sysconf(_SC_PAGESIZE) : -1;
}

// The reference of the scenario with its circle lap and the hold after it (the cycle) repeated
// from the first lap on until `duration`.
inline std::vector<PiecewiseTrajectory::Segment> repeatLaps(const std::vector<PiecewiseTrajectory::Segment>& segments,
                                                           double duration, double& cycle_start, double& cycle_period) {
  size_t lap = segments.size();
  for (size_t i = 0; i < segments.size(); ++i)
    if (segments[i].kind == PiecewiseTrajectory::Kind::Circle) {
      lap = i;
      break;
    }
  if (lap + 1 >= segments.size() || segments[lap + 1].kind != PiecewiseTrajectory::Kind::Hold)
    throw std::invalid_argument("soak: the scenario's reference needs a circle segment followed by a hold");
  std::vector<PiecewiseTrajectory::Segment> out(segments.begin(), segments.begin() + static_cast<long>(lap));
  cycle_start = segments[lap].start;
  cycle_period = segments[lap + 1].end - segments[lap].start;
  for (double start = cycle_start; start < duration; start += cycle_period)
    for (size_t k = lap; k <= lap + 1; ++k) {
      PiecewiseTrajectory::Segment s = segments[k];
      s.start += start - cycle_start;
      s.end += start - cycle_start;
      out.push_back(s);
    }
  return out;
}

}  // namespace detail

inline SoakReport runSoak(const SoakOptions& options) {
  Scenario scenario = loadScenario(options.scenario_file);
  const Model model = loadUrdf(scenario.model_path);
  const double period = scenario.plant.control_period;
  double cycle_start = 0.0, cycle_period = 0.0;
  scenario.reference = detail::repeatLaps(scenario.reference, options.duration, cycle_start, cycle_period);
  scenario.hands.clear();   // hybrid.yaml's scripted hand gives way to the random presses
  scenario.phases.clear();  // the soak takes its own figures
  scenario.name = "soak";

  SoakReport report;

  // The presses.
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> interval(options.press_interval_min, options.press_interval_max);
  std::uniform_real_distribution<double> length(options.press_duration_min, options.press_duration_max);
  std::uniform_int_distribution<int> which(options.press_link_min, options.press_link_max);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI), height(-0.6, 0.6);
  const double depth = options.rigid_arm_force / options.hand_stiffness;
  const double approach = 1.0, clearance = 0.10, away = 1.0;  // [s], [m] hand surface to link before and after
  const double ramp = options.press_ramp;
  for (double start = interval(rng); start + options.press_duration_max + 2.0 * (ramp + approach) < options.duration;
       start += interval(rng)) {
    PressRecord press;
    press.link = which(rng);
    press.start = start;
    press.end = start + 2.0 * ramp + length(rng);
    const CollisionShape& shape = model.link(press.link).collision_shapes.front();
    const double phi = angle(rng);
    const double z = shape.type == ShapeType::Cylinder ? 0.5 * shape.length * height(rng) : 0.0;
    const Eigen::Vector3d local_normal = shape.placement.rotation * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
    const Eigen::Vector3d local_point =
        shape.placement.act(Eigen::Vector3d(shape.radius * std::cos(phi), shape.radius * std::sin(phi), z));
    // The hand's centre, `offset` [m] outside the surface point (negative: inside), in the link frame
    // relative to that point.
    const auto centre = [&](double offset) { return Eigen::Vector3d((options.hand_radius + offset) * local_normal); };
    ScenarioHand hand;
    hand.link = press.link;
    hand.radius = options.hand_radius;
    hand.material.stiffness = options.hand_stiffness;
    hand.material.damping = options.hand_damping;
    hand.interpolation = HandInterpolation::Smooth;
    hand.relative_to_link = true;
    hand.point_in_link = local_point;
    hand.anchor_time = start;  // where the link is at the touch: a second of the lap earlier, it may be centimetres away
    hand.path.push_back({start - approach, centre(clearance)});
    hand.path.push_back({start, centre(0.0)});
    hand.path.push_back({start + ramp, centre(-depth)});
    hand.path.push_back({press.end - ramp, centre(-depth)});
    hand.path.push_back({press.end, centre(0.0)});
    hand.path.push_back({press.end + approach, centre(clearance)});
    hand.path.push_back({press.end + 2.0 * approach, centre(away)});
    scenario.hands.push_back(hand);
    press.point_in_link = local_point;
    press.push_in_link = -local_normal;
    report.presses.push_back(press);
  }

  // The soak.
  scenario.duration = options.duration;
  double next_rss = options.rss_start;
  double next_progress = 60.0;
  const auto finite = [](const Eigen::VectorXd* v) { return v && v->allFinite(); };
  Data kinematics(model);
  Eigen::MatrixXd jacobian(3, model.nv());
  size_t next_touch = 0;  // presses are in order of their start
  RunOptions run;
  run.observer = [&](const PeriodRecord& r) {
    for (; next_touch < report.presses.size() && r.time >= report.presses[next_touch].start - 1e-9; ++next_touch) {
      PressRecord& press = report.presses[next_touch];
      forwardKinematics(model, kinematics, r.measured_state->head(model.nq()));
      pointJacobian(kinematics, press.link, press.point_in_link, jacobian);
      const Eigen::Vector3d push = kinematics.link_placement[static_cast<size_t>(press.link)].rotation * press.push_in_link;
      press.yield_per_radian = (jacobian.transpose() * push).norm();
    }
    const bool ok = finite(r.measured_state) && finite(r.applied_torque) && (!r.updated || (r.command->torque.allFinite() &&
                                                                                             r.command->state.allFinite() &&
                                                                                             r.command->feedback_gain.allFinite()));
    if (!ok) {
      if (report.non_finite_periods == 0) report.first_non_finite_time = r.time;
      ++report.non_finite_periods;
    }
    if (r.updated) {
      ++report.updates;
      ++report.statuses[toString(r.command->status)];
    }
    for (const TrueContact& c : r.step->contacts) {
      const double magnitude = c.force.norm();
      if (c.source < 0) {
        PressRecord& press = report.presses[static_cast<size_t>(-1 - c.source)];
        press.contact_time += period;
        if (magnitude > press.max_force) {
          press.max_force = magnitude;
          press.max_force_time = r.time;
        }
      } else if (c.link <= 6) {
        report.max_other_body_force = std::max(report.max_other_body_force, magnitude);
      }
    }
    if (r.time >= next_rss - 1e-9) {
      report.rss.emplace_back(r.time, detail::residentBytes());
      next_rss += options.rss_every;
    }
    if (options.progress && r.time >= next_progress - 1e-9) {
      *options.progress << "soak: t = " << r.time << " s, RSS " << detail::residentBytes() / 1024 << " kB, updates "
                        << report.updates << ", non-finite periods " << report.non_finite_periods << std::endl;
      next_progress += 60.0;
    }
  };
  const auto wall = std::chrono::steady_clock::now();
  const Scenario calibrated = calibrateScenario(scenario, model);  // the file's load-data determination
  const std::unique_ptr<Plant> plant = makePlant(calibrated, model);
  report.summary = runScenario(calibrated, *plant, run);
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  report.simulated = report.summary.duration;
  return report;
}

// The soak's pass conditions, as messages (empty: passed):
//  - no NaN/Inf in the measured state, a command or the applied torque, in any period;
//  - the plant never failed;
//  - only the statuses Ok and FeedbackRejected (the latter is allowed: the estimator's feedback
//    under two contacts is noisy, and a rejected estimate keeps the last spring);
//  - every press stayed ≤ force_limit + force_tolerance, and at least half of them touched (max
//    force > 1 N): the hand pushes a point fixed in space, and a link moving away along the lap
//    faster than the hand comes in (2 cm over the ramp) is never reached; that is a miss, not a
//    fault, but a soak whose hands mostly miss tests nothing;
//  - the resident set grew by at most what the runner's per-update solve-time record takes
//    (8 bytes an update, reserved up front and touched as it fills) plus rss_slack bytes.
inline std::vector<std::string> checkSoak(const SoakReport& r, double force_limit, double force_tolerance, long rss_slack) {
  std::vector<std::string> failures;
  if (r.non_finite_periods > 0)
    failures.push_back(std::to_string(r.non_finite_periods) + " periods with NaN/Inf, the first at " +
                       std::to_string(r.first_non_finite_time) + " s");
  if (r.summary.plant_failed) failures.push_back("the plant failed at " + std::to_string(r.summary.duration) + " s");
  for (const auto& [status, count] : r.statuses)
    if (status != toString(ControllerStatus::Ok) && status != toString(ControllerStatus::FeedbackRejected))
      failures.push_back(std::to_string(count) + " updates with status " + status);
  for (size_t p = 0; p < r.presses.size(); ++p) {
    const PressRecord& press = r.presses[p];
    if (press.start > r.simulated) continue;
    if (press.max_force > force_limit + force_tolerance)
      failures.push_back("press " + std::to_string(p) + " on link " + std::to_string(press.link) + " reached " +
                         std::to_string(press.max_force) + " N at " + std::to_string(press.max_force_time) + " s");
  }
  if (2 * r.pressesReached() < r.pressesScheduled())
    failures.push_back("only " + std::to_string(r.pressesReached()) + " of " + std::to_string(r.pressesScheduled()) +
                       " presses reached their link");
  if (r.rss.size() >= 2) {
    const double updates = (r.rss.back().first - r.rss.front().first) / 1e-3;
    const long bound = static_cast<long>(8.0 * updates) + rss_slack;
    if (r.rssMaxGrowth() > bound)
      failures.push_back("resident set grew by " + std::to_string(r.rssMaxGrowth()) + " bytes, bound " + std::to_string(bound));
  }
  return failures;
}

// The figures as readable lines.
inline std::string toText(const SoakReport& r) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "soak: %.1f s simulated in %.1f s wall, %ld updates\n", r.simulated, r.wall_seconds,
                r.updates);
  out += line;
  out += "statuses:";
  for (const auto& [status, count] : r.statuses) out += " " + status + " " + std::to_string(count) + ";";
  std::snprintf(line, sizeof line, "\nnon-finite periods %ld; plant failed %s; solve time median %.3f ms, max %.3f ms\n",
                r.non_finite_periods, r.summary.plant_failed ? "yes" : "no", r.summary.solve_time_median_ms,
                r.summary.solve_time_max_ms);
  out += line;
  std::snprintf(line, sizeof line, "largest true force on links 1..6 not from a hand: %.2f N; on the body overall %.2f N (link %d)\n",
                r.max_other_body_force, r.summary.max_contact_force_N, r.summary.max_contact_force_link);
  out += line;
  std::snprintf(line, sizeof line, "presses: %d, %d of them reached their link (> 1 N), largest %.2f N\n",
                r.pressesScheduled(), r.pressesReached(), r.maxPressForce());
  out += line;
  out += "press | link | start [s] | end [s] | max |lambda| [N] | at [s] | in contact [s] | yield at touch [m/rad]\n";
  for (size_t p = 0; p < r.presses.size(); ++p) {
    const PressRecord& press = r.presses[p];
    if (press.start > r.simulated) continue;
    std::snprintf(line, sizeof line, "%zu | %d | %.2f | %.2f | %.2f | %.2f | %.2f | %.3f\n", p, press.link, press.start,
                  press.end, press.max_force, press.max_force_time, press.contact_time, press.yield_per_radian);
    out += line;
  }
  if (!r.rss.empty()) {
    std::snprintf(line, sizeof line, "RSS: %ld kB at %.0f s, %ld kB at %.0f s (growth %ld kB, largest %ld kB), %zu samples\n",
                  r.rss.front().second / 1024, r.rss.front().first, r.rss.back().second / 1024, r.rss.back().first,
                  r.rssGrowth() / 1024, r.rssMaxGrowth() / 1024, r.rss.size());
    out += line;
  }
  return out;
}

}  // namespace cfmpc::soak
