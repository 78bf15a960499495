// The MPC update as the closed loop runs it, cfmpc::Controller::update (references, contact feedback
// into springs, the warm start, Box-FDDP), replayed on recorded closed-loop inputs:
//   BM_MpcUpdate/contacts:0..2           the benchmark OCP's protocol (docs/benchmark-ocp.md), one Box-FDDP
//                                        iteration per update;
//   BM_MpcUpdateConverged/contacts:0..2  the same, solved to the stopping tolerance 5e-5 (≤ 10 iterations);
//   BM_MpcUpdateOffsetFree/contacts:0..2 BM_MpcUpdate as the offset-free MPC runs it (the shipped
//                                        scenarios' setting): a 1 kg payload in the controller's model
//                                        and a known joint torque d̂ in every node (the recorded inputs
//                                        are the nominal loop's, so its commands are not checked
//                                        against them, only their status);
//   BM_MpcUpdateOneSided/contacts:0..2   BM_MpcUpdate with one-sided springs (1 N smoothing), normal-only;
//   BM_MpcUpdateFriction/contacts:0..2   the same with the friction model (μ₀ = 0.5, README's): the
//                                        recorded contacts at rest are stuck springs, the friction form
//                                        of spring_contact.hpp; against BM_MpcUpdateOneSided, a stuck
//                                        contact's extra cost (commands not checked, only their status);
//   BM_MpcUpdateHorizon/T:5..40          BM_MpcUpdate with one contact over horizons of T = 5, 10, 20, 40
//                                        nodes (the cost against the horizon: linear is the goal);
//   BM_MpcUpdateContacts/contacts:0..7   BM_MpcUpdate with up to one contact per link (links 3, 7, then
//                                        4, 5, 6, 2, 1: tests/support/benchmark_ocp.hpp);
//   BM_MpcUpdateScenario/obstacle|hybrid every update of the scenario's closed loop, its own settings.
// Counters: per-call median, 99th percentile and worst wall time [µs], the rate 1e3 / median [kHz], mean solver
// iterations and active contacts per update, the fraction of updates that converged.
//
// Usage: cfmpc_bench_mpc [benchmark flags] [--scenario-dir=DIR] [--scenario-seconds=S] [path/to/lwr4plus.urdf]
//   --scenario-dir      where obstacle.yaml and hybrid.yaml are (default: the source tree's examples/scenarios)
//   --scenario-seconds  record and replay only the first S seconds of each scenario (default: all of it)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/scenario/scenario_runner.hpp"
#include "model_path.hpp"
#include "repetitions.hpp"
#include "support/mpc_protocol.hpp"

namespace {

using cfmpc::bench::die;
using cfmpc::bench::Recording;
using cfmpc::bench::RecordedUpdate;

std::string g_urdf_path;
std::string g_scenario_dir = CFMPC_SOURCE_SCENARIO_DIR;
double g_scenario_seconds = 0.0;  // 0: the whole scenario

// Recordings are made once per process (SetUp of every repetition would redo them otherwise).
const Recording& protocolRecording(int contacts, int iterations, int horizon = 5) {
  static std::map<std::tuple<int, int, int>, Recording> cache;
  const auto key = std::make_tuple(contacts, iterations, horizon);
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache
             .emplace(key, cfmpc::bench::recordEpisode(g_urdf_path, contacts,
                                                       cfmpc::bench::protocolSettings(iterations, horizon)))
             .first;
  return it->second;
}

// A replayed command must equal the recorded one: then the replay is the closed loop, update for
// update, and its warm starts are the ones the loop had.
void checkReplay(const cfmpc::Command& command, const RecordedUpdate& recorded, size_t index, bool accept_rejected_feedback) {
  const bool solved = command.status == cfmpc::ControllerStatus::Ok ||
                      (accept_rejected_feedback && command.status == cfmpc::ControllerStatus::FeedbackRejected);
  if (!solved) die("update " + std::to_string(index) + ": status " + cfmpc::toString(command.status));
  if ((command.torque - recorded.torque).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + recorded.torque.cwiseAbs().maxCoeff()))
    die("update " + std::to_string(index) + ": the replayed command differs from the recorded closed loop's");
}

