// The real-time runner: the MPC thread and the wait-free control and feedback sides (see
// real_time_runner.hpp).

#include "cfmpc/mpc/real_time_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/effort_limits.hpp"

#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#endif

namespace cfmpc {
namespace {

std::int64_t steadyNanoseconds() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::int64_t toNanoseconds(double seconds) { return std::llround(seconds * 1e9); }

bool usable(ControllerStatus status) {
  return status == ControllerStatus::Ok || status == ControllerStatus::FeedbackRejected;
}

void checkSettings(const RealTimeRunnerSettings& s) {
  const auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument(std::string("RealTimeRunnerSettings: ") + name + " = " + std::to_string(v) +
                                  ", expected finite and > 0");
  };
  positive(s.control_period, "control_period");
  positive(s.maximum_solution_age, "maximum_solution_age");
  positive(s.idle_sleep, "idle_sleep");
  if (!(std::isfinite(s.deadline_tolerance) && s.deadline_tolerance >= 0.0))
    throw std::invalid_argument("RealTimeRunnerSettings: deadline_tolerance = " + std::to_string(s.deadline_tolerance) +
                                ", expected finite and >= 0 control periods");
  if (s.extra_feedback_capacity < 0)
    throw std::invalid_argument("RealTimeRunnerSettings: extra_feedback_capacity = " +
                                std::to_string(s.extra_feedback_capacity) + ", expected >= 0");
  if (s.mpc_priority < 0 || s.mpc_priority > 99)
    throw std::invalid_argument("RealTimeRunnerSettings: mpc_priority = " + std::to_string(s.mpc_priority) +
                                ", expected 0 (default policy) or a SCHED_FIFO priority 1..99");
  if (s.mpc_cpu < -1)
    throw std::invalid_argument("RealTimeRunnerSettings: mpc_cpu = " + std::to_string(s.mpc_cpu) +
                                ", expected -1 (any) or a CPU index");
}

}  // namespace

int RealTimeStatistics::medianAgePeriods() const {
  std::int64_t total = 0;
  for (std::int64_t c : age_histogram) total += c;
  if (total == 0) return 0;
  std::int64_t below = 0;
  for (int bin = 0; bin < kAgeBins; ++bin) {
    below += age_histogram[static_cast<size_t>(bin)];
    if (2 * below >= total) return bin;
  }
  return kAgeBins - 1;
}

std::string toText(const RealTimeStatistics& s) {
  std::ostringstream t;
  t << std::fixed << std::setprecision(1);
  t << "  control ticks " << s.control_ticks << ":";
  for (int i = 0; i < RealTimeStatistics::kControlStatusCount; ++i)
    if (s.control_status[static_cast<size_t>(i)] > 0)
      t << " " << toString(static_cast<ControlStatus>(i)) << " " << s.control_status[static_cast<size_t>(i)];
  t << "; deadline misses " << s.deadline_misses << ", longest period " << s.max_tick_interval_us
    << " us, longest control() " << s.max_control_time_us << " us\n";
  t << "  solution age [periods]: median " << s.medianAgePeriods() << ", mean " << std::setprecision(2)
    << s.mean_age_periods << ", max " << s.max_age_periods << "\n" << std::setprecision(1);
  t << "  MPC updates " << s.mpc_updates << ":";
  for (int i = 0; i < kControllerStatusCount; ++i)
    if (s.update_status[static_cast<size_t>(i)] > 0)
      t << " " << toString(static_cast<ControllerStatus>(i)) << " " << s.update_status[static_cast<size_t>(i)];
  t << "; with contacts " << s.updates_with_contacts << "; solve time mean " << s.mean_solve_time_us << " us, max "
    << s.max_solve_time_us << " us; SCHED_FIFO " << (s.mpc_real_time_priority ? "yes" : "no") << ", pinned "
    << (s.mpc_pinned ? "yes" : "no") << "\n";
  t << "  feedback sets " << s.feedback_sets << ", truncated " << s.feedback_truncated << "\n";
  return t.str();
}

bool setRealTimePriority(std::thread::native_handle_type thread, int priority) {
#ifdef __linux__
  sched_param parameter{};
  parameter.sched_priority = priority;
  return pthread_setschedparam(thread, SCHED_FIFO, &parameter) == 0;
#else
  (void)thread;
  (void)priority;
  return false;
#endif
}

bool pinToCpu(std::thread::native_handle_type thread, int cpu) {
#ifdef __linux__
  if (cpu < 0 || cpu >= CPU_SETSIZE) return false;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(thread, sizeof(set), &set) == 0;
#else
  (void)thread;
  (void)cpu;
  return false;
#endif
}

