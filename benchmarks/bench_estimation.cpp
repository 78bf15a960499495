// The contact estimator's update on the KUKA LWR IV+ (models/lwr4plus.urdf), one call per
// iteration, at a fixed generic q, as the proprioceptive feedback channel runs it:
//   BM_ContactParticleFilterUpdate/contacts:0  τ̂_ext = noise only (nothing detected);
//   BM_ContactParticleFilterUpdate/contacts:1  10 N along the inward normal at a point of link 7, plus noise;
//   BM_ContactParticleFilterUpdate/contacts:2  the same plus 10 N on link 3 (the hybrid scenario's
//                                              pair), plus noise;
//   BM_MomentumObserverUpdate                  MomentumObserver::update on a sampled trajectory.
//   BM_ProprioceptiveContactEstimatorUpdate/{base_sensor,joint_torques}/contacts:0|1|2,
//   BM_ProprioceptiveContactEstimatorUpdate/base_sensor_link5/contacts:2
//                                              ProprioceptiveContactEstimator::update (the observers
//                                              and the localizer, as a robot's loop calls it), with
//                                              and without the base F/T sensor, on the exact readings
//                                              of the arm at rest under the same pushes (the second on
//                                              link 3 or 5, see the registrations), after the tare.
//   BM_DisturbanceEstimatorUpdate              the offset-free MPC's estimate as the shipped files run it
//                                              (links 2-7, a payload on 7), learning on a slow
//                                              trajectory, with a 1 kg error in the readings.
// The noise is σ = 0.05 N m per joint (a fixed sequence of 4096 draws, cycled), the filter's
// residual_noise the same, its other settings the defaults (μ = 0.3: 4 columns per contact). Before
// timing it is warmed up for 400 runs, and the benchmark is skipped with an error if it then tracks
// another number of contacts than its argument. With the pair on links 7 and 3 it tracks links 7 and
// 2 (a normal push on link 3 loads joints 1 and 2 only; see contact_particle_filter.hpp).
// The estimator's readings have no noise: the residual is steady once the observers settle, so its
// localizer never meets the noisy samples that make the filter's benchmark re-choose a point; its
// noise model is the estimator's default (σ per joint from the sensors' noise, 0.1 N m floor).
// Counters: per-call median and worst wall time [µs] of the repetition, rate_Hz = 1e6 / median.
// Targets to compare with (not asserted): ≥ 2.2 kHz with one contact, ≥ 0.6 kHz with two (MCP-EP),
// i.e. ≤ 455 µs and ≤ 1667 µs per update.
//
// Usage: cfmpc_bench_estimation [benchmark flags] [path/to/lwr4plus.urdf]

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/estimation/contact_particle_filter.hpp"
#include "cfmpc/estimation/disturbance_estimator.hpp"
#include "cfmpc/estimation/momentum_observer.hpp"
#include "cfmpc/estimation/proprioceptive_contact_estimator.hpp"
#include "cfmpc/model/urdf.hpp"
#include "model_path.hpp"
#include "repetitions.hpp"

