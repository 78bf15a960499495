#pragma once
// The controller on a robot (paper Fig. 5, §IV): three parties at three rates, each using the latest
// data of the others and none waiting for another.
//
//   MPC thread (owned here, as fast as it can): latest x̃ and latest feedback → Controller::update →
//       publish the solution (u₀, K₀, x₀);
//   control loop (the caller's 1 kHz thread): control(t, x) publishes x̃ and returns
//       u = u₀ + K₀ (x − x₀) of the latest solution, clamped to the torque limits (computePolicyTorque);
//   feedback source (the caller's estimator thread, e.g. MCP-EP): setFeedback(contacts).
//
// What crosses between threads goes through LatestValue triple buffers, so control() and
// setFeedback() are wait-free, allocate nothing and never throw.
//
// Fallback: control() returns gravity compensation g(q), clamped, when there is no usable solution:
// none yet, the latest update failed, or the solution is older than maximum_solution_age. The age
// of a solution is t − (the time of the state it was computed from), on the caller's clock. u₀ + K₀
// (x − x₀) is the OCP's own policy over its first node (Δt = 25 ms), so it is still meaningful a few
// periods late; once the MPC thread has stalled that long the plan it had no longer describes the
// motion, and holding the arm against gravity is the command that adds no energy of its own. It is
// the Controller's safe command too.
//
// Statistics are counted with relaxed atomics, each counter by one thread; statistics() may be
// called from any thread. Each counter is exact; a snapshot taken while running is not one instant.

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "cfmpc/mpc/latest_value.hpp"
#include "cfmpc/mpc/reference_trajectory.hpp"
#include "cfmpc/ocp/contact_feedback_check.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

struct RealTimeRunnerSettings {
  // [s] nominal time between control() calls, on the steady clock: the unit of solution ages and of
  // deadlines.
  double control_period = 1e-3;
  // A control tick that starts more than this many periods after the previous one plus a period
  // counts as a deadline miss (sleep_until wakes a little late as a rule; half a period late is a
  // tick the robot feels).
  double deadline_tolerance = 0.5;
  // [s] on the caller's clock: older solutions are not used (see the fallback above). Ten periods:
  // an order above the usual age (one or two periods when a solve takes under a period), so that
  // scheduling jitter does not trigger it, and well within the OCP's first node.
  double maximum_solution_age = 10e-3;
  // Feedback entries kept beyond one per link: a duplicate then reaches the Controller, which rejects
  // and reports it, instead of being dropped here unseen.
  int extra_feedback_capacity = 4;
  // false: the MPC thread updates only when a new state or new feedback has arrived, and otherwise
  // sleeps idle_sleep; true: it also re-solves the same data (one more warm-started iteration).
  bool resolve_without_new_data = false;
  double idle_sleep = 50e-6;  // [s]: shorter than an update, a twentieth of a period
  // SCHED_FIFO priority of the MPC thread (1..99), 0: the default policy. Needs CAP_SYS_NICE or an
  // rtprio limit; without it the thread runs under the default policy (see statistics()).
  int mpc_priority = 0;
  int mpc_cpu = -1;  // the CPU to pin the MPC thread to; -1: any
};

enum class ControlStatus {
  Solution,         // u₀ + K₀ (x − x₀) of the latest solution
  NoSolution,       // no solution yet: gravity compensation
  StaleSolution,    // the latest solution is older than maximum_solution_age (or from the future): gravity compensation
  ControllerFault,  // the latest update ended with a fault status: gravity compensation
  NonFiniteState,   // x or t had NaN/Inf: gravity compensation at the last finite q; x is not passed on
  InvalidSize,      // x is not 2n or the torque is not n: nothing written
};

const char* toString(ControlStatus status);

// What the MPC thread publishes after each update.
struct RealTimeSolution {
  explicit RealTimeSolution(int nv)
      : torque(Eigen::VectorXd::Zero(nv)), feedback_gain(Eigen::MatrixXd::Zero(nv, 2 * nv)), state(Eigen::VectorXd::Zero(2 * nv)) {}
  Eigen::VectorXd torque;         // n, u₀
  Eigen::MatrixXd feedback_gain;  // n x 2n, K₀
  Eigen::VectorXd state;          // 2n, x₀
  double time = 0.0;              // [s] caller's clock: when the state it was computed from was measured
  ControllerStatus status = ControllerStatus::Ok;
  std::int64_t sequence = 0;      // 1, 2, … per update; 0: nothing solved yet
  double solve_time = 0.0;        // [s] of the update
  int active_contacts = 0;        // springs in the OCP
};

struct RealTimeStatistics {
  static constexpr int kAgeBins = 32;
  static constexpr int kControlStatusCount = static_cast<int>(ControlStatus::InvalidSize) + 1;
  // Control side.
  std::int64_t control_ticks = 0;                          // control() calls
  std::array<std::int64_t, kControlStatusCount> control_status{};  // ticks by ControlStatus; they sum to control_ticks
  std::int64_t deadline_misses = 0;
  double max_tick_interval_us = 0.0;                       // between the starts of consecutive ticks
  double max_control_time_us = 0.0;                        // spent inside control()
  // Solutions used, by age in control periods (rounded); the last bin holds that age and above.
  std::array<std::int64_t, kAgeBins> age_histogram{};
  double max_age_periods = 0.0, mean_age_periods = 0.0;
  // MPC side.
  std::int64_t mpc_updates = 0;
  std::array<std::int64_t, kControllerStatusCount> update_status{};  // updates by ControllerStatus (controller.hpp)
  std::int64_t updates_with_contacts = 0;                  // updates with at least one spring in the OCP
  double mean_solve_time_us = 0.0, max_solve_time_us = 0.0;
  bool mpc_real_time_priority = false;                     // SCHED_FIFO applied to the MPC thread
  bool mpc_pinned = false;                                 // affinity applied
  // Feedback side.
  std::int64_t feedback_sets = 0;                          // setFeedback() calls
  std::int64_t feedback_truncated = 0;                     // calls with more entries than the capacity