RealTimeRunner::RealTimeRunner(std::shared_ptr<const Model> model, const ControllerSettings& controller_settings,
                               std::shared_ptr<const ReferenceTrajectory> references,
                               const RealTimeRunnerSettings& settings)
    : model_(model ? std::move(model) : throw std::invalid_argument("RealTimeRunner: null model")),
      settings_((checkSettings(settings), settings)),
      controller_(model_, controller_settings, std::move(references)),
      feedback_capacity_(model_->nq() + settings.extra_feedback_capacity),
      states_(MeasuredState{Eigen::VectorXd::Zero(model_->nq() + model_->nv()), 0.0, 0}),
      feedback_(FeedbackSet{std::vector<ContactFeedback>(static_cast<size_t>(feedback_capacity_)), 0, 0}),
      solutions_(RealTimeSolution(model_->nv())),
      control_data_(*model_),
      last_finite_q_(Eigen::VectorXd::Zero(model_->nq())),
      state_error_(Eigen::VectorXd::Zero(model_->nq() + model_->nv())) {}

RealTimeRunner::~RealTimeRunner() { stop(); }

void RealTimeRunner::start() {
  if (running_.load(std::memory_order_relaxed)) return;
  running_.store(true, std::memory_order_relaxed);
  try {
    mpc_thread_ = std::thread([this] { mpcLoop(); });
  } catch (...) {
    running_.store(false, std::memory_order_relaxed);
    throw;
  }
  mpc_real_time_priority_.store(settings_.mpc_priority > 0 && setRealTimePriority(mpc_thread_.native_handle(), settings_.mpc_priority),
                                std::memory_order_relaxed);
  mpc_pinned_.store(settings_.mpc_cpu >= 0 && pinToCpu(mpc_thread_.native_handle(), settings_.mpc_cpu),
                    std::memory_order_relaxed);
}

void RealTimeRunner::stop() {
  // relaxed suffices: join() orders everything the thread did before everything after it.
  running_.store(false, std::memory_order_relaxed);
  if (mpc_thread_.joinable()) mpc_thread_.join();
}

void RealTimeRunner::mpcLoop() {
  std::int64_t state_used = 0, feedback_used = 0;
  const auto idle = std::chrono::duration<double>(settings_.idle_sleep);
  while (running_.load(std::memory_order_relaxed)) {
    const MeasuredState& state = states_.read();
    const FeedbackSet& feedback = feedback_.read();
    const bool fresh = state.sequence != state_used || feedback.sequence != feedback_used;
    if (state.sequence == 0 || !(fresh || settings_.resolve_without_new_data)) {
      std::this_thread::sleep_for(idle);
      continue;
    }
    state_used = state.sequence;
    feedback_used = feedback.sequence;
    const Command& command =
        controller_.update(state.time, state.x, Span<ContactFeedback>(feedback.entries.data(), feedback.count));

    RealTimeSolution& out = solutions_.back();
    out.torque = command.torque;
    out.feedback_gain = command.feedback_gain;
    out.state = command.state;
    out.time = state.time;
    out.status = command.status;
    out.sequence = ++solution_sequence_;
    out.solve_time = command.solve_time;
    out.active_contacts = command.active_contacts;
    solutions_.publish();

    mpc_updates_.add();
    update_status_[static_cast<size_t>(command.status)].add();
    if (command.active_contacts > 0) updates_with_contacts_.add();
    const std::int64_t solve_ns = toNanoseconds(command.solve_time);
    solve_time_sum_ns_.add(solve_ns);
    max_solve_time_ns_.note(solve_ns);
  }
}

void RealTimeRunner::gravityCompensation(Eigen::Ref<Eigen::VectorXd> torque) {
  clampToEffortLimits(*model_, gravityTorque(*model_, control_data_, last_finite_q_), torque);
}

