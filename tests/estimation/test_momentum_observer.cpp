// The momentum observer (estimation/momentum_observer.hpp) on the LWR: on an arm simulated here, the
// residual's discrete first-order response to a constant τ_ext and its smallness in free motion, each
// within the bound of the discretisation; the settings' checks and the refusal of non-finite samples.
// The Cᵀ v it needs (dynamics/coriolis_transpose.hpp) is tested in
// tests/dynamics/test_coriolis_transpose.cpp.

#include <gtest/gtest.h>

#include <tuple>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/coriolis_transpose.hpp"
#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/estimation/momentum_observer.hpp"
#include "cfmpc/model/urdf.hpp"
#include "support/arms.hpp"

namespace cfmpc {
namespace {

const std::string kLwr = CFMPC_MODEL_DIR "/lwr4plus.urdf";

Eigen::VectorXd coriolisTransposeTimesVelocity(const Model& model, Data& data, const Eigen::VectorXd& q,
                                               const Eigen::VectorXd& v) {
  Eigen::VectorXd out(model.nv());
  cfmpc::coriolisTransposeTimesVelocity(model, data, q, v, out);
  return out;
}

// The plant of these tests: M q̈ + C q̇ + g = τ + τ_ext by classical Runge–Kutta at h = Δ/10 under a
// torque held over each sample period, as a drive holds it. What the observer compares is the
// momentum balance p_k − p_{k−1} = ∫ (τ + τ_ext + β) over one period; RK4 violates it by O(h⁵) per
// sub-step, far below the observer's own Δ³/12 β̈ per period (measured: the residual's error grows
// 17-fold from Δ = 1 ms to 4 ms, the trapezoid's Δ², not the plant's).
class Plant {
 public:
  Plant(const Model& model, const Eigen::VectorXd& q0) : model_(model), data_(model), q_(q0), v_(Eigen::VectorXd::Zero(model.nv())) {}

  void advance(const Eigen::VectorXd& torque, double period, int sub_steps = 10) {
    const double h = period / sub_steps;
    for (int i = 0; i < sub_steps; ++i) {
      const Eigen::VectorXd a1 = acceleration(q_, v_, torque);
      const Eigen::VectorXd v2 = v_ + 0.5 * h * a1;
      const Eigen::VectorXd a2 = acceleration(q_ + 0.5 * h * v_, v2, torque);
      const Eigen::VectorXd v3 = v_ + 0.5 * h * a2;
      const Eigen::VectorXd a3 = acceleration(q_ + 0.5 * h * v2, v3, torque);
      const Eigen::VectorXd v4 = v_ + h * a3;
      const Eigen::VectorXd a4 = acceleration(q_ + h * v3, v4, torque);
      q_ += h / 6.0 * (v_ + 2.0 * v2 + 2.0 * v3 + v4);
      v_ += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    }
  }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }

 private:
  Eigen::VectorXd acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& torque) {
    EXPECT_TRUE(forwardDynamics(model_, data_, q, v, torque));
    return data_.ddq;
  }
  const Model& model_;
  Data data_;
  Eigen::VectorXd q_, v_;
};

// The sampled controller: τ = g(q) + M(q) (k_p (q_ref − q) + k_d (v_ref − v)), computed at the sample
// and held; ω = 10 rad/s, critically damped, k_d Δ ≪ 1 at the periods used.
Eigen::VectorXd trackingTorque(const Model& model, Data& data, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               const Eigen::VectorXd& q_ref, const Eigen::VectorXd& v_ref) {
  const double kp = 100.0, kd = 20.0;
  const Eigen::VectorXd feedback = kp * (q_ref - q) + kd * (v_ref - v);
  const Eigen::VectorXd M_feedback = crba(model, data, q) * feedback;
  return gravityTorque(model, data, q) + M_feedback;
}

Eigen::VectorXd startPosture() {
  Eigen::VectorXd q(7);
  q << 0.3, 0.6, -0.2, -1.1, 0.4, 0.7, 0.1;
  return q;
}

