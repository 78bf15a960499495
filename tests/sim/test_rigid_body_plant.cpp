// The rigid-body plant: energy conservation without damping, dissipation with contact damping, the
// stability bound of its step (a 1-DOF lever where the bound is known in closed form, and each arm),
// the static equilibrium of a stiff contact against the analytic solution τ = g(q) − Jᵀλ, torque
// clamping, the joint stops and configuration errors. The arms' checks run on each arm
// (tests/support/arms.hpp).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/sim/simulator.hpp"
#include "cfmpc/sim/step_stability.hpp"
#include "support/arms.hpp"

namespace cfmpc {
namespace {

using test::Arm;

Eigen::Matrix3d rotationAboutY(double angle) { return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

JointStops undamped() {
  JointStops stops;
  stops.damping = Eigen::VectorXd::Zero(7);
  return stops;
}

// ½ k δ² of every link's deepest shape in every obstacle, pressing or not: the contact springs'
// share of the energy (the force law is this potential's gradient plus the damper).
double contactEnergy(const Model& model, const Data& kinematics, const Environment& environment) {
  double e = 0.0;
  for (const Obstacle& obstacle : environment.obstacles())
    for (int k = 1; k <= model.nq(); ++k) {
      double deepest = 0.0;
      for (const CollisionShape& shape : model.link(k).collision_shapes) {
        Penetration p;
        if (obstaclePenetration(obstacle, shape, kinematics.link_placement[static_cast<size_t>(k)] * shape.placement, p))
          deepest = std::max(deepest, p.depth);
      }
      e += 0.5 * obstacle.material.stiffness * deepest * deepest;
    }
  return e;
}

class SimPlantOnEachArm : public ::testing::TestWithParam<Arm> {};

// The table's rows name their own models: link names, the flange as the tip frame, a posture inside
// the limits.
TEST_P(SimPlantOnEachArm, ArmTableMatchesItsModel) {
  const Arm& arm = GetParam();
  const Model& model = *arm.model();
  ASSERT_EQ(model.nq(), 7);
  for (int k = 1; k <= 7; ++k) EXPECT_EQ(model.link(k).name, arm.links[static_cast<size_t>(k - 1)]);
  EXPECT_EQ(model.frame(model.tipFrameIndex()).name, arm.end_effector_frame);
  EXPECT_TRUE((arm.posture.array() > model.positionLower().array() + 0.1).all());
  EXPECT_TRUE((arm.posture.array() < model.positionUpper().array() - 0.1).all());
}

TEST_P(SimPlantOnEachArm, EnergyConservedWithoutGravityDampingOrContact) {
  // Zero gravity, every joint moving at 0.5 rad/s: 1 s of tumbling through the Coriolis coupling.
  // Semi-implicit Euler errs by O(h) in energy: 5e-5 of it at h = 0.1 ms (5e-4 at 1 ms).
  const Model model = GetParam().model()->withGravity(Eigen::Vector3d::Zero());
  RigidBodyPlant plant(model, PlantSettings{}, undamped());
  Eigen::VectorXd v(7);
  v << 0.5, -0.5, 0.5, -0.5, 0.5, -0.5, 0.5;
  plant.reset(0.1 * Eigen::VectorXd::Ones(7), v);
  const double initial = plant.energy();
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    plant.step(Eigen::VectorXd::Zero(7));
    ASSERT_FALSE(plant.report().any_beyond_limit);
    worst = std::max(worst, std::abs(plant.energy() - initial));
  }
  EXPECT_LT(worst, 1e-4 * initial) << "energy " << initial << " J drifted by " << worst << " J";
  EXPECT_GT((plant.q() - 0.1 * Eigen::VectorXd::Ones(7)).norm(), 0.5);  // it did move
}

// With gravity and no command, the arm falls from nearly upright onto its stops (undamped springs
// here) and the wrist whips at tens of rad/s. Returns the largest energy error over 1 s at
// `sub_steps` per period, and the energy.
double energyErrorFallingOntoTheStops(const Arm& arm, int sub_steps, double& initial) {
  PlantSettings settings;
  settings.sub_steps = sub_steps;
  RigidBodyPlant plant(*arm.model(), settings, undamped());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q(1) = 0.05;
  q(3) = -0.05;
  plant.reset(arm.carried(q), Eigen::VectorXd::Zero(7));
  initial = plant.energy();
  double worst = 0.0;
  bool stopped = false;
  for (int i = 0; i < 1000; ++i) {
    plant.step(Eigen::VectorXd::Zero(7));
    stopped = stopped || plant.report().any_beyond_limit;
    worst = std::max(worst, std::abs(plant.energy() - initial));
  }
  EXPECT_TRUE(stopped);
  return worst;
}

// The error is semi-implicit Euler's, first order in h: halving the step halves it (conserved in the
// limit; measured ratio 0.50 on both arms). At the default step the LWR stays within 0.5 J of its
// 100 J (measured 0.18 J); the iiwa, heavier, with stiffer stops (τ_max / 0.02 rad) and a faster
// whip, errs by 0.61 J of its 166 J, first order as well, and takes no bound of its own here.
TEST_P(SimPlantOnEachArm, EnergyConservedFallingOntoTheJointStops) {
  const int sub_steps = PlantSettings{}.sub_steps;
  double initial = 0.0;
  const double coarse = energyErrorFallingOntoTheStops(GetParam(), sub_steps, initial);
  const double fine = energyErrorFallingOntoTheStops(GetParam(), 2 * sub_steps, initial);
  std::printf("falling onto the stops: %.4f J of %.4f J at h, %.4f J at h/2\n", coarse, initial, fine);
  EXPECT_LT(fine, 0.55 * coarse) << "not first order in h";
  if (GetParam().name == "Lwr4Plus") EXPECT_LT(coarse, 0.5) << "of " << initial << " J";
}

// A double pendulum (two 0.4 m links about y, hung from 1 m, no joint limits, so no stops to
// store or lose energy) of cylinders with a sphere at the tip, released horizontal to swing through
// a box and a sphere: the GJK/EPA contacts of the cylinders and the closed forms of the sphere.
// Returns the largest energy rise between two periods and the energy lost from start to end.
Model swingingPendulum() {
  Joint shoulder, elbow;
  shoulder.name = "shoulder";
  shoulder.axis = elbow.axis = Eigen::Vector3d::UnitY();
  shoulder.placement.translation = Eigen::Vector3d(0, 0, 1.0);
  elbow.name = "elbow";
  elbow.placement.translation = Eigen::Vector3d(0, 0, -0.4);
  const Inertia link{1.5, Eigen::Vector3d(0, 0, -0.2), Eigen::Vector3d(0.02, 0.02, 0.002).asDiagonal()};
  const Transform middle{Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -0.2)};
  ModelBuilder builder("pendulum");
  builder.addLink("upper", shoulder, link).addLink("lower", elbow, link);
  builder.addCollisionShape(1, CollisionShape::cylinder(0.05, 0.4, middle));
  builder.addCollisionShape(2, CollisionShape::cylinder(0.05, 0.4, middle));
  builder.addCollisionShape(2, CollisionShape::sphere(0.06, Transform{Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -0.4)}));
  return builder.build();
}