ControlStatus RealTimeRunner::control(double t, const Eigen::Ref<const Eigen::VectorXd>& state,
                                      Eigen::Ref<Eigen::VectorXd> torque) noexcept {
  const std::int64_t entered = steadyNanoseconds();
  const int nq = model_->nq(), nv = model_->nv();
  control_ticks_.add();
  const std::int64_t period_ns = toNanoseconds(settings_.control_period);
  if (previous_tick_ns_ >= 0) {
    const std::int64_t interval = entered - previous_tick_ns_;
    max_tick_interval_ns_.note(interval);
    if (interval > period_ns + toNanoseconds(settings_.deadline_tolerance * settings_.control_period))
      deadline_misses_.add();
  }
  previous_tick_ns_ = entered;

  ControlStatus status = ControlStatus::Solution;
  if (state.size() != nq + nv || torque.size() != nv) {
    status = ControlStatus::InvalidSize;
  } else if (!state.allFinite() || !std::isfinite(t)) {
    status = ControlStatus::NonFiniteState;
  } else {
    last_finite_q_ = state.head(nq);
    MeasuredState& measured = states_.back();
    measured.x = state;
    measured.time = t;
    measured.sequence = ++state_sequence_;
    states_.publish();

    const RealTimeSolution& solution = solutions_.read();
    const double age = t - solution.time;
    if (solution.sequence == 0) {
      status = ControlStatus::NoSolution;
    } else if (!usable(solution.status)) {
      status = ControlStatus::ControllerFault;
    } else if (!(age >= 0.0 && age <= settings_.maximum_solution_age)) {
      status = ControlStatus::StaleSolution;
    } else {
      computePolicyTorque(*model_, solution.torque, solution.feedback_gain, solution.state, state, state_error_, torque);
      const std::int64_t age_ns = toNanoseconds(age);
      const auto bin = std::min<std::int64_t>(RealTimeStatistics::kAgeBins - 1, std::llround(age / settings_.control_period));
      age_histogram_[static_cast<size_t>(bin)].add();
      age_sum_ns_.add(age_ns);
      ages_counted_.add();
      max_age_ns_.note(age_ns);
    }
  }
  if (status != ControlStatus::Solution && status != ControlStatus::InvalidSize) gravityCompensation(torque);
  control_status_[static_cast<size_t>(status)].add();
  max_control_time_ns_.note(steadyNanoseconds() - entered);
  return status;
}

void RealTimeRunner::setFeedback(Span<ContactFeedback> feedback) {
  FeedbackSet& out = feedback_.back();
  out.count = std::min(feedback.size(), out.entries.size());
  std::copy(feedback.begin(), feedback.begin() + out.count, out.entries.begin());
  out.sequence = ++feedback_sequence_;
  feedback_.publish();
  feedback_sets_.add();
  if (feedback.size() > out.entries.size()) feedback_truncated_.add();
}

RealTimeStatistics RealTimeRunner::statistics() const {
  const auto get = [](const auto& counter) { return counter.value.load(std::memory_order_relaxed); };
  const double period_ns = settings_.control_period * 1e9;
  RealTimeStatistics s;
  s.control_ticks = get(control_ticks_);
  for (size_t i = 0; i < s.control_status.size(); ++i) s.control_status[i] = get(control_status_[i]);
  s.deadline_misses = get(deadline_misses_);
  s.max_tick_interval_us = 1e-3 * static_cast<double>(get(max_tick_interval_ns_));
  s.max_control_time_us = 1e-3 * static_cast<double>(get(max_control_time_ns_));
  for (size_t i = 0; i < s.age_histogram.size(); ++i) s.age_histogram[i] = get(age_histogram_[i]);
  const std::int64_t ages = get(ages_counted_);
  s.max_age_periods = static_cast<double>(get(max_age_ns_)) / period_ns;
  s.mean_age_periods = ages > 0 ? static_cast<double>(get(age_sum_ns_)) / static_cast<double>(ages) / period_ns : 0.0;
  s.mpc_updates = get(mpc_updates_);
  for (size_t i = 0; i < s.update_status.size(); ++i) s.update_status[i] = get(update_status_[i]);
  s.updates_with_contacts = get(updates_with_contacts_);
  s.mean_solve_time_us =
      s.mpc_updates > 0 ? 1e-3 * static_cast<double>(get(solve_time_sum_ns_)) / static_cast<double>(s.mpc_updates) : 0.0;
  s.max_solve_time_us = 1e-3 * static_cast<double>(get(max_solve_time_ns_));
  s.mpc_real_time_priority = mpc_real_time_priority_.load(std::memory_order_relaxed);
  s.mpc_pinned = mpc_pinned_.load(std::memory_order_relaxed);
  s.feedback_sets = get(feedback_sets_);
  s.feedback_truncated = get(feedback_truncated_);
  return s;
}

const char* toString(ControlStatus status) {
  switch (status) {
    case ControlStatus::Solution: return "solution";
    case ControlStatus::NoSolution: return "no solution yet";
    case ControlStatus::StaleSolution: return "stale solution";
    case ControlStatus::ControllerFault: return "controller fault";
    case ControlStatus::NonFiniteState: return "non-finite state";
    case ControlStatus::InvalidSize: return "invalid size";
  }
  return "unknown";
}

}  // namespace cfmpc