double median(std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The q-quantile (0 < q < 1) of the calls' times: the smallest time that at least a fraction q of
// the calls do not exceed.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(std::ceil(q * static_cast<double>(v.size())) - 1.0);
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

// Times updates 1, 2, … of the recording through a Controller carried along, so that each is
// warm-started by the controller from its predecessor, as in the loop. Update 0, the loop's cold
// start, primes a fresh controller untimed; after the last update a fresh controller starts over.
// In a scenario the controller may reject some noisy feedback and still solve (FeedbackRejected),
// and its contact count varies, so the median per count is reported too.
enum class Variant { AsRecorded, OffsetFree, OneSided, Friction };

void replay(benchmark::State& state, const Recording& recording, bool scenario, Variant variant = Variant::AsRecorded) {
  const auto& updates = recording.updates;
  if (updates.size() < 2) die("a recording needs at least two updates");
  const bool offset_free = variant == Variant::OffsetFree, checked = variant == Variant::AsRecorded;
  cfmpc::ControllerSettings settings = recording.settings;
  if (variant == Variant::OneSided || variant == Variant::Friction) settings.contact_model.smoothing_force = 1.0;
  if (variant == Variant::Friction) settings.contact_model.friction_coefficient = 0.5;
  // The offset-free MPC's inputs: what 10 % heavier links miss at a pose of the protocol, as a known
  // torque, and a kilogram 5 cm out of the flange in the model.
  const Eigen::VectorXd disturbance = (Eigen::VectorXd(7) << 0.0, -2.4, 0.4, 2.1, -0.05, 0.57, -0.03).finished();
  const auto update = [&](cfmpc::Controller& controller, const RecordedUpdate& in) -> const cfmpc::Command& {
    return offset_free ? controller.update(in.time, in.state, in.feedback, disturbance)
                       : controller.update(in.time, in.state, in.feedback);
  };
  const auto fresh = [&] {
    auto controller = std::make_unique<cfmpc::Controller>(recording.model, settings, recording.references);
    if (offset_free) {
      const cfmpc::Inertia& nominal = recording.model->link(7).inertia;
      controller->setLinkInertia(7, nominal + cfmpc::Inertia{1.0, Eigen::Vector3d(0.0, 0.0, 0.128), Eigen::Matrix3d::Zero()});
    }
    const cfmpc::Command& first = update(*controller, updates[0]);
    if (checked) checkReplay(first, updates[0], 0, scenario);
    return controller;
  };
  auto controller = fresh();
  const auto calls = static_cast<size_t>(state.max_iterations);
  std::vector<double> call_us;  // per-call wall time [µs]
  std::vector<int> call_contacts;
  call_us.reserve(calls);
  call_contacts.reserve(calls);
  double iterations = 0.0, converged = 0.0;
  size_t k = 1;
  for (auto _ : state) {
    if (k == updates.size()) {
      state.PauseTiming();
      controller = fresh();
      k = 1;
      state.ResumeTiming();
    }
    const RecordedUpdate& in = updates[k];
    const auto start = std::chrono::steady_clock::now();
    const cfmpc::Command& command = update(*controller, in);
    const auto stop = std::chrono::steady_clock::now();
    call_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    if (checked) checkReplay(command, in, k, scenario);
    else if (command.status != cfmpc::ControllerStatus::Ok) die("update " + std::to_string(k) + ": not Ok");
    call_contacts.push_back(command.active_contacts);
    iterations += command.iterations;
    converged += command.solver_status == cfmpc::SolverStatus::Converged ? 1.0 : 0.0;
    ++k;
  }
  const double n = static_cast<double>(call_us.size());
  double contacts_sum = 0.0;
  for (int c : call_contacts) contacts_sum += c;
  if (scenario) {
    const int most = call_contacts.empty() ? 0 : *std::max_element(call_contacts.begin(), call_contacts.end());
    for (int c = 0; c <= most; ++c) {
      std::vector<double> subset;
      for (size_t i = 0; i < call_us.size(); ++i)
        if (call_contacts[i] == c) subset.push_back(call_us[i]);
      if (!subset.empty()) state.counters["median_us_" + std::to_string(c) + "c"] = median(subset);
    }
  }
  const double worst = call_us.empty() ? std::nan("") : *std::max_element(call_us.begin(), call_us.end());
  const double p99 = quantile(call_us, 0.99);
  const double mid = median(call_us);
  state.counters["median_us"] = mid;
  state.counters["p99_us"] = p99;
  state.counters["worst_us"] = worst;
  state.counters["rate_kHz"] = 1e3 / mid;
  state.counters["solver_iterations"] = iterations / n;
  state.counters["converged"] = converged / n;
  state.counters["contacts"] = contacts_sum / n;
}

void BM_MpcUpdate(benchmark::State& state) {
  replay(state, protocolRecording(static_cast<int>(state.range(0)), 1), false);
}

void BM_MpcUpdateConverged(benchmark::State& state) {
  replay(state, protocolRecording(static_cast<int>(state.range(0)), 10), false);
}

using cfmpc::bench::contactCounts;
using cfmpc::bench::statistics;

void BM_MpcUpdateOffsetFree(benchmark::State& state) {
  replay(state, protocolRecording(static_cast<int>(state.range(0)), 1), false, Variant::OffsetFree);
}

void BM_MpcUpdateOneSided(benchmark::State& state) {
  replay(state, protocolRecording(static_cast<int>(state.range(0)), 1), false, Variant::OneSided);
}

void BM_MpcUpdateFriction(benchmark::State& state) {
  replay(state, protocolRecording(static_cast<int>(state.range(0)), 1), false, Variant::Friction);
}

void BM_MpcUpdateHorizon(benchmark::State& state) {
  replay(state, protocolRecording(1, 1, static_cast<int>(state.range(0))), false);
}

void BM_MpcUpdateContacts(benchmark::State& state) {
  replay(state, protocolRecording(static_cast<int>(state.range(0)), 1), false);
}

BENCHMARK(BM_MpcUpdate)->Apply(contactCounts);
BENCHMARK(BM_MpcUpdateHorizon)->ArgName("T")->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Apply(statistics);
BENCHMARK(BM_MpcUpdateContacts)->ArgName("contacts")->DenseRange(0, cfmpc::benchmark_ocp::kMaxContacts)->Apply(statistics);
BENCHMARK(BM_MpcUpdateConverged)->Apply(contactCounts);
BENCHMARK(BM_MpcUpdateOffsetFree)->Apply(contactCounts);
BENCHMARK(BM_MpcUpdateOneSided)->Apply(contactCounts);
BENCHMARK(BM_MpcUpdateFriction)->Apply(contactCounts);

// The scenario's closed loop (cfmpc_scenario's, on the scenario's plant), recorded once: every
// update's time, measured state and feedback, and its command.
Recording recordScenario(const cfmpc::Scenario& scenario) {
  Recording r;
  r.model = std::make_shared<const cfmpc::Model>(cfmpc::loadUrdf(scenario.model_path));
  r.settings = scenario.controller;
  r.references = std::make_shared<const cfmpc::PiecewiseTrajectory>(scenario.reference);
  cfmpc::RunOptions options;
  options.observer = [&r](const cfmpc::PeriodRecord& period) {
    if (!period.updated) return;
    RecordedUpdate u;
    u.time = period.time;
    u.state = *period.measured_state;
    u.feedback.assign(period.feedback.begin(), period.feedback.end());
    u.torque = period.command->torque;
    r.updates.push_back(std::move(u));
  };
  const cfmpc::ScenarioSummary summary = cfmpc::runScenario(scenario, options);
  if (summary.plant_failed) die("scenario " + scenario.name + ": the plant failed");
  std::fprintf(stderr, "recorded %s: %zu updates, statuses", scenario.name.c_str(), r.updates.size());
  for (const auto& [status, count] : summary.status_counts) std::fprintf(stderr, " %s %d", status.c_str(), count);
  std::fprintf(stderr, "\n");
  return r;
}

// One repetition replays the whole recording once (its first update untimed), so every repetition
// times the same updates, with and without contact.
void registerScenario(const std::string& name) {
  std::vector<std::string> overrides;
  // A shorter run; its phases (figure windows, which the controller never sees) may end after it.
  if (g_scenario_seconds > 0.0) overrides = {"duration=" + std::to_string(g_scenario_seconds), "metrics.phases=[]"};
  auto scenario = std::make_shared<cfmpc::Scenario>(cfmpc::loadScenario(g_scenario_dir + "/" + name + ".yaml", overrides));
  if (scenario->update_mode != cfmpc::UpdateMode::LockStep)
    die("scenario " + name + ": replay needs update_mode lock_step (one update per control period)");
  const long updates = std::lround(scenario->duration / scenario->plant.control_period);
  auto recording = std::make_shared<Recording>();
  auto* b = benchmark::RegisterBenchmark(("BM_MpcUpdateScenario/" + name).c_str(), [=](benchmark::State& state) {
    if (recording->updates.empty()) *recording = recordScenario(*scenario);
    if (static_cast<long>(recording->updates.size()) != updates)
      die("scenario " + name + ": recorded " + std::to_string(recording->updates.size()) + " updates, expected " +
          std::to_string(updates));
    replay(state, *recording, true);
  });
  b->Iterations(updates - 1);
  statistics(b);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--scenario-dir=", 0) == 0) {
      g_scenario_dir = arg.substr(15);
    } else if (arg.rfind("--scenario-seconds=", 0) == 0) {
      g_scenario_seconds = std::stod(arg.substr(19));
    } else if (arg.rfind("--", 0) == 0) {
      std::fprintf(stderr, "unknown flag %s\n", arg.c_str());
      return 2;
    } else {
      g_urdf_path = arg;
    }
  }
  if (g_urdf_path.empty()) g_urdf_path = cfmpc::bench::defaultUrdfPath();
  for (const char* name : {"obstacle", "hybrid"}) {
    try {
      registerScenario(name);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "BM_MpcUpdateScenario/%s not registered: %s\n", name, e.what());
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