// The energy in free flight between contact episodes: semi-implicit Euler conserves a shadow
// energy O(h |v| |λ|) (≈ 0.01 J here) away from the true one while a contact pushes, so the energy
// is compared out of contact, once before the first episode and once after each.
std::vector<double> energiesBetweenContacts(double contact_damping, int sub_steps = PlantSettings{}.sub_steps) {
  const Model model = swingingPendulum();
  ContactMaterial material;
  material.stiffness = 1e4;
  material.damping = contact_damping;
  Environment environment;
  environment.add(Obstacle::box("block", Eigen::Vector3d(0.1, 0.0, 0.15), rotationAboutY(0.3), Eigen::Vector3d(0.1, 0.3, 0.1), material));
  environment.add(Obstacle::sphere("ball", Eigen::Vector3d(-0.45, 0.0, 0.45), 0.1, material));
  SimulatorSettings settings;
  settings.plant.feedback.mode = FeedbackMode::GroundTruth;
  settings.plant.sub_steps = sub_steps;
  Simulator sim(model, environment, {}, settings);
  sim.reset(Eigen::Vector2d(M_PI / 2, 0.0), Eigen::Vector2d::Zero());
  RigidBodyPlant probe(model);  // energy() of the simulator's state
  std::vector<double> energies;
  bool touching = true;  // so that the first free period is recorded
  for (int i = 0; i < 3000; ++i) {
    probe.reset(sim.last().q, sim.last().v);
    const bool now_touching = contactEnergy(model, probe.data(), environment) > 0.0;
    if (touching && !now_touching) energies.push_back(probe.energy());
    touching = now_touching;
    sim.step(Eigen::Vector2d::Zero());
  }
  return energies;
}