  std::int64_t solutionsUsed() const { return control_status[static_cast<int>(ControlStatus::Solution)]; }
  std::int64_t fallbacks() const { return control_ticks - solutionsUsed(); }
  // The median age of the solutions used [control periods], from the histogram; 0 if none was used.
  int medianAgePeriods() const;
};

// The counters as a few readable lines.
std::string toText(const RealTimeStatistics& statistics);

// Best effort, Linux only: true if the thread now runs under SCHED_FIFO at `priority` / on `cpu`.
bool setRealTimePriority(std::thread::native_handle_type thread, int priority);
bool pinToCpu(std::thread::native_handle_type thread, int cpu);

class RealTimeRunner {
 public:
  // Throws std::invalid_argument on bad settings (here, or those the Controller rejects).
  RealTimeRunner(std::shared_ptr<const Model> model, const ControllerSettings& controller_settings,
                 std::shared_ptr<const ReferenceTrajectory> references, const RealTimeRunnerSettings& settings = {});
  ~RealTimeRunner();  // stop()
  RealTimeRunner(const RealTimeRunner&) = delete;
  RealTimeRunner& operator=(const RealTimeRunner&) = delete;

  // Starts the MPC thread (a no-op if running); it solves once the first state arrives. Throws
  // std::system_error if the thread cannot be created.
  void start();
  // Stops and joins the MPC thread (a no-op if stopped). The solution it last published stays in use
  // until it is too old.
  void stop();
  bool running() const { return running_.load(std::memory_order_relaxed); }

  // The control loop, from one thread only, every control period: publishes x = (q, v) measured at t
  // [s] for the MPC and writes the command into `torque` (n). Wait-free, no allocation, no throw.
  ControlStatus control(double t, const Eigen::Ref<const Eigen::VectorXd>& state, Eigen::Ref<Eigen::VectorXd> torque) noexcept;

  // The feedback source, from one thread only: the contacts now in force, replacing the previous set
  // (empty: no contact). Entries beyond the capacity are dropped and counted. Wait-free, no allocation.
  void setFeedback(Span<ContactFeedback> feedback);

  RealTimeStatistics statistics() const;
  // The latest solution the control loop has seen; from the control thread only.
  const RealTimeSolution& lastSolution() { return solutions_.read(); }
  // The Controller, e.g. for its settings; its state only while stopped.
  const Controller& controller() const { return controller_; }
  const RealTimeRunnerSettings& settings() const { return settings_; }
  int feedbackCapacity() const { return feedback_capacity_; }

 private:
  struct MeasuredState {
    Eigen::VectorXd x;  // 2n
    double time = 0.0;  // [s] caller's clock
    std::int64_t sequence = 0;  // 0: none yet
  };
  struct FeedbackSet {
    std::vector<ContactFeedback> entries;  // capacity, the first `count` in use
    std::size_t count = 0;
    std::int64_t sequence = 0;
  };
  // A maximum kept by its only writer: no compare-and-swap needed.
  struct Maximum {
    std::atomic<std::int64_t> value{0};
    void note(std::int64_t v) {
      if (v > value.load(std::memory_order_relaxed)) value.store(v, std::memory_order_relaxed);
    }
  };
  struct Counter {
    std::atomic<std::int64_t> value{0};
    void add(std::int64_t v = 1) { value.store(value.load(std::memory_order_relaxed) + v, std::memory_order_relaxed); }
  };

  void mpcLoop();
  void gravityCompensation(Eigen::Ref<Eigen::VectorXd> torque);

  std::shared_ptr<const Model> model_;
  RealTimeRunnerSettings settings_;
  Controller controller_;  // the MPC thread's while running
  int feedback_capacity_;

  LatestValue<MeasuredState> states_;        // control → MPC
  LatestValue<FeedbackSet> feedback_;        // feedback source → MPC
  LatestValue<RealTimeSolution> solutions_;  // MPC → control

  // Control thread's own.
  Data control_data_;             // for g(q)
  Eigen::VectorXd last_finite_q_;  // nq
  Eigen::VectorXd state_error_;    // nq + nv, scratch of computePolicyTorque: x − x₀
  std::int64_t state_sequence_ = 0;
  std::int64_t previous_tick_ns_ = -1;  // steady clock; -1: no tick yet
  // Feedback thread's own.
  std::int64_t feedback_sequence_ = 0;
  // MPC thread's own (kept across stop() and start(), which join() orders).
  std::int64_t solution_sequence_ = 0;

  std::atomic<bool> running_{false};
  std::thread mpc_thread_;
  std::atomic<bool> mpc_real_time_priority_{false}, mpc_pinned_{false};

  // Written by the control thread.
  Counter control_ticks_, deadline_misses_, age_sum_ns_, ages_counted_;
  std::array<Counter, RealTimeStatistics::kControlStatusCount> control_status_;
  std::array<Counter, RealTimeStatistics::kAgeBins> age_histogram_;
  Maximum max_tick_interval_ns_, max_control_time_ns_, max_age_ns_;
  // Written by the MPC thread.
  Counter mpc_updates_, updates_with_contacts_, solve_time_sum_ns_;
  std::array<Counter, kControllerStatusCount> update_status_;
  Maximum max_solve_time_ns_;
  // Written by the feedback thread.
  Counter feedback_sets_, feedback_truncated_;
};

}  // namespace cfmpc
