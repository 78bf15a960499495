// PlantReport::base_wrench on the built-in plant against Orocos KDL, which nobody here wrote: KDL's
// inverse dynamics of each arm (tests/support/arms.hpp) on a six-joint mount (tests/reference/kdl_chain.hpp, its convention
// checked in closed form by KdlAdapter.MountedChainAtRestClosedForm) gives the wrench the mount
// exerts on the robot, base link included, at the plant's own q, v and q̈ of a sub-step and under its
// contact force; the sensor reads the opposite. One sub-step, then the mean over a period's ten, and
// at rest the closed form f = m_total g, n = (Σ m_k c_k) × g.
//
// Tolerance, as max |plant − reference| / max(1, max |reference|): 1e-9. Both evaluate the same
// Newton–Euler balance in double precision on the same data (the URDF's inertias, the plant's q̈), so
// they differ by rounding: up to 1e-13 relative here, where 20 N m on the wrist's small inertia makes
// q̈ of order 1e5 rad/s² and link forces that cancel in the sum. 1e-9 still fails on any modelling
// difference (a missing base link, a moment about the wrong point, a sign).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <random>
#include <string>
#include <vector>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/effort_limits.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/sim/rigid_body_plant.hpp"
#include "reference/kdl_chain.hpp"
#include "support/arms.hpp"
#include "support/finite_difference.hpp"
#include "support/random_states.hpp"

namespace cfmpc {
namespace {

using test::Arm;
using test::relativeError;

const std::string kLwr = CFMPC_MODEL_DIR "/lwr4plus.urdf";
constexpr double kTolerance = 1e-9;
constexpr int kStates = 20;
constexpr unsigned kMount = 7;  // the mounted chain's six mount joints and the root link's segment

// The mount's reaction from KDL, negated: what the sensor reads at (q, v, q̈) under `force` (if any).
class KdlBaseSensor {
 public:
  KdlBaseSensor(const Model& model, const Arm& arm)
      : model_(model),
        chain_(reference::kdlMountedChainFromUrdfFile(arm.urdf, "world", arm.end_effector_frame)),
        arm_(reference::kdlChainFromUrdfFile(arm.urdf, "world", arm.end_effector_frame)),
        solver_(chain_, KDL::Vector(model.gravity().x(), model.gravity().y(), model.gravity().z())),
        fk_(arm_),
        q_(chain_.getNrOfJoints()), v_(chain_.getNrOfJoints()), a_(chain_.getNrOfJoints()), torque_(chain_.getNrOfJoints()) {}

  Vector6d read(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& ddq, const PointForce* force) {
    SetToZero(q_), SetToZero(v_), SetToZero(a_);
    q_.data.tail(model_.nq()) = q;
    v_.data.tail(model_.nv()) = v;
    a_.data.tail(model_.nv()) = ddq;
    KDL::Wrenches wrenches(chain_.getNrOfSegments(), KDL::Wrench::Zero());
    if (force) {
      // The segment of the link's URDF frame, which is cfmpc's link frame: (Rᵀ λ; p × Rᵀ λ).
      const int segment = segmentOf(model_.link(force->link).name);
      KDL::Frame pose;
      KDL::JntArray arm_q(arm_.getNrOfJoints());
      arm_q.data = q;
      EXPECT_GE(fk_.JntToCart(arm_q, pose, segment + 1), 0);
      const KDL::Vector f = pose.M.Inverse(KDL::Vector(force->force.x(), force->force.y(), force->force.z()));
      const KDL::Vector p(force->point.x(), force->point.y(), force->point.z());
      wrenches[kMount + static_cast<size_t>(segment)] = KDL::Wrench(f, p * f);
    }
    EXPECT_GE(solver_.CartToJnt(q_, v_, a_, wrenches, torque_), 0);
    return -torque_.data.head<6>();
  }

 private:
  int segmentOf(const std::string& name) const {
    for (unsigned i = 0; i < arm_.getNrOfSegments(); ++i)
      if (arm_.getSegment(i).getName() == name) return static_cast<int>(i);
    ADD_FAILURE() << "no KDL segment " << name;
    return 0;
  }