TEST(SimPlantEnergy, ContactDampingDissipatesAnUndampedContactConserves) {
  const auto largestChange = [](const std::vector<double>& energies) {
    double largest = 0.0;
    for (size_t i = 1; i < energies.size(); ++i) largest = std::max(largest, std::abs(energies[i] - energies[i - 1]));
    return largest;
  };
  // Undamped: each episode returns the energy (29.4 J) to within the integrator's O(h) error,
  // 0.025 J at the default step, 4× smaller at a 4× finer one: the contact law is conservative.
  const std::vector<double> undamped = energiesBetweenContacts(0.0);
  ASSERT_GE(undamped.size(), 4u);  // at least three contact episodes
  EXPECT_LT(largestChange(undamped), 0.05);
  EXPECT_LT(largestChange(energiesBetweenContacts(0.0, 4 * PlantSettings{}.sub_steps)), largestChange(undamped) / 3.0);
  // Damped: every episode loses energy.
  const std::vector<double> damped = energiesBetweenContacts(20.0);
  ASSERT_GE(damped.size(), 4u);
  for (size_t i = 1; i < damped.size(); ++i)
    EXPECT_LT(damped[i], damped[i - 1] - 0.1) << "damped episode " << i << " did not lose energy";
}

// ---- the step's stability bound ----

// A lever of length L = 0.5 m turning about z (gravity along z does no work on it) with a sphere
// at its tip pressing, under a constant torque, on a plane facing −y: the contact sees the mass
// m = I_zz / L² = (1 kg · L² + 1e-3 kg m²) / L² = 1.004 kg.
struct Lever {
  static constexpr double kLength = 0.5, kMass = 1.0, kInertiaAboutCom = 1e-3;
  static double effectiveMass() { return (kMass * kLength * kLength + kInertiaAboutCom) / (kLength * kLength); }

  static Model model() {
    Joint hinge;
    hinge.name = "hinge";
    hinge.axis = Eigen::Vector3d::UnitZ();
    const Inertia arm{kMass, Eigen::Vector3d(kLength, 0, 0), kInertiaAboutCom * Eigen::Matrix3d::Identity()};
    ModelBuilder builder("lever");
    builder.addLink("arm", hinge, arm);
    builder.addCollisionShape(1, CollisionShape::sphere(0.02, Transform{Eigen::Matrix3d::Identity(), Eigen::Vector3d(kLength, 0, 0)}));
    return builder.build();
  }

  // The lever starts 10 % deeper than the equilibrium δ_eq = 10 N / k it is pressed to, so that it
  // stays on the spring (the analysis is about a spring; bouncing on and off it at a large ωh is
  // worse: from δ = 0 even 0.9 of the bound grows, which is why the default step keeps ωh ≈ 0.1).
  // Returns the largest |δ − δ_eq| over the last third of `periods` steps of h, in units of δ_eq.
  static double lateDeviation(double stiffness, double damping, double step, int periods) {
    ContactMaterial material;
    material.stiffness = stiffness;
    material.damping = damping;
    Environment environment;
    environment.add(Obstacle::plane("wall", Eigen::Vector3d(0, 0.02, 0), -Eigen::Vector3d::UnitY(), material));
    SimulatorSettings settings;
    settings.plant.control_period = step;
    settings.plant.sub_steps = 1;
    settings.smallest_effective_mass = 1e3;  // let any step through: finding the bound is the point
    settings.stability_margin = 1.0;
    Simulator sim(model(), environment, {}, settings);
    const double equilibrium = 10.0 / stiffness;
    sim.reset(Eigen::VectorXd::Constant(1, std::asin(1.1 * equilibrium / kLength)), Eigen::VectorXd::Zero(1));
    const Eigen::VectorXd press = Eigen::VectorXd::Constant(1, 10.0 * kLength);
    double largest = 0.0;
    for (int i = 0; i < periods; ++i) {
      const PlantStep& s = sim.step(press);
      if (s.status != PlantStatus::Ok || !s.q.allFinite() || std::abs(s.q(0)) > 1.0)
        return std::numeric_limits<double>::infinity();  // thrown off the wall
      const double depth = s.contacts.empty() ? 0.0 : s.contacts[0].depth;
      if (3 * i >= 2 * periods) largest = std::max(largest, std::abs(depth - equilibrium) / equilibrium);
    }
    return largest;
  }
};