// The bound of the header: the trapezoid leaves |r − r_ideal| ≤ Δ²/12 max|β̈|. max|β̈| from the
// sampled β's second differences, doubled for the peaks between samples the differences smooth over
// (β̈ varies by O(Δ β⃛) within a period); plus 1e-9 N m for rounding (K_O times p − p_0 − I, whose terms
// are a few N m s summed in 1e-16 steps: ≈ 1e-12).
class QuadratureBound {
 public:
  void add(const Eigen::VectorXd& beta) {
    if (count_ >= 2)
      largest_second_difference_ =
          std::max(largest_second_difference_, (beta - 2.0 * previous_ + before_).cwiseAbs().maxCoeff());
    before_ = previous_;
    previous_ = beta;
    ++count_;
  }
  // [N m]: Δ²/12 × 2 max|δ²β|/Δ².
  double value() const { return 2.0 * largest_second_difference_ / 12.0 + 1e-9; }

 private:
  long count_ = 0;
  double largest_second_difference_ = 0.0;
  Eigen::VectorXd previous_, before_;
};

// On each arm (tests/support/arms.hpp), at each gain and period: the bounds are the observer's, not an arm's.
class MomentumObserverResponse : public ::testing::TestWithParam<std::tuple<test::Arm, MomentumObserverSettings>> {};

// A constant τ_ext on four joints, the arm held by the tracking controller about a fixed posture:
// r_k = τ_ext (1 − (1 − K_O Δ)^k) within the quadrature bound, and within K_O Δ e^{K_O Δ − 1}/2 |τ_ext|
// more of the continuous τ_ext (1 − e^{−K_O t}) (0 ≤ e^{−xk} − (1−x)^k ≤ k e^{−x(k−1)} x²/2, largest
// at k = 1/x); after 10/K_O, within (1 − K_O Δ)^{10/(K_O Δ)} ≤ e^{−10} < 5e-5 of τ_ext, plus the bound.
TEST_P(MomentumObserverResponse, ConvergesFirstOrderToAConstantExternalTorque) {
  const Model& model = *std::get<0>(GetParam()).model();
  Data data(model);
  const MomentumObserverSettings settings = std::get<1>(GetParam());
  MomentumObserver observer(model, settings);
  Eigen::VectorXd tau_ext(7);
  tau_ext << 2.0, 5.0, 0.0, -3.0, 0.0, 1.5, 0.0;
  const Eigen::VectorXd q_ref = std::get<0>(GetParam()).carried(startPosture()), zero = Eigen::VectorXd::Zero(7);
  Plant arm(model, q_ref);
  observer.reset(arm.q(), arm.v());
  QuadratureBound bound;
  bound.add(coriolisTransposeTimesVelocity(model, data, arm.q(), arm.v()) - gravityTorque(model, data, arm.q()));

  const double x = settings.gain * settings.sample_period;
  const long settle = static_cast<long>(std::ceil(10.0 / x));
  double worst_discrete = 0.0, worst_continuous = 0.0, continuous_gap = 0.0;
  Eigen::VectorXd settled;
  for (long k = 1; k <= settle; ++k) {
    const Eigen::VectorXd tau = trackingTorque(model, data, arm.q(), arm.v(), q_ref, zero);
    arm.advance(tau + tau_ext, settings.sample_period);
    const Eigen::VectorXd& r = observer.update(arm.q(), arm.v(), tau);
    ASSERT_TRUE(observer.ok());
    bound.add(coriolisTransposeTimesVelocity(model, data, arm.q(), arm.v()) - gravityTorque(model, data, arm.q()));
    const double t = static_cast<double>(k) * settings.sample_period;
    const Eigen::VectorXd discrete = tau_ext * (1.0 - std::pow(1.0 - x, static_cast<double>(k)));
    const Eigen::VectorXd continuous = tau_ext * (1.0 - std::exp(-settings.gain * t));
    worst_discrete = std::max(worst_discrete, (r - discrete).cwiseAbs().maxCoeff());
    worst_continuous = std::max(worst_continuous, (r - continuous).cwiseAbs().maxCoeff());
    continuous_gap = std::max(continuous_gap, (discrete - continuous).cwiseAbs().maxCoeff());
    settled = r;
  }
  const double tau_scale = tau_ext.cwiseAbs().maxCoeff();
  std::cout << "K_O " << settings.gain << " 1/s, period " << settings.sample_period << " s: |r - discrete| <= "
            << worst_discrete << ", |r - continuous| <= " << worst_continuous << " (gap " << continuous_gap
            << "), after 10/K_O |r - tau_ext| = " << (settled - tau_ext).cwiseAbs().maxCoeff()
            << " N m; quadrature bound " << bound.value() << " N m\n";
  EXPECT_LT(worst_discrete, bound.value());
  EXPECT_LT(worst_continuous, 0.5 * x * std::exp(x - 1.0) * tau_scale + bound.value());
  EXPECT_LT((settled - tau_ext).cwiseAbs().maxCoeff(), 5e-5 * tau_scale + bound.value());
}

