// FeedbackMode::Proprioceptive end to end on the built-in plant: the channel refuses bad settings,
// the plant's link-side joint torque carries the drives' torque but never the contact's, and in
// closed loop the momentum observer and the contact particle filter, fed only by the (noisy) joint
// sensors, stay silent without contact and find a steady push on link 7 with its force; with the
// same seed the whole loop repeats itself bit for bit.
// LWR-only: the push's tolerances are measured on the LWR (seeds 1–9) and sized from its wrist's lever.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/estimation/gravity_parameter_estimator.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/sim/contact_feedback_channel.hpp"
#include "cfmpc/sim/model_errors.hpp"
#include "cfmpc/sim/rigid_body_plant.hpp"
#include "cfmpc/sim/simulator.hpp"

namespace cfmpc {
namespace {

const std::string kLwr = CFMPC_MODEL_DIR "/lwr4plus.urdf";
const Eigen::VectorXd kPose = (Eigen::VectorXd(7) << 0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0).finished();

ContactFeedbackChannelSettings proprioceptive() {
  ContactFeedbackChannelSettings s;
  s.mode = FeedbackMode::Proprioceptive;
  return s;
}

// ---- configuration ----

TEST(ProprioceptiveFeedback, NeedsTheModel) {
  EXPECT_THROW(ContactFeedbackChannel(7, proprioceptive()), std::invalid_argument);
  EXPECT_NO_THROW(ContactFeedbackChannel(loadUrdf(kLwr), proprioceptive()));
}

TEST(ProprioceptiveFeedback, BadSettingsThrowNamingTheSetting) {
  const Model model = loadUrdf(kLwr);
  struct Case {
    const char* name;
    void (*spoil)(ProprioceptiveFeedbackSettings&);
  };
  const Case cases[] = {
      {"proprioceptive.rate", [](ProprioceptiveFeedbackSettings& p) { p.rate = 0.0; }},
      {"proprioceptive.rate", [](ProprioceptiveFeedbackSettings& p) { p.rate = -5.0; }},
      {"proprioceptive.latency", [](ProprioceptiveFeedbackSettings& p) { p.latency = -1e-4; }},
      {"proprioceptive.position_noise", [](ProprioceptiveFeedbackSettings& p) { p.position_noise = -1e-6; }},
      {"proprioceptive.velocity_noise", [](ProprioceptiveFeedbackSettings& p) { p.velocity_noise = -1e-3; }},
      {"proprioceptive.torque_noise", [](ProprioceptiveFeedbackSettings& p) { p.torque_noise = -0.05; }},
      {"proprioceptive.residual_floor", [](ProprioceptiveFeedbackSettings& p) { p.residual_floor = -0.1; }},
      {"proprioceptive.residual_floor", [](ProprioceptiveFeedbackSettings& p) {
         p.position_noise = p.velocity_noise = p.torque_noise = p.residual_floor = 0.0;
       }},
      {"proprioceptive.tare_time", [](ProprioceptiveFeedbackSettings& p) { p.tare_time = -0.1; }},
      {"proprioceptive.tare_time", [](ProprioceptiveFeedbackSettings& p) { p.tare_time = 0.04; }},  // < 5/K_O + 1 ms
      {"proprioceptive.tare_time", [](ProprioceptiveFeedbackSettings& p) { p.tare_time = std::nan(""); }},
  };
  for (const Case& c : cases) {
    ContactFeedbackChannelSettings s = proprioceptive();
    c.spoil(s.proprioceptive);
    try {
      ContactFeedbackChannel channel(model, s);
      ADD_FAILURE() << c.name << ": a bad value was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
    }
  }
  // Only all of the noises and the floor at 0 is refused: one of them suffices.
  ContactFeedbackChannelSettings s = proprioceptive();
  s.proprioceptive.position_noise = s.proprioceptive.velocity_noise = s.proprioceptive.residual_floor = 0.0;
  EXPECT_NO_THROW(ContactFeedbackChannel(model, s));
}

// ---- PlantReport::joint_torque on the built-in plant ----

// A constant world-frame force at a point fixed on a link.
class ConstantForce final : public ExternalForces {
 public:
  explicit ConstantForce(const PointForce& f) : force_(f) {}
  PointForces evaluate(double, const Data&) noexcept override { return PointForces(&force_, 1); }