TEST(SimStepStability, BoundSeparatesBoundedFromGrowingOnALever) {
  const double m = Lever::effectiveMass();
  for (const double zeta : {0.0, 0.5}) {
    const double k = 1e6, d = 2.0 * zeta * std::sqrt(k * m);
    const double bound = semiImplicitEulerStepBound(k, d, m);
    EXPECT_NEAR(bound, 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta) / std::sqrt(k / m), 1e-15);
    // Inside the bound the initial 0.1 δ_eq oscillation stays (ζ = 0: semi-implicit Euler stretches
    // it by 1/√(1 − (ωh/2)²) ≈ 2.3 at 0.9 of the bound) or dies out (ζ = 0.5); outside it grows
    // until the contact lets go (ζ = 0) or the one-sided damper, which cannot pull, caps it.
    const double inside = Lever::lateDeviation(k, d, 0.9 * bound, 3000);
    const double outside = Lever::lateDeviation(k, d, 1.1 * bound, 3000);
    const double twice = Lever::lateDeviation(k, d, 2.0 * bound, 300);
    EXPECT_LT(inside, zeta == 0.0 ? 0.3 : 1e-3) << "ζ = " << zeta << " at 0.9 × bound";
    EXPECT_GT(outside, 0.5) << "ζ = " << zeta << " at 1.1 × bound";
    EXPECT_GT(twice, 0.5) << "ζ = " << zeta << " at 2 × bound";
  }
}

TEST_P(SimPlantOnEachArm, DefaultStepIsInsideTheBoundForTheSmallestEffectiveMass) {
  // The figure rigid_body_plant.hpp's choice of sub-step rests on: the smallest effective mass any contact on the arm
  // sees, sampled over random configurations and points of every shape, is above the 0.05 kg the
  // simulator checks against; and the stiffest intended contact, k = 1e5 N/m with d = 100 N s/m,
  // is then stable with a margin of 5 at the default 0.1 ms.
  const Model& model = *GetParam().model();
  Data data(model);
  std::mt19937 rng(5);
  double smallest = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd J(3, 7);
  for (int s = 0; s < 2000; ++s) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i)
      q(i) = std::uniform_real_distribution<double>(model.positionLower()(i), model.positionUpper()(i))(rng);
    crba(model, data, q);
    const Eigen::MatrixXd Minv = data.M.inverse();
    for (int k = 1; k <= 7; ++k)
      for (const CollisionShape& shape : model.link(k).collision_shapes) {
        const Eigen::Vector3d u = Eigen::Vector3d::Random().normalized();
        const Transform placement = data.link_placement[static_cast<size_t>(k)] * shape.placement;
        const Eigen::Vector3d point = data.link_placement[static_cast<size_t>(k)].inverse().act(
            shape.withPlacement(placement).support(u, SupportTie::FaceCentre));
        pointJacobian(data, k, point, J);
        const Eigen::Matrix3d G = J * Minv * J.transpose();
        smallest = std::min(smallest, 1.0 / Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(G).eigenvalues()(2));
      }
  }
  EXPECT_GT(smallest, SimulatorSettings{}.smallest_effective_mass);
  // On the LWR the check is not slack by much: link 7's flange, ~0.076 kg (the LWR's figure).
  if (GetParam().name == "Lwr4Plus") EXPECT_LT(smallest, 0.1);
  const double h = PlantSettings{}.subStep();
  EXPECT_GT(semiImplicitEulerStepBound(1e5, 100.0, SimulatorSettings{}.smallest_effective_mass), 5.0 * h);
  RecordProperty("smallest_effective_mass_kg", std::to_string(smallest));
}