INSTANTIATE_TEST_SUITE_P(GainsAndPeriods, MomentumObserverResponse,
                         ::testing::Combine(::testing::ValuesIn(test::arms()),
                                            ::testing::Values(MomentumObserverSettings{20.0, 1e-3}, MomentumObserverSettings{100.0, 1e-3},
                                                              MomentumObserverSettings{500.0, 1e-3}, MomentumObserverSettings{100.0, 4e-3})),
                         [](const ::testing::TestParamInfo<std::tuple<test::Arm, MomentumObserverSettings>>& info) {
                           const test::Arm& arm = std::get<0>(info.param);
                           const MomentumObserverSettings& settings = std::get<1>(info.param);
                           return arm.name + "_K" + std::to_string(static_cast<int>(settings.gain)) + "_dt" +
                                  std::to_string(static_cast<int>(std::lround(settings.sample_period * 1e3))) + "ms";
                         });

// No τ_ext, every joint tracking 0.3 rad sinusoids at 0.5 Hz (≈ 0.94 rad/s peak) for 4 s: the residual
// stays within the quadrature bound Δ²/12 max|β̈| of the header, whatever K_O.
TEST_P(MomentumObserverResponse, StaysNearZeroInFreeMotion) {
  const Model& model = *std::get<0>(GetParam()).model();
  Data data(model);
  const MomentumObserverSettings settings = std::get<1>(GetParam());
  MomentumObserver observer(model, settings);
  const Eigen::VectorXd q0 = std::get<0>(GetParam()).carried(startPosture());
  Eigen::VectorXd phase(7);
  phase << 0.0, 0.9, 1.8, 2.7, 3.6, 4.5, 5.4;
  const double amplitude = 0.3, omega = 2.0 * M_PI * 0.5;
  Plant arm(model, q0);
  observer.reset(arm.q(), arm.v());
  QuadratureBound bound;
  bound.add(coriolisTransposeTimesVelocity(model, data, arm.q(), arm.v()) - gravityTorque(model, data, arm.q()));
  double largest_residual = 0.0, fastest = 0.0;
  const long samples = std::lround(4.0 / settings.sample_period);
  for (long k = 1; k <= samples; ++k) {
    const double t = static_cast<double>(k - 1) * settings.sample_period;
    const Eigen::VectorXd q_ref = q0 + amplitude * (omega * t + phase.array()).sin().matrix();
    const Eigen::VectorXd v_ref = amplitude * omega * (omega * t + phase.array()).cos().matrix();
    const Eigen::VectorXd tau = trackingTorque(model, data, arm.q(), arm.v(), q_ref, v_ref);
    arm.advance(tau, settings.sample_period);
    const Eigen::VectorXd& r = observer.update(arm.q(), arm.v(), tau);
    ASSERT_TRUE(observer.ok());
    bound.add(coriolisTransposeTimesVelocity(model, data, arm.q(), arm.v()) - gravityTorque(model, data, arm.q()));
    largest_residual = std::max(largest_residual, r.cwiseAbs().maxCoeff());
    fastest = std::max(fastest, arm.v().cwiseAbs().maxCoeff());
  }
  std::cout << "K_O " << settings.gain << " 1/s, period " << settings.sample_period << " s, free motion up to " << fastest
            << " rad/s: max |r| = " << largest_residual << " N m, quadrature bound " << bound.value() << " N m\n";
  EXPECT_GT(fastest, 0.8);  // the arm did move at about 1 rad/s
  EXPECT_LT(largest_residual, bound.value());
}