  const Model& model_;
  KDL::Chain chain_, arm_;  // the solvers keep references to them
  KDL::ChainIdSolver_RNE solver_;
  KDL::ChainFkSolverPos_recursive fk_;
  KDL::JntArray q_, v_, a_, torque_;
};

// A constant world-frame force at a point fixed on a link, which also records the state of every
// sub-step: (q, v) when the plant asks for the forces, and the q̈ the previous sub-step left in its
// data (the last one's is read after step()).
class RecordingForce final : public ExternalForces {
 public:
  RecordingForce(const RigidBodyPlant& plant, const PointForce* force) : plant_(plant), force_(force) {}
  PointForces evaluate(double, const Data& data) noexcept override {
    if (!q.empty()) ddq.push_back(data.ddq);
    q.push_back(plant_.q());
    v.push_back(plant_.v());
    return force_ ? PointForces(force_, 1) : PointForces{};
  }
  std::vector<Eigen::VectorXd> q, v, ddq;

 private:
  const RigidBodyPlant& plant_;
  const PointForce* force_;
};

struct Draw {
  Eigen::VectorXd q, v, command;
  PointForce force;
};

// A state inside the LWR's (symmetric) limits, moving at up to 1.5 rad/s per joint, a command g(q)
// plus up to 20 N m per joint, and a push of up to 40 N per axis at a point up to 10 cm per axis from
// a random link's origin.
Draw draw(const Model& model, test::RandomStates& random) {
  Data data(model);
  Draw d;
  d.q = 0.8 * random.configuration();
  d.v = random.vector(1.5);
  d.command = Eigen::VectorXd::Zero(model.nv());
  clampToEffortLimits(model, gravityTorque(model, data, d.q) + random.vector(20.0), d.command);
  d.force.link = random.link();
  d.force.point = random.vector3(0.1);
  d.force.force = random.vector3(40.0);
  return d;
}

class RigidBodyPlantBaseWrenchOnEachArm : public ::testing::TestWithParam<Arm> {};

TEST_P(RigidBodyPlantBaseWrenchOnEachArm, OneSubStepIsTheMountReactionOfKdl) {
  const Model& model = *GetParam().model();
  ASSERT_EQ(model.link(0).inertia.mass, GetParam().name == "Lwr4Plus" ? 1.210324544 : 5.0)
      << "the base link's URDF mass, in cfmpc's link 0";
  PlantSettings settings;
  settings.control_period = 1e-4;
  settings.sub_steps = 1;
  RigidBodyPlant plant(model, settings);
  KdlBaseSensor kdl(model, GetParam());
  test::RandomStates random(model, 11);
  double worst = 0.0, worst_pushed = 0.0, largest_push = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const Draw d = draw(model, random);
    const bool pushed = s % 2 == 1;
    RecordingForce external(plant, pushed ? &d.force : nullptr);
    plant.reset(d.q, d.v);
    const PlantReport& report = plant.step(d.command, &external);
    ASSERT_EQ(report.status, PlantStatus::Ok);
    ASSERT_EQ(external.q.size(), 1u);
    const Vector6d expected = kdl.read(d.q, d.v, plant.data().ddq, pushed ? &d.force : nullptr);
    double& worst_of_kind = pushed ? worst_pushed : worst;
    worst_of_kind = std::max(worst_of_kind, relativeError(report.base_wrench, expected));
    if (pushed) {
      // The push is really in it: the same state and q̈ without it reads off by the push's wrench.
      const Vector6d without = kdl.read(d.q, d.v, plant.data().ddq, nullptr);
      largest_push = std::max(largest_push, (expected - without).head<3>().norm());
      EXPECT_LE(((expected - without).head<3>() - d.force.force).norm(), 1e-9 * d.force.force.norm());
    }
  }
  std::printf("base wrench, one sub-step: largest relative disagreement with KDL %.3g free, %.3g pushed (up to %.1f N)\n",
              worst, worst_pushed, largest_push);
  EXPECT_LE(worst, kTolerance);
  EXPECT_LE(worst_pushed, kTolerance);
}

// Ten sub-steps: the report is the mean of the sub-steps' readings, as joint_torque is, and not the
// last sub-step's (the readings move by far more than the tolerance within a period).
TEST_P(RigidBodyPlantBaseWrenchOnEachArm, PeriodMeanOfTheSubStepsReadings) {
  const Model& model = *GetParam().model();
  RigidBodyPlant plant(model);
  ASSERT_EQ(plant.settings().sub_steps, 10);
  KdlBaseSensor kdl(model, GetParam());
  test::RandomStates random(model, 12);
  double worst = 0.0, least_spread = INFINITY;
  for (int s = 0; s < kStates; ++s) {
    const Draw d = draw(model, random);
    const bool pushed = s % 2 == 1;
    RecordingForce external(plant, pushed ? &d.force : nullptr);
    plant.reset(d.q, d.v);
    const PlantReport& report = plant.step(d.command, &external);
    ASSERT_EQ(report.status, PlantStatus::Ok);
    external.ddq.push_back(plant.data().ddq);
    ASSERT_EQ(external.q.size(), 10u);
    Vector6d mean = Vector6d::Zero();
    std::vector<Vector6d> readings;
    for (size_t k = 0; k < external.q.size(); ++k) {
      readings.push_back(kdl.read(external.q[k], external.v[k], external.ddq[k], pushed ? &d.force : nullptr));
      mean += readings.back() / 10.0;
    }
    worst = std::max(worst, relativeError(report.base_wrench, mean));
    least_spread = std::min(least_spread, relativeError(readings.back(), mean));
  }
  std::printf("base wrench, period of 10 sub-steps: largest relative disagreement with the mean of KDL's %.3g; "
              "the last sub-step off the mean by at least %.3g\n", worst, least_spread);
  EXPECT_LE(worst, kTolerance);
  EXPECT_GT(least_spread, 1e3 * kTolerance);
}

// At rest under g(q) of the arm as integrated (here with a payload of 0.8 kg on the flange): the robot
// presses on its mount with its whole weight, base link and payload included, at its centre of mass.
// LWR-only: the masses summed are read off models/lwr4plus.urdf by hand, a check on the loader too.
TEST(RigidBodyPlantBaseWrench, AtRestTheForceIsTheTotalWeight) {
  const Model nominal = loadUrdf(kLwr);
  PlantSettings settings;
  settings.model_errors.payload_mass = 0.8;
  settings.model_errors.payload_frame = "lwr_flange";
  settings.model_errors.payload_center = Eigen::Vector3d(0.0, 0.0, 0.05);
  RigidBodyPlant plant(nominal, settings);
  const Model& truth = plant.model();
  Data data(truth);
  double urdf_mass = 0.0;
  for (const double m : {1.210324544, 4.194815216, 4.299684774, 3.658530333, 2.384667355, 1.703556718, 0.4000713156,
                         0.6501439811})
    urdf_mass += m;  // models/lwr4plus.urdf, base link first
  test::RandomStates random(truth, 13);
  double worst = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = 0.8 * random.configuration();
    plant.reset(q, Eigen::VectorXd::Zero(7));
    const PlantReport& report = plant.step(gravityTorque(truth, data, q));
    ASSERT_EQ(report.status, PlantStatus::Ok);
    forwardKinematics(truth, data, q);
    Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();  // Σ m_k c_k
    for (int k = 0; k <= truth.nq(); ++k)
      first_moment += truth.link(k).inertia.mass * data.link_placement[static_cast<size_t>(k)].act(truth.link(k).inertia.com);
    Vector6d expected;
    expected << (urdf_mass + 0.8) * truth.gravity(), first_moment.cross(truth.gravity());
    worst = std::max(worst, relativeError(report.base_wrench, expected));
  }
  std::printf("base wrench at rest: largest relative disagreement with (m g; (sum m c) x g) %.3g\n", worst);
  EXPECT_LE(worst, kTolerance);
}

INSTANTIATE_TEST_SUITE_P(Arms, RigidBodyPlantBaseWrenchOnEachArm, ::testing::ValuesIn(test::arms()), test::ArmName());

}  // namespace
}  // namespace cfmpc