// The flange (link 7's tilted cylinder) held against a wall facing +x by a joint PD around q0 plus
// the torque that makes q0 a static equilibrium with contact force λ* = f* n:
// τ = g(q0) − J(q0)ᵀ λ* + K (q0 − q) − D q̇. With the wall placed so that the flange's deepest
// point is f*/k into it at q0, the arm must settle at q0 with exactly λ*.
struct WallPress {
  explicit WallPress(const Arm& arm)
      : model(*arm.model()), q0(arm.carried((Eigen::VectorXd(7) << 0.0, 1.0, 0.0, -1.2, 0.0, -0.2, 0.0).finished())) {}
  const Model& model;
  Eigen::VectorXd q0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double target_force = 20.0;  // f* [N]

  // Runs `periods` control periods; returns false if the plant failed or blew up.
  bool run(const ContactMaterial& material, int sub_steps, double smallest_mass, const Eigen::VectorXd& q_start,
           const Eigen::VectorXd& v_start, int periods, TrueContact& last_contact, Eigen::VectorXd& q_end,
           Eigen::VectorXd& v_end, Eigen::VectorXd& equilibrium_residual) {
    Data data(model);
    forwardKinematics(model, data, q0);
    const CollisionShape& flange = model.link(7).collision_shapes.front();
    const Eigen::Vector3d deepest = flange.withPlacement(data.link_placement[7] * flange.placement).support(-normal, SupportTie::FaceCentre);
    const Eigen::Vector3d wall_point = deepest + (target_force / material.stiffness) * normal;
    Eigen::MatrixXd J(3, 7);
    pointJacobian(data, 7, data.link_placement[7].inverse().act(deepest), J);
    const Eigen::VectorXd feedforward = gravityTorque(model, data, q0) - J.transpose() * (target_force * normal);
    const Eigen::MatrixXd M = crba(model, data, q0);
    const Eigen::MatrixXd K = 900.0 * M, D = 60.0 * M;  // 30 rad/s, critically damped, per joint space

    Environment environment;
    environment.add(Obstacle::plane("wall", wall_point, normal, material));
    SimulatorSettings settings;
    settings.plant.sub_steps = sub_steps;
    settings.smallest_effective_mass = smallest_mass;
    settings.stability_margin = 1.0;
    settings.plant.feedback.mode = FeedbackMode::GroundTruth;
    Simulator sim(model, environment, {}, settings);
    sim.reset(q_start, v_start);
    Eigen::VectorXd command(7);
    for (int i = 0; i < periods; ++i) {
      command = feedforward + K * (q0 - sim.last().q) - D * sim.last().v;
      const PlantStep& s = sim.step(command);
      if (s.status != PlantStatus::Ok || !s.v.allFinite() || s.v.norm() > 1e3) return false;
    }
    const PlantStep& s = sim.last();
    q_end = s.q;
    v_end = s.v;
    const TrueContact* c = sim.trueContacts().ofLink(7);
    if (!c || s.contacts.size() != 1) return false;
    last_contact = *c;
    // Static balance at the final state: g(q) − τ_applied = J(q)ᵀ λ.
    forwardKinematics(model, data, q_end);
    pointJacobian(data, 7, c->point_in_link, J);
    command = feedforward + K * (q0 - q_end) - D * v_end;
    equilibrium_residual = gravityTorque(model, data, q_end) - command - J.transpose() * c->force;
    return true;
  }
};

TEST_P(SimPlantOnEachArm, StiffContactSettlesToTheAnalyticStaticForce) {
  WallPress press(GetParam());
  ContactMaterial wall;
  wall.stiffness = 1e5;  // the stiffest contact the default step is designed for
  wall.damping = 100.0;
  TrueContact contact;
  Eigen::VectorXd q, v, residual;
  Eigen::VectorXd start = press.q0;
  start(1) -= 0.02;  // 1.5 cm off the wall: it must arrive, hit and settle
  ASSERT_TRUE(press.run(wall, PlantSettings{}.sub_steps, SimulatorSettings{}.smallest_effective_mass, start,
                        Eigen::VectorXd::Zero(7), 3000, contact, q, v, residual));
  EXPECT_LT((contact.force - press.target_force * press.normal).norm(), 1e-3 * press.target_force)
      << "force " << contact.force.transpose();
  EXPECT_LT((q - press.q0).norm(), 1e-5);
  EXPECT_LT(v.norm(), 1e-6);
  EXPECT_LT(residual.norm(), 1e-6) << residual.transpose();
}