TEST(MomentumObserver, RejectsBadSettingsByName) {
  const Model model = loadUrdf(kLwr);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  struct Case {
    double gain, sample_period;
    std::string name;
  };
  const Case cases[] = {{0.0, 1e-3, "gain"},          {-5.0, 1e-3, "gain"},          {nan, 1e-3, "gain"},
                        {inf, 1e-3, "gain"},          {100.0, 0.0, "sample_period"}, {100.0, -1e-3, "sample_period"},
                        {100.0, nan, "sample_period"}, {100.0, inf, "sample_period"}, {1000.0, 1e-3, "gain * sample_period"},
                        {300.0, 1e-2, "gain * sample_period"}};
  for (const Case& c : cases) {
    MomentumObserverSettings settings;
    settings.gain = c.gain;
    settings.sample_period = c.sample_period;
    try {
      MomentumObserver observer(model, settings);
      ADD_FAILURE() << "accepted gain " << c.gain << ", sample_period " << c.sample_period;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
    }
  }
  MomentumObserverSettings fine;
  fine.gain = 999.0;
  EXPECT_NO_THROW(MomentumObserver(model, fine));
}

TEST(MomentumObserver, ResetRejectsWrongSizesAndNonFiniteStates) {
  const Model model = loadUrdf(kLwr);
  MomentumObserver observer(model);
  const Eigen::VectorXd q = startPosture(), v = Eigen::VectorXd::Zero(7);
  EXPECT_THROW(observer.reset(q.head(6), v), std::invalid_argument);
  EXPECT_THROW(observer.reset(q, Eigen::VectorXd::Zero(8)), std::invalid_argument);
  Eigen::VectorXd bad = q;
  bad(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(observer.reset(bad, v), std::invalid_argument);
  EXPECT_THROW(observer.reset(q, Eigen::VectorXd::Constant(7, std::numeric_limits<double>::infinity())), std::invalid_argument);
  EXPECT_NO_THROW(observer.reset(q, v));
  EXPECT_TRUE(observer.ok());
  EXPECT_EQ(observer.residual().norm(), 0.0);
}

// A NaN or Inf in q, v or tau: ok() false and the residual exactly as it was; the next good sample is
// accepted again.
TEST(MomentumObserver, RefusesANonFiniteSampleAndKeepsItsState) {
  const Model model = loadUrdf(kLwr);
  Data data(model);
  MomentumObserver observer(model);
  Eigen::VectorXd tau_ext = Eigen::VectorXd::Zero(7);
  tau_ext(1) = 4.0;
  const Eigen::VectorXd q_ref = startPosture(), zero = Eigen::VectorXd::Zero(7);
  Plant arm(model, q_ref);
  observer.reset(arm.q(), arm.v());
  Eigen::VectorXd tau;
  for (int k = 0; k < 20; ++k) {
    tau = trackingTorque(model, data, arm.q(), arm.v(), q_ref, zero);
    arm.advance(tau + tau_ext, observer.settings().sample_period);
    observer.update(arm.q(), arm.v(), tau);
  }
  ASSERT_TRUE(observer.ok());
  const Eigen::VectorXd before = observer.residual();
  ASSERT_GT(before(1), 1.0);
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    for (int which = 0; which < 3; ++which) {
      Eigen::VectorXd q = arm.q(), v = arm.v(), t = tau;
      (which == 0 ? q : which == 1 ? v : t)(which + 2) = bad;
      const Eigen::VectorXd& r = observer.update(q, v, t);
      EXPECT_FALSE(observer.ok()) << "input " << which << " = " << bad;
      EXPECT_EQ(r, before);
      EXPECT_EQ(observer.residual(), before);
    }
  // The next good sample carries on from the last accepted one: r moves on towards τ_ext.
  tau = trackingTorque(model, data, arm.q(), arm.v(), q_ref, zero);
  arm.advance(tau + tau_ext, observer.settings().sample_period);
  observer.update(arm.q(), arm.v(), tau);
  EXPECT_TRUE(observer.ok());
  EXPECT_TRUE(observer.residual().allFinite());
  EXPECT_GT(observer.residual()(1), before(1));
  EXPECT_LT(observer.residual()(1), tau_ext(1));
}

}  // namespace
}  // namespace cfmpc