 private:
  PointForce force_;
};

TEST(ProprioceptiveFeedback, JointTorqueIsTheAppliedTorqueLessDampingAndNoContact) {
  const Model model = loadUrdf(kLwr);
  PlantSettings settings;
  settings.model_errors.joint_damping = (Eigen::VectorXd(7) << 8.0, 8.0, 5.0, 5.0, 3.0, 2.0, 1.0).finished();
  const Eigen::VectorXd& damping = settings.model_errors.joint_damping;
  const Eigen::VectorXd v0 = (Eigen::VectorXd(7) << 0.4, -0.3, 0.5, 0.6, -0.8, 0.7, 1.0).finished();
  Data data(model);
  // Within the effort limits and away from the position limits: neither clamping nor a stop.
  const Eigen::VectorXd command =
      gravityTorque(model, data, kPose) + (Eigen::VectorXd(7) << 5.0, -8.0, 3.0, 4.0, -2.0, 1.5, 0.5).finished();

  RigidBodyPlant free(model, settings);
  free.reset(kPose, v0);
  const PlantReport& report = free.step(command);
  ASSERT_EQ(report.status, PlantStatus::Ok);
  ASSERT_FALSE(report.any_torque_clamped);
  ASSERT_FALSE(report.any_beyond_limit);
  const Eigen::VectorXd v1 = free.v();
  // joint_torque is the mean over the 10 sub-steps of u − D v_s, v_s the sub-step's velocity, which
  // over 1 ms moves (monotonically, q̈ has no time to turn) from v0 towards v1: the mean of v_s
  // lies within the endpoints, so |τ_J − (u − D (v0 + v1)/2)| ≤ D |v1 − v0| / 2 per joint. The 1e-12
  // is rounding on torques of tens of N m.
  const Eigen::VectorXd expected = command - damping.cwiseProduct(0.5 * (v0 + v1));
  const Eigen::ArrayXd bound = 0.5 * damping.cwiseProduct(v1 - v0).cwiseAbs().array() + 1e-12;
  const Eigen::ArrayXd error = (report.joint_torque - expected).cwiseAbs().array();
  for (int i = 0; i < 7; ++i) EXPECT_LE(error(i), bound(i)) << "joint " << i + 1;
  // The damping is really in it: on every joint τ_J is off u by more than twice the averaging's bound.
  for (int i = 0; i < 7; ++i)
    EXPECT_GT(std::abs(report.joint_torque(i) - command(i)), 2.0 * bound(i)) << "joint " << i + 1;
  std::printf("joint torque, no contact: max |error| %.3g N m within the averaging bound %.3g N m\n", error.maxCoeff(),
              bound.maxCoeff());

  // The same state and command with 20 N pushing link 4 sideways: the contact changes the motion
  // but is not in τ_J. To see the averaging exactly, the period is replayed sub-step by sub-step on
  // plants of one sub-step each (control period h, the same semi-implicit Euler step): there τ_J
  // must be u − D v at the sub-step's start, contact or not, and the 10-sub-step plant's τ_J the
  // mean of those. 1e-12 N m is rounding on torques of tens of N m.
  forwardKinematics(model, data, kPose);
  PointForce push;
  push.link = 4;
  push.point = Eigen::Vector3d(0.0, 0.065, 0.1);
  push.force = -20.0 * data.link_placement[4].rotation.col(1);
  ConstantForce contact(push);
  RigidBodyPlant pushed(model, settings);
  pushed.reset(kPose, v0);
  const PlantReport& pushed_report = pushed.step(command, &contact);
  ASSERT_EQ(pushed_report.status, PlantStatus::Ok);
  PlantSettings fine_settings = settings;
  fine_settings.control_period = settings.control_period / settings.sub_steps;
  fine_settings.sub_steps = 1;
  for (const bool with_contact : {false, true}) {
    RigidBodyPlant fine(model, fine_settings);
    fine.reset(kPose, v0);
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(7);
    double worst_sub_step = 0.0;
    for (int s = 0; s < settings.sub_steps; ++s) {
      const Eigen::VectorXd v_start = fine.v();
      const PlantReport& r = fine.step(command, with_contact ? &contact : nullptr);
      ASSERT_EQ(r.status, PlantStatus::Ok);
      worst_sub_step = std::max(worst_sub_step,
                                (r.joint_torque - (command - damping.cwiseProduct(v_start))).cwiseAbs().maxCoeff());
      mean += r.joint_torque / static_cast<double>(settings.sub_steps);
    }
    const RigidBodyPlant& coarse = with_contact ? pushed : free;
    const PlantReport& coarse_report = with_contact ? pushed_report : report;
    EXPECT_LT((fine.v() - coarse.v()).cwiseAbs().maxCoeff(), 1e-12) << "the replay is the same motion";
    EXPECT_LT(worst_sub_step, 1e-12) << (with_contact ? "with" : "without") << " the contact";
    EXPECT_LT((coarse_report.joint_torque - mean).cwiseAbs().maxCoeff(), 1e-12) << (with_contact ? "with" : "without")
                                                                                 << " the contact";
  }
  // The contact moved the arm (so the damping saw other velocities), and its own joint torque Jᵀλ,
  // which τ_J must not contain, is far above what the damping made of that.
  Eigen::MatrixXd J(3, 7);
  pointJacobian(data, 4, push.point, J);
  const Eigen::VectorXd contact_torque = J.transpose() * push.force;
  const double change = (pushed_report.joint_torque - report.joint_torque).cwiseAbs().maxCoeff();
  EXPECT_GT((pushed.v() - free.v()).norm(), 1e-3);
  EXPECT_GT(contact_torque.norm(), 50.0 * change);
  std::printf("joint torque with a contact: max |change| %.3g N m (the damping on the changed motion) vs |J^T f| = %.3g N m\n",
              change, contact_torque.norm());
}

// ---- closed loop ----

// The expected σ of the observer's residual per joint from the sensors' noise alone (the channel's
// formula, contact_feedback_channel.hpp, without the residual floor), at q.
Eigen::VectorXd noiseSigma(const Model& model, const Eigen::VectorXd& q, const ContactFeedbackChannelSettings& s,
                           double period) {
  Data data(model);
  const Eigen::MatrixXd M = crba(model, data, q);
  const ProprioceptiveFeedbackSettings& p = s.proprioceptive;
  const double gain = p.observer.gain, step = gain * period;
  Eigen::VectorXd sigma(model.nv());
  for (int i = 0; i < model.nv(); ++i) {
    const double velocity = gain * p.velocity_noise * M.row(i).norm();
    sigma(i) = std::sqrt(velocity * velocity * 2.0 / (2.0 - step) + p.torque_noise * p.torque_noise * step / (2.0 - step));
  }
  return sigma;
}

TEST(ProprioceptiveFeedback, WithoutContactTheResidualIsNoiseAndNothingIsReported) {
  const Model model = loadUrdf(kLwr);
  SimulatorSettings settings;
  settings.plant.feedback = proprioceptive();
  settings.plant.feedback.seed = 7;
  Simulator sim(model, Environment{}, {}, settings);
  sim.reset(kPose, Eigen::VectorXd::Zero(7));
  const Eigen::VectorXd sigma = noiseSigma(model, kPose, settings.plant.feedback, sim.controlPeriod());
  Data data(model);
  Eigen::ArrayXd worst = Eigen::ArrayXd::Zero(7), sum_squares = Eigen::ArrayXd::Zero(7);
  int with_feedback = 0, samples = 0;
  for (int i = 0; i < 2000; ++i) {
    const PlantStep& s = sim.step(gravityTorque(model, data, sim.last().q));
    ASSERT_EQ(s.status, PlantStatus::Ok);
    ASSERT_TRUE(s.contacts.empty());
    if (!s.feedback.empty()) ++with_feedback;
    const Eigen::ArrayXd r = sim.feedbackChannel().observer()->residual().array();
    if (i >= 100) {  // after 10 time constants of the observer's start
      worst = worst.max(r.abs() / sigma.array());
      sum_squares += r.square();
      ++samples;
    }
  }
  EXPECT_LT((sim.last().q - kPose).norm(), 1e-6);  // held put: gravity compensation on the true model
  const Eigen::ArrayXd rms = (sum_squares / samples).sqrt();
  std::printf("no contact: residual rms/σ per joint %s, worst |r|/σ %.2f, periods with feedback %d of 2000\n",
              [&] {
                std::string out;
                for (int i = 0; i < 7; ++i) out += std::to_string(rms(i) / sigma(i)).substr(0, 4) + " ";
                return out;
              }().c_str(),
              worst.maxCoeff(), with_feedback);
  // 1900 correlated samples on 7 joints: a Gaussian beyond 5σ has probability 6e-7 per sample.
  // (Measured over seeds 1–9: worst 3.6–4.1σ, rms/σ 0.90–1.12.)
  EXPECT_LT(worst.maxCoeff(), 5.0);
  // The documented σ is the right size (the rms of ~1900/(1/(K_O Δ)) ≈ 190 independent samples per
  // joint is within ±15 % of σ at 2σ; ±30 % leaves room for the β and q-noise terms the σ omits).
  for (int i = 0; i < 7; ++i) {
    EXPECT_GT(rms(i), 0.7 * sigma(i)) << "joint " << i + 1;
    EXPECT_LT(rms(i), 1.3 * sigma(i)) << "joint " << i + 1;
  }
  // No feedback ever: the free cost stays far below the detection threshold (30 χ²) with the σ's floor.
  EXPECT_EQ(with_feedback, 0);
  EXPECT_EQ(sim.feedbackChannel().localizer()->contacts().size(), 0u);
}

// The tare. The arm is held at kPose, and its masses are 5 % above the model's (the LWR's error
// in scripts/mujoco-figures.sh). Its joint torque sensors read the true g(q), so the observer's
// residual settles at g(q) − g_true(q) = −0.05 g(q), 1.1 N m on joint 2, for the whole run.
// - Without a tare that residual is reported as a contact.
// - With a tare of 0.3 s nothing is reported.
// - A 10 N push on link 7 from 1 s on is then found at its point and force, as without a model error.
// The sensors are noise-free here (the floor alone is the σ), so that what is left is the tare's
// own work.
TEST(ProprioceptiveFeedback, TheTareTakesOutTheModelsErrorAtRest) {
  const Model model = loadUrdf(kLwr);
  ModelErrors errors;
  errors.mass_scale = 1.05;
  const Model heavier = withMassErrors(model, errors);
  Data data(model), true_data(heavier);
  forwardKinematics(model, data, kPose);
  const Eigen::VectorXd at_rest = gravityTorque(heavier, true_data, kPose);
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  // The push: 10 N along link 7's inward normal at a point of its side, from the filter's surface.
  ContactParticleFilter surfaces(model);
  const SurfacePoint& side = surfaces.surface(7).samples()[137];
  const Eigen::Vector3d point = pointPosition(data, 7, side.point);
  const Eigen::Vector3d force = -10.0 * (data.link_placement[7].rotation * side.outward_normal);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, 7);
  pointJacobian(data, 7, side.point, J);
  const Eigen::VectorXd pushed = at_rest - J.transpose() * force;  // the drives hold the push too