TEST_P(SimPlantOnEachArm, StiffContactBlowsUpAtTwiceTheBound) {
  // The same press with an undamped wall so stiff that its bound, for the effective mass this
  // contact sees at q0 (m = 1/(nᵀ J M⁻¹ Jᵀ n)), is 0.5 ms. Started at the static solution with a
  // small velocity (it stays on the wall), it holds at the default 0.1 ms and blows up at 1 ms.
  WallPress press(GetParam());
  Data data(press.model);
  forwardKinematics(press.model, data, press.q0);
  const CollisionShape& flange = press.model.link(7).collision_shapes.front();
  const Eigen::Vector3d deepest = flange.withPlacement(data.link_placement[7] * flange.placement).support(-press.normal, SupportTie::FaceCentre);
  Eigen::MatrixXd J(3, 7);
  pointJacobian(data, 7, data.link_placement[7].inverse().act(deepest), J);
  const Eigen::MatrixXd M = crba(press.model, data, press.q0);
  const double m = 1.0 / (press.normal.transpose() * J * M.inverse() * J.transpose() * press.normal)(0);
  ContactMaterial wall;
  wall.damping = 0.0;
  wall.stiffness = m * std::pow(2.0 / 0.5e-3, 2);  // ω = 2 / 0.5 ms
  ASSERT_NEAR(semiImplicitEulerStepBound(wall.stiffness, 0.0, m), 0.5e-3, 1e-12);
  TrueContact contact;
  Eigen::VectorXd q, v, residual;
  const Eigen::VectorXd nudge = (Eigen::VectorXd(7) << 0.0, 1e-4, 0.0, 0.0, 0.0, 0.0, 0.0).finished();  // ~0.07 mm/s
  EXPECT_TRUE(press.run(wall, 10, m, press.q0, nudge, 1000, contact, q, v, residual));
  EXPECT_LT(std::abs(contact.force.norm() - press.target_force), 0.5 * press.target_force);
  EXPECT_FALSE(press.run(wall, 1, 1e3, press.q0, nudge, 1000, contact, q, v, residual));
}

// ---- command, limits, configuration ----

TEST_P(SimPlantOnEachArm, ClampsTheCommandToTheEffortLimitsAndSaysWhich) {
  const Model& model = *GetParam().model();
  const Eigen::VectorXd& limit = model.effortLimit();  // the LWR's 176, …, 38; the iiwa's 320, …, 40 N m
  RigidBodyPlant plant(model);
  Eigen::VectorXd command = Eigen::VectorXd::Zero(7);
  command(0) = limit(0) + 24.0;
  command(5) = -limit(5) - 12.0;
  command(6) = limit(6) - 8.0;  // within
  const PlantReport& report = plant.step(command);
  EXPECT_TRUE(report.any_torque_clamped);
  EXPECT_DOUBLE_EQ(report.applied_torque(0), limit(0));
  EXPECT_DOUBLE_EQ(report.applied_torque(5), -limit(5));
  EXPECT_DOUBLE_EQ(report.applied_torque(6), limit(6) - 8.0);
  EXPECT_TRUE(report.torque_clamped(0) && report.torque_clamped(5));
  EXPECT_FALSE(report.torque_clamped(6) || report.torque_clamped(1));
  EXPECT_FALSE(plant.step(Eigen::VectorXd::Zero(7)).any_torque_clamped);
}