namespace {

std::string g_urdf_path;

const cfmpc::Model& model() {
  static const cfmpc::Model m = cfmpc::loadUrdf(g_urdf_path);
  return m;
}

Eigen::VectorXd genericQ() { return (Eigen::VectorXd(7) << 0.3, 0.6, -0.4, -1.2, 0.5, 0.8, 0.2).finished(); }

// 10 N along the inward normal at sample `index` of `link`'s surface: the force (world), its point
// (world) and its joint torque Jᵀf.
struct NormalPush {
  Eigen::Vector3d force, point;
  Eigen::VectorXd torque;
};

NormalPush normalPush(const cfmpc::ContactParticleFilter& filter, const cfmpc::Data& data, int link, size_t index) {
  const cfmpc::SurfacePoint& s = filter.surface(link).samples().at(index);
  const cfmpc::Transform& X = data.link_placement[static_cast<size_t>(link)];
  NormalPush p;
  p.force = -10.0 * (X.rotation * s.outward_normal);
  p.point = X.act(s.point);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, data.n);
  cfmpc::pointJacobian(data, link, s.point, J);
  p.torque = J.transpose() * p.force;
  return p;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

void perCallCounters(benchmark::State& state, const std::vector<double>& call_us) {
  const double mid = median(call_us);
  state.counters["median_us"] = mid;
  state.counters["worst_us"] = call_us.empty() ? std::nan("") : *std::max_element(call_us.begin(), call_us.end());
  state.counters["rate_Hz"] = 1e6 / mid;
  state.SetItemsProcessed(static_cast<int64_t>(call_us.size()));
}

// `refined`: the reported point refined in the tangent plane (the default), or the best particle's
// (point_refinement = 0), to weigh the refinement's cost.
void BM_ContactParticleFilterUpdate(benchmark::State& state, bool refined) {
  const int contacts = static_cast<int>(state.range(0));
  const cfmpc::Model& m = model();
  cfmpc::Data data(m);
  const Eigen::VectorXd q = genericQ();
  cfmpc::forwardKinematics(m, data, q);
  constexpr double kSigma = 0.05;  // [N m]
  cfmpc::ContactParticleFilterSettings settings;
  settings.residual_noise = kSigma;
  if (!refined) settings.point_refinement = 0.0;
  cfmpc::ContactParticleFilter filter(m, settings);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);
  if (contacts >= 1) tau += normalPush(filter, data, 7, 0).torque;
  if (contacts >= 2) tau += normalPush(filter, data, 3, 137).torque;
  constexpr int kDraws = 4096;
  Eigen::MatrixXd noisy(7, kDraws);
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, kSigma);
  for (int k = 0; k < kDraws; ++k)
    for (int i = 0; i < 7; ++i) noisy(i, k) = tau(i) + noise(random);
  int draw = 0;
  for (int run = 0; run < 400; ++run) filter.update(q, noisy.col(draw++ % kDraws), 1e-3);
  if (static_cast<int>(filter.contacts().size()) != contacts) {
    state.SkipWithError(("after the warm-up the filter tracks " + std::to_string(filter.contacts().size()) +
                         " contacts, not " + std::to_string(contacts)).c_str());
    return;
  }
  std::vector<double> call_us;
  call_us.reserve(static_cast<size_t>(state.max_iterations));
  size_t tracked = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    filter.update(q, noisy.col(draw++ % kDraws), 1e-3);
    const auto stop = std::chrono::steady_clock::now();
    call_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    tracked += filter.contacts().size();
    benchmark::DoNotOptimize(filter.residualCost());
    benchmark::ClobberMemory();
  }
  perCallCounters(state, call_us);
  state.counters["contacts"] = call_us.empty() ? 0.0 : static_cast<double>(tracked) / static_cast<double>(call_us.size());
}

void BM_MomentumObserverUpdate(benchmark::State& state) {
  const cfmpc::Model& m = model();
  cfmpc::MomentumObserver observer(m);
  const int samples = 256;
  Eigen::MatrixXd qs(7, samples), vs(7, samples), taus(7, samples);
  for (int k = 0; k < samples; ++k) {
    const double t = 1e-3 * k;
    for (int i = 0; i < 7; ++i) {
      qs(i, k) = 0.3 * std::sin(3.0 * t + i);
      vs(i, k) = 0.9 * std::cos(3.0 * t + i);
      taus(i, k) = 5.0 * std::sin(2.0 * t - i);
    }
  }
  observer.reset(qs.col(0), vs.col(0));
  std::vector<double> call_us;
  call_us.reserve(static_cast<size_t>(state.max_iterations));
  int k = 1;
  for (auto _ : state) {
    if (k == samples) {
      state.PauseTiming();
      observer.reset(qs.col(0), vs.col(0));
      k = 1;
      state.ResumeTiming();
    }
    const auto start = std::chrono::steady_clock::now();
    const Eigen::VectorXd& r = observer.update(qs.col(k), vs.col(k), taus.col(k));
    const auto stop = std::chrono::steady_clock::now();
    call_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    benchmark::DoNotOptimize(r.data());
    benchmark::ClobberMemory();
    ++k;
  }
  perCallCounters(state, call_us);
}