  auto run = [&](double tare_time, int& periods_with_feedback_before_push, ContactFeedback& last) {
    ContactFeedbackChannelSettings s = proprioceptive();
    s.proprioceptive.position_noise = s.proprioceptive.velocity_noise = s.proprioceptive.torque_noise = 0.0;
    s.proprioceptive.tare_time = tare_time;
    ContactFeedbackChannel channel(model, s);
    periods_with_feedback_before_push = 0;
    last = ContactFeedback{};
    for (int i = 0; i <= 2000; ++i) {
      const bool push = i >= 1000;
      channel.update(1e-3 * i, Span<TrueContact>(), JointSensing{kPose, v, push ? pushed : at_rest});
      if (!push && !channel.feedback().empty()) ++periods_with_feedback_before_push;
      if (push && channel.feedback().size() == 1) last = channel.feedback()[0];
    }
    return channel.tare();
  };
  int before = 0;
  ContactFeedback found;
  run(0.0, before, found);
  EXPECT_GT(before, 900) << "without a tare the model's error is a contact";

  const Eigen::VectorXd tare = run(0.3, before, found);
  // The residual's discrete step response is (1 − (1 − K_O Δ)^k) of its final value at reading k
  // (estimation/momentum_observer.hpp); the tare averages readings 50..300 (5/K_O to 0.3 s).
  const double a = 1.0 - 100.0 * 1e-3;
  double response = 0.0;
  for (int k = 50; k <= 300; ++k) response += (1.0 - std::pow(a, k)) / 251.0;
  EXPECT_LE((tare + 0.05 * response * gravityTorque(model, data, kPose)).norm(), 1e-9) << "the tare is the residual at rest";
  EXPECT_EQ(before, 0);
  EXPECT_EQ(found.link, 7);
  EXPECT_LE((found.point - point).norm(), 1e-3);
  EXPECT_LE((found.force - force).norm(), 0.1);
}

// A load-data determination's samples in the gravity settings: the observer's model is the identified
// one (a 1 kg payload 5 cm out, on link 7, exact samples at four poses), so that after a tare at one
// pose, at another the payload's weight is no contact: nothing is reported and the tared residual
// stays at the noise floor. Without the calibration (no gravity links) the same move reports the
// weight as a contact.
TEST(ProprioceptiveFeedback, ACalibratedPayloadIsTheObserversModel) {
  const Model model = loadUrdf(kLwr);
  ModelErrors errors;
  errors.payload_mass = 1.0;
  errors.payload_center = Eigen::Vector3d(0.0, 0.0, 0.05);
  errors.payload_frame = "lwr_flange";
  const Model truth = withMassErrors(model, errors);
  Data data(model), true_data(truth);
  const Eigen::VectorXd other = (Eigen::VectorXd(7) << 0.3, 0.2, -0.4, -1.6, 0.9, -0.5, 1.0).finished();
  std::vector<GravitySample> samples;
  for (const Eigen::VectorXd& q : {kPose, other, Eigen::VectorXd(kPose + Eigen::VectorXd::Constant(7, 0.4)),
                                   Eigen::VectorXd(kPose - Eigen::VectorXd::Constant(7, 0.5))})
    samples.push_back({q, gravityTorque(truth, true_data, q) - gravityTorque(model, data, q)});
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  const auto reported = [&](bool calibrated, double& residual) {
    ContactFeedbackChannelSettings s = proprioceptive();
    s.proprioceptive.position_noise = s.proprioceptive.velocity_noise = s.proprioceptive.torque_noise = 0.0;
    if (calibrated) {
      s.proprioceptive.gravity.links = {7};
      s.proprioceptive.gravity.payload_link = 7;
      s.proprioceptive.gravity.calibration = samples;
    }
    ContactFeedbackChannel channel(model, s);
    if (calibrated) EXPECT_NEAR(channel.observer()->model().link(7).inertia.mass, model.link(7).inertia.mass + 1.0, 1e-3);
    int periods = 0;
    for (int i = 0; i <= 3000; ++i) {
      const Eigen::VectorXd& q = i < 1500 ? kPose : other;  // tared at kPose, then at rest at the other pose
      channel.update(1e-3 * i, Span<TrueContact>(), JointSensing{q, v, gravityTorque(truth, true_data, q)});
      if (i > 2000 && !channel.feedback().empty()) ++periods;
    }
    residual = (channel.observer()->residual() - channel.tare()).cwiseAbs().maxCoeff();
    return periods;
  };
  double residual = 0.0;
  EXPECT_EQ(reported(true, residual), 0);
  EXPECT_LT(residual, 0.01);
  std::printf("calibrated: tared residual at the other pose %.2e N m\n", residual);
  EXPECT_GT(reported(false, residual), 900) << "the payload's weight at another pose is a contact without the calibration";
  EXPECT_GT(residual, 1.0);
}

// A hand (r = 2 cm, 1e3 N/m) presses link 7's cylinder (r = 4 cm, 3 cm long, centred 6.3 cm up the
// link) from the side at its mid-height, 1.5 cm deep where the link was; the arm is held by gravity
// compensation and a stiff joint PD (ω = 60 rad/s) about kPose. A force normal to link 7's side
// passes through joint 7's axis but not through the wrist's centre (6.3 cm off it along the axis),
// and its line meets link 6's sphere (r = 7 cm) far outside any friction cone: joints 1–6 determine
// it on link 7, unlike a push on the roll links 3 and 5 (contact_particle_filter.hpp).
struct PushRun {
  std::vector<double> feedback;  // every period's delivered feedback, flattened
  std::vector<double> residual;  // every period's τ̂_ext
  std::vector<double> states;
};

Simulator pushingSimulator(const Model& model, std::uint64_t seed, double& hold_start) {
  Data data(model);
  forwardKinematics(model, data, kPose);
  const CollisionShape& cylinder = model.link(7).collision_shapes.front();
  const Transform frame = data.link_placement[7] * cylinder.placement;
  const Eigen::Vector3d side = frame.rotation.col(0), center = frame.translation;
  const double radius = 0.02, touching = cylinder.radius + radius;
  ContactMaterial material;
  material.stiffness = 1e3;
  material.damping = 10.0;
  // The hand comes in after the channel's tare, in which the arm must be free.
  const double arrival = ProprioceptiveFeedbackSettings{}.tare_time + 0.1;
  hold_start = arrival + 0.15;
  const HumanHand hand(model, 7, radius, material,
                       {{0.0, center + (touching + 0.02) * side},
                        {arrival, center + (touching + 0.02) * side},
                        {hold_start, center + (touching - 0.015) * side}});
  SimulatorSettings settings;
  settings.plant.feedback = proprioceptive();
  settings.plant.feedback.seed = seed;
  return Simulator(model, Environment{}, {hand}, settings);
}

PushRun runPush(const Model& model, std::uint64_t seed, int steps) {
  double hold_start;
  Simulator sim = pushingSimulator(model, seed, hold_start);
  sim.reset(kPose, Eigen::VectorXd::Zero(7));
  Data data(model);
  const Eigen::MatrixXd M = crba(model, data, kPose);
  PushRun run;
  for (int i = 0; i < steps; ++i) {
    const Eigen::VectorXd command = gravityTorque(model, data, sim.last().q) + 3600.0 * M * (kPose - sim.last().q) -
                                    120.0 * M * sim.last().v;
    const PlantStep& s = sim.step(command);
    for (const ContactFeedback& f : s.feedback) {
      run.feedback.push_back(f.link);
      run.feedback.insert(run.feedback.end(), f.point.data(), f.point.data() + 3);
      run.feedback.insert(run.feedback.end(), f.force.data(), f.force.data() + 3);
    }
    const Eigen::VectorXd& r = sim.feedbackChannel().observer()->residual();
    run.residual.insert(run.residual.end(), r.data(), r.data() + r.size());
    run.states.insert(run.states.end(), s.q.data(), s.q.data() + s.q.size());
  }
  return run;
}

TEST(ProprioceptiveFeedback, FindsASteadyPushOnLinkSevenAndItsForce) {
  const Model model = loadUrdf(kLwr);
  double hold_start;
  Simulator sim = pushingSimulator(model, 3, hold_start);
  sim.reset(kPose, Eigen::VectorXd::Zero(7));
  Data data(model);
  const Eigen::MatrixXd M = crba(model, data, kPose);
  double worst_force_error = 0.0, sum_force_error = 0.0, worst_point_error = 0.0, force_sum = 0.0;
  int checked = 0, wrong_link = 0, missing = 0;
  const int steps = static_cast<int>(std::lround(1e3 * (hold_start + 0.65)));  // checked from 0.3 s into the hold
  for (int i = 0; i < steps; ++i) {
    const Eigen::VectorXd command = gravityTorque(model, data, sim.last().q) + 3600.0 * M * (kPose - sim.last().q) -
                                    120.0 * M * sim.last().v;
    const PlantStep& s = sim.step(command);
    ASSERT_EQ(s.status, PlantStatus::Ok);
    if (s.time < hold_start + 0.3) continue;
    const TrueContact* truth = s.contactOf(7);
    ASSERT_NE(truth, nullptr) << "t = " << s.time;
    ASSERT_EQ(s.contacts.size(), 1u);
    force_sum += truth->force.norm();
    ++checked;
    if (s.feedback.size() != 1) {
      ++missing;
      continue;
    }
    const ContactFeedback& f = s.feedback[0];
    if (f.link != 7) {
      ++wrong_link;
      continue;
    }
    const double force_error = (f.force - truth->force).norm();
    worst_force_error = std::max(worst_force_error, force_error);
    sum_force_error += force_error;
    // The point is determined only up to the line of action: report its distance from that line.
    const Eigen::Vector3d u = truth->force.normalized(), d = f.point - truth->point;
    worst_point_error = std::max(worst_point_error, (d - d.dot(u) * u).norm());
  }
  const double mean_force = force_sum / checked;
  std::printf("push on link 7: true force %.2f N; %d periods checked, %d without one contact, %d on another link; "
              "force error mean %.3f N, worst %.3f N; point off the line of action, worst %.4f m\n",
              mean_force, checked, missing, wrong_link, sum_force_error / std::max(1, checked - missing - wrong_link),
              worst_force_error, worst_point_error);
  ASSERT_GE(checked, 340);  // 0.35 s of the hold, less a period of rounding at the start
  EXPECT_GT(mean_force, 10.0);
  EXPECT_LT(mean_force, 20.0);
  EXPECT_EQ(missing, 0);
  EXPECT_EQ(wrong_link, 0);
  // The force's tolerance, measured (worst 1.36 N, mean 0.41 N of 12.3 N at seed 3; before the tare,
  // over seeds 1–9, worst 1.07–1.31 N, mean 0.38–0.41 N) and sized from
  // the noise: the residual's σ on the wrist joints, which alone set the force's magnitude along
  // link 7's short lever (≈ 0.1 m from joint 6), is ≈ 0.12 N m with the floor, ≈ 1.2 N of force per
  // joint equation; the observer's lag averages ≈ 1/(K_O Δ) = 10 periods and the filter's memory
  // 20, so the error stays near σ, and 2 N (1.5 × the worst seen, 16 % of the force) holds it at
  // that level. The mean must stay at the level of the averaged noise.
  EXPECT_LT(worst_force_error, 2.0);
  EXPECT_LT(sum_force_error / checked, 0.6);
  // The point lies on the force's line of action within 1 cm (measured ≤ 6.4 mm over seeds 1–9): a
  // quarter of the cylinder's radius, so it is on the pushed side of link 7.
  EXPECT_LT(worst_point_error, 0.01);
}

TEST(ProprioceptiveFeedback, RepeatsItselfForASeed) {
  const Model model = loadUrdf(kLwr);
  // Half a second from the hand's arrival (after the tare).
  const int steps = static_cast<int>(std::lround(1e3 * (ProprioceptiveFeedbackSettings{}.tare_time + 0.6)));
  const PushRun a = runPush(model, 11, steps), b = runPush(model, 11, steps), c = runPush(model, 12, steps);
  EXPECT_GT(a.feedback.size(), 100u);  // the push is found within them
  EXPECT_EQ(a.feedback, b.feedback);
  EXPECT_EQ(a.residual, b.residual);
  EXPECT_EQ(a.states, b.states);
  EXPECT_NE(a.feedback, c.feedback);  // other sensor noise, other estimates
  EXPECT_NE(a.residual, c.residual);
  EXPECT_EQ(a.states, c.states);  // the noise never touches the plant
}

}  // namespace
}  // namespace cfmpc