TEST_P(SimPlantOnEachArm, JointStopHoldsAPushAndReportsIt) {
  // The arm upright, held by gravity compensation and a PD; joint 7 pushed with 10 N m past its
  // upper limit: it rests τ / k_l beyond it (k_l = τ_max / 0.02 rad), reported as beyond its limit.
  const Model& model = *GetParam().model();
  RigidBodyPlant plant(model);
  Data data(model);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(7);
  q0(6) = model.positionUpper()(6) - 0.05;
  plant.reset(q0, Eigen::VectorXd::Zero(7));
  Eigen::VectorXd command(7);
  for (int i = 0; i < 2000; ++i) {
    command = gravityTorque(model, data, plant.q()) + 100.0 * (q0 - plant.q()) - 5.0 * plant.v();
    command(6) = 10.0;
    plant.step(command);
  }
  const double k = plant.jointStops().stiffness(6);
  EXPECT_DOUBLE_EQ(k, model.effortLimit()(6) / 0.02);
  EXPECT_NEAR(plant.q()(6), model.positionUpper()(6) + 10.0 / k, 1e-6);
  EXPECT_TRUE(plant.report().beyond_limit(6));
  EXPECT_FALSE(plant.report().beyond_limit(5));
}

TEST_P(SimPlantOnEachArm, BadCommandIsReportedAndDoesNotAdvance) {
  const Model& model = *GetParam().model();
  RigidBodyPlant plant(model);
  Eigen::VectorXd command = Eigen::VectorXd::Zero(7);
  command(2) = std::nan("");
  EXPECT_EQ(plant.step(command).status, PlantStatus::InvalidCommand);
  EXPECT_EQ(plant.step(Eigen::VectorXd::Zero(3)).status, PlantStatus::InvalidCommand);
  EXPECT_EQ(plant.time(), 0.0);
  EXPECT_EQ(plant.step(Eigen::VectorXd::Zero(7)).status, PlantStatus::Ok);
  EXPECT_NEAR(plant.time(), 1e-3, 1e-15);
}

TEST(SimPlant, ViscousJointDampingSlowsAFreeJoint) {
  // The lever spinning freely: D q̇ on its inertia I = 0.251 kg m² decays the rate as
  // (1 − h D / I)^N ≈ exp(−D t / I).
  PlantSettings settings;
  settings.model_errors.joint_damping = Eigen::VectorXd::Constant(1, 0.5);
  RigidBodyPlant plant(Lever::model(), settings);
  plant.reset(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1));
  const double inertia = Lever::effectiveMass() * Lever::kLength * Lever::kLength;
  for (int i = 0; i < 500; ++i) plant.step(Eigen::VectorXd::Zero(1));
  EXPECT_NEAR(plant.v()(0), std::pow(1.0 - plant.subStep() * 0.5 / inertia, 5000), 1e-12);
  EXPECT_NEAR(plant.v()(0), std::exp(-0.5 * 0.5 / inertia), 1e-4);
}

TEST_P(SimPlantOnEachArm, ConfigurationErrorsNameTheBadValue) {
  const Model& model = *GetParam().model();
  const auto message = [&](const PlantSettings& s, const JointStops& stops = {}) {
    try {
      RigidBodyPlant plant(model, s, stops);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PlantSettings s;
  s.sub_steps = 0;
  EXPECT_NE(message(s).find("sub_steps = 0"), std::string::npos) << message(s);
  s = PlantSettings{};
  s.control_period = -1e-3;
  EXPECT_NE(message(s).find("control_period"), std::string::npos) << message(s);
  s = PlantSettings{};
  s.model_errors.joint_damping = Eigen::VectorXd::Zero(3);
  EXPECT_NE(message(s).find("joint_damping"), std::string::npos) << message(s);
  s = PlantSettings{};
  s.model_errors.armature = Eigen::VectorXd::Constant(7, 0.1);
  EXPECT_NE(message(s).find("armature is not modelled by the built-in plant"), std::string::npos) << message(s);
  JointStops stops;
  stops.stiffness = Eigen::VectorXd::Constant(7, 100.0);
  stops.stiffness(4) = -1.0;
  EXPECT_NE(message(PlantSettings{}, stops).find(model.joint(5).name), std::string::npos) << message(PlantSettings{}, stops);
}

INSTANTIATE_TEST_SUITE_P(Arms, SimPlantOnEachArm, ::testing::ValuesIn(test::arms()), test::ArmName());

}  // namespace
}  // namespace cfmpc