void BM_DisturbanceEstimatorUpdate(benchmark::State& state) {
  const cfmpc::Model& m = model();
  cfmpc::DisturbanceEstimatorSettings settings;
  settings.gravity.links = {2, 3, 4, 5, 6, 7};
  settings.gravity.payload_link = 7;
  settings.learn_in_contact = true;
  cfmpc::DisturbanceEstimator estimator(m, settings);
  cfmpc::Model heavier = m.withLinkInertia(7, m.link(7).inertia + cfmpc::Inertia{1.0, Eigen::Vector3d(0, 0, 0.128), Eigen::Matrix3d::Zero()});
  cfmpc::Data data(heavier);
  const int samples = 2048;
  Eigen::MatrixXd qs(7, samples), vs(7, samples), taus(7, samples);
  for (int k = 0; k < samples; ++k) {
    const double t = 1e-3 * k;
    for (int i = 0; i < 7; ++i) {
      qs(i, k) = 0.3 + 0.05 * std::sin(t + i);  // 0.05 rad/s at most: below the learning speed
      vs(i, k) = 0.05 * std::cos(t + i);
    }
    taus.col(k) = cfmpc::gravityTorque(heavier, data, qs.col(k));
  }
  estimator.reset(qs.col(0), vs.col(0), 0.0);
  std::vector<double> call_us;
  call_us.reserve(static_cast<size_t>(state.max_iterations));
  int k = 1;
  double t = 0.0;
  for (auto _ : state) {
    if (k == samples) k = 1;  // the trajectory again, the estimate carried on
    t += 1e-3;
    const auto start = std::chrono::steady_clock::now();
    const Eigen::VectorXd& d = estimator.update(t, qs.col(k), vs.col(k), taus.col(k), {});
    const auto stop = std::chrono::steady_clock::now();
    call_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    benchmark::DoNotOptimize(d.data());
    benchmark::ClobberMemory();
    ++k;
  }
  perCallCounters(state, call_us);
}

