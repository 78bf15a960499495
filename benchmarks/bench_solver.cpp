// Box-FDDP on the benchmark OCP of docs/benchmark-ocp.md (tests/support/benchmark_ocp.hpp), with 0,
// 1 and 2 contacts: one node's calc and calcDiff, one solver iteration, and solves run to the
// stopping tolerance from a cold start and warm-started as the MPC protocol does. Counters report
// iterations per solve.
//
// Usage: cfmpc_bench_solver [benchmark flags] [path/to/lwr4plus.urdf]

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/solver/box_fddp.hpp"
#include "model_path.hpp"
#include "support/benchmark_ocp.hpp"

namespace {

std::string g_urdf_path;

struct Trajectory {
  std::vector<Eigen::VectorXd> xs, us;
};

// The MPC protocol's data: 300 updates from x₀, each applying u₀ for 1 ms to a plant (semi-implicit
// Euler at 0.25 ms, pushed by the same springs the OCP predicts with, so that plant and prediction
// agree) and re-solving to convergence warm-started from the last solution with its first state
// replaced by the measured one. Stores every measured state and the guess each solve started from.
struct ProtocolPool {
  std::vector<Eigen::VectorXd> measured;
  std::vector<Trajectory> guesses;
};

ProtocolPool makeProtocolPool(cfmpc::ContactOcp& ocp, int updates) {
  using namespace cfmpc;
  const Model& model = ocp.model();
  const int n = model.nq();
  BoxFddpSettings settings;
  BoxFddp solver(ocp.problem(), settings);
  Eigen::VectorXd x = benchmark_ocp::initialState();
  Data plant(model);
  Trajectory guess{ocp.problem().initialStates(), ocp.problem().zeroControls()};
  for (auto& u : guess.us) u = gravityTorque(model, plant, x.head(n));
  for (auto& xt : guess.xs) xt = x;
  ProtocolPool pool;
  std::vector<PointForce> springs;
  for (int i = 0; i < updates; ++i) {
    guess.xs[0] = x;
    pool.measured.push_back(x);
    pool.guesses.push_back(guess);
    ocp.problem().setInitialState(x);
    solver.solve(guess.xs, guess.us);
    guess.xs = solver.xs();
    guess.us = solver.us();
    for (int k = 0; k < 4; ++k) {
      forwardKinematics(model, plant, x.head(n));
      springs.clear();
      for (const SpringContact& c : ocp.contacts().active())
        springs.push_back(PointForce{c.link, c.point_in_link, c.force(pointPosition(plant, c.link, c.point_in_link))});
      forwardDynamics(model, plant, x.head(n), x.tail(n), solver.us()[0], springs);
      x.tail(n) += 2.5e-4 * plant.ddq;
      x.head(n) += 2.5e-4 * x.tail(n);
    }
  }
  return pool;
}

class BenchmarkOcp : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State& state) override {
    const int contacts = static_cast<int>(state.range(0));
    if (ocp_ && contacts_ == contacts) return;
    contacts_ = contacts;
    ocp_ = cfmpc::benchmark_ocp::make(contacts, g_urdf_path);
    pool_ = makeProtocolPool(*ocp_, 300);
  }

 protected:
  std::unique_ptr<cfmpc::ContactOcp> ocp_;
  int contacts_ = -1;
  ProtocolPool pool_;
};

BENCHMARK_DEFINE_F(BenchmarkOcp, BM_NodeCalc)(benchmark::State& state) {
  const cfmpc::ActionModel& node = ocp_->problem().runningModel(0);
  auto data = node.createData();
  size_t i = 0;
  for (auto _ : state) {
    const Trajectory& g = pool_.guesses[i++ % pool_.guesses.size()];
    node.calc(*data, g.xs[0], g.us[0]);
    benchmark::DoNotOptimize(data->cost);
    benchmark::ClobberMemory();
  }
}

BENCHMARK_DEFINE_F(BenchmarkOcp, BM_NodeCalcDiff)(benchmark::State& state) {
  const cfmpc::ActionModel& node = ocp_->problem().runningModel(0);
  auto data = node.createData();
  size_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const Trajectory& g = pool_.guesses[i++ % pool_.guesses.size()];
    node.calc(*data, g.xs[0], g.us[0]);
    state.ResumeTiming();
    node.calcDiff(*data, g.xs[0], g.us[0]);
    benchmark::DoNotOptimize(data->Fx.data());
    benchmark::ClobberMemory();
  }
}

// One Box-FDDP iteration (calc and calcDiff of the 6 nodes, backward pass, line search) from the
// MPC protocol's guesses.
BENCHMARK_DEFINE_F(BenchmarkOcp, BM_SolverIteration)(benchmark::State& state) {
  cfmpc::BoxFddpSettings settings;
  settings.max_iterations = 1;
  cfmpc::BoxFddp solver(ocp_->problem(), settings);
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % pool_.guesses.size();
    ocp_->problem().setInitialState(pool_.measured[k]);
    benchmark::DoNotOptimize(solver.solve(pool_.guesses[k].xs, pool_.guesses[k].us).cost);
  }
}

// Solves to the stopping tolerance 5e-5: cold, from x₀ held and gravity compensation; warm, as the
// MPC protocol re-solves after each 1 ms step.
void solveToConvergence(benchmark::State& state, cfmpc::ContactOcp& ocp, const ProtocolPool& pool, bool warm) {
  cfmpc::BoxFddpSettings settings;
  cfmpc::BoxFddp solver(ocp.problem(), settings);
  size_t i = 0;
  double iterations = 0.0, solves = 0.0;
  for (auto _ : state) {
    const size_t k = warm ? 1 + i++ % (pool.guesses.size() - 1) : 0;
    ocp.problem().setInitialState(pool.measured[k]);
    const cfmpc::BoxFddpResult& r = solver.solve(pool.guesses[k].xs, pool.guesses[k].us);
    iterations += r.iterations;
    solves += 1.0;
  }
  state.counters["iterations"] = iterations / solves;
}

BENCHMARK_DEFINE_F(BenchmarkOcp, BM_SolverConvergedCold)(benchmark::State& state) {
  solveToConvergence(state, *ocp_, pool_, false);
}
BENCHMARK_DEFINE_F(BenchmarkOcp, BM_SolverConvergedWarm)(benchmark::State& state) {
  solveToConvergence(state, *ocp_, pool_, true);
}

void contactCounts(benchmark::internal::Benchmark* b) {
  b->ArgName("contacts")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
  b->Repetitions(5)->ComputeStatistics("max", [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end());
  })->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
  b->ReportAggregatesOnly(true);
}

BENCHMARK_REGISTER_F(BenchmarkOcp, BM_NodeCalc)->Apply(contactCounts);
BENCHMARK_REGISTER_F(BenchmarkOcp, BM_NodeCalcDiff)->Apply(contactCounts);
BENCHMARK_REGISTER_F(BenchmarkOcp, BM_SolverIteration)->Apply(contactCounts);
BENCHMARK_REGISTER_F(BenchmarkOcp, BM_SolverConvergedCold)->Apply(contactCounts);
BENCHMARK_REGISTER_F(BenchmarkOcp, BM_SolverConvergedWarm)->Apply(contactCounts);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  g_urdf_path = argc > 1 ? argv[1] : cfmpc::bench::defaultUrdfPath();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