// ProprioceptiveContactEstimator::update on what the sensors of the arm at rest at genericQ() read
// under the first `contacts` of BM_ContactParticleFilterUpdate's pushes (link 7 sample 0, then
// `second_link` sample 137): τ_J = g(q) − Σ J_iᵀ f_i, W_s = W_g(q) + Σ (f_i; r_i × f_i)
// (M q̈ + C q̇ + g = τ_J + Σ J_iᵀ f_i at q̈ = q̇ = 0). Free for the tare (0.2 s), pushed from then on;
// timed after 400 pushed updates.
void BM_ProprioceptiveContactEstimatorUpdate(benchmark::State& state, bool base_sensor, int second_link) {
  const int contacts = static_cast<int>(state.range(0));
  const cfmpc::Model& m = model();
  cfmpc::Data data(m);
  const Eigen::VectorXd q = genericQ(), v = Eigen::VectorXd::Zero(7);
  const Eigen::VectorXd free_torque = cfmpc::gravityTorque(m, data, q);
  cfmpc::forwardKinematics(m, data, q);
  cfmpc::Vector6d free_wrench = cfmpc::Vector6d::Zero();
  for (int k = 0; k < m.numLinks(); ++k) {
    const cfmpc::Inertia& I = m.link(k).inertia;
    const Eigen::Vector3d weight = I.mass * m.gravity(), at = data.link_placement[static_cast<size_t>(k)].act(I.com);
    free_wrench.head<3>() += weight;
    free_wrench.tail<3>() += at.cross(weight);
  }
  cfmpc::ProprioceptiveContactEstimatorSettings settings;
  settings.base_sensor = base_sensor;
  settings.tare_time = 0.2;
  cfmpc::ProprioceptiveContactEstimator estimator(m, settings);
  // Stage c: the readings under the first c pushes.
  std::vector<Eigen::VectorXd> torques{free_torque};
  std::vector<cfmpc::Vector6d, Eigen::aligned_allocator<cfmpc::Vector6d>> wrenches{free_wrench};
  const std::pair<int, size_t> pushes[] = {{7, 0}, {second_link, 137}};
  for (int c = 0; c < contacts; ++c) {
    const NormalPush p = normalPush(estimator.localizer(), data, pushes[c].first, pushes[c].second);
    torques.push_back(torques.back() - p.torque);
    cfmpc::Vector6d w = wrenches.back();
    w.head<3>() += p.force;
    w.tail<3>() += p.point.cross(p.force);
    wrenches.push_back(w);
  }
  const double period = settings.observer.sample_period;
  long sample = 0;
  const auto readings = [&](size_t stage) {
    const cfmpc::Vector6d* wrench = base_sensor ? &wrenches[stage] : nullptr;
    return cfmpc::ArmSensorReadings{period * static_cast<double>(sample++), q, v, torques[stage], wrench};
  };
  // The pushes come one at a time, 200 samples apart: the filter looks for a second contact once the
  // first has settled, and the noise-free pair on links 7 and 5, met at once, is reported as one.
  const long tare_samples = std::lround(settings.tare_time / period) + 1;
  while (sample < tare_samples) estimator.update(readings(0));
  for (size_t stage = 1; stage <= static_cast<size_t>(contacts); ++stage)
    for (int k = 0; k < 200; ++k) estimator.update(readings(stage));
  for (int k = 0; k < 400; ++k) estimator.update(readings(static_cast<size_t>(contacts)));
  if (!estimator.tared() || static_cast<int>(estimator.contacts().size()) != contacts) {
    state.SkipWithError(("after the tare and the warm-up the estimator reports " +
                         std::to_string(estimator.contacts().size()) + " contacts, not " + std::to_string(contacts))
                            .c_str());
    return;
  }
  std::vector<double> call_us;
  call_us.reserve(static_cast<size_t>(state.max_iterations));
  size_t reported = 0;
  for (auto _ : state) {
    const cfmpc::ArmSensorReadings r = readings(static_cast<size_t>(contacts));
    const auto start = std::chrono::steady_clock::now();
    const cfmpc::Span<cfmpc::ContactFeedback> found = estimator.update(r);
    const auto stop = std::chrono::steady_clock::now();
    call_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    reported += found.size();
    benchmark::DoNotOptimize(found.begin());
    benchmark::ClobberMemory();
  }
  perCallCounters(state, call_us);
  state.counters["contacts"] = call_us.empty() ? 0.0 : static_cast<double>(reported) / static_cast<double>(call_us.size());
}

using cfmpc::bench::contactCounts;
using cfmpc::bench::statistics;

BENCHMARK_CAPTURE(BM_ContactParticleFilterUpdate, refined, true)->Apply(contactCounts);
BENCHMARK_CAPTURE(BM_ContactParticleFilterUpdate, best_particle, false)->Apply(contactCounts);
BENCHMARK(BM_MomentumObserverUpdate)->Apply(statistics);
// The second push: on link 3 (the filter's pair; found on links 7 and 3) with the base sensor; on
// link 5 with the joint torques alone, which report the pair on links 7 and 3 as one contact on
// link 7 (a normal push on link 3 loads joints 1 and 2 only); and on link 5 with the base sensor, to
// weigh its rows on the same pair (both find that pair on links 7 and 6: the point is on link 5's
// distal sphere, inside link 6's).
BENCHMARK_CAPTURE(BM_ProprioceptiveContactEstimatorUpdate, base_sensor, true, 3)->Apply(contactCounts);
BENCHMARK_CAPTURE(BM_ProprioceptiveContactEstimatorUpdate, joint_torques, false, 5)->Apply(contactCounts);
BENCHMARK_CAPTURE(BM_ProprioceptiveContactEstimatorUpdate, base_sensor_link5, true, 5)->ArgName("contacts")->Arg(2)->Apply(statistics);
BENCHMARK(BM_DisturbanceEstimatorUpdate)->Iterations(20000)->Apply(statistics);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) == 0) {
      std::fprintf(stderr, "unknown flag %s\n", arg.c_str());
      return 2;
    }
    g_urdf_path = arg;
  }
  if (g_urdf_path.empty()) g_urdf_path = cfmpc::bench::defaultUrdfPath();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
