// cfmpc's kinematics and dynamics against Orocos KDL, an implementation nobody here wrote, on the
// LWR (rooted at lwr_base_link and at world) and on the synthetic tests/models/test_chain.urdf.
// KDL's chain is built from the URDF by tests/reference/kdl_chain.cpp, independently of cfmpc's
// loader; KdlAdapter.* first checks that adapter against closed forms and the LWR's published
// flange positions, so a disagreement in AgainstKdl.* points at cfmpc.
//
// Tolerance: max |cfmpc − KDL| / max(1, max |KDL|) over the elements of each quantity (in SI units)
// must stay below 1e-9. Both sides evaluate the same exact recursions in double precision, so they
// differ only by rounding, about n ε |value| ≈ 1e-15 relative for these seven-link chains; 1e-9
// leaves six orders of margin and still fails on any modelling difference (a wrong sign, a missing
// parallel-axis term, an inertia tensor rotated the wrong way, a 1 µm offset). The measure is
// relative to the largest element, with a floor of 1, rather than per element, so that elements
// that vanish by symmetry do not turn rounding noise into huge relative errors.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "cfmpc/dynamics/base_wrench.hpp"
#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "reference/kdl_chain.hpp"
#include "support/finite_difference.hpp"
#include "support/random_states.hpp"

namespace cfmpc {
namespace {

using reference::kdlChainFromUrdfFile;
using reference::kdlChainFromUrdfString;
using reference::kdlMountedChainFromUrdfFile;
using reference::kdlMountedChainFromUrdfString;
using test::relativeError;

constexpr double kTolerance = 1e-9;
constexpr int kStates = 100;
constexpr unsigned kSeed = 20240611;
constexpr int kForcesPerState = 3;
const KDL::Vector kGravity(0.0, 0.0, -9.81);

KDL::JntArray toKdl(const Eigen::VectorXd& x) {
  KDL::JntArray out(static_cast<unsigned>(x.size()));
  out.data = x;
  return out;
}

KDL::Vector toKdl(const Eigen::Vector3d& x) { return KDL::Vector(x.x(), x.y(), x.z()); }

// [R p] of a pose, 3 x 4.
Eigen::Matrix<double, 3, 4> poseMatrix(const KDL::Frame& f) {
  Eigen::Matrix<double, 3, 4> out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out(i, j) = f.M(i, j);
    out(i, 3) = f.p(i);
  }
  return out;
}

Eigen::Matrix<double, 3, 4> poseMatrix(const Transform& t) {
  Eigen::Matrix<double, 3, 4> out;
  out << t.rotation, t.translation;
  return out;
}

Eigen::Matrix3d rotationMatrix(const KDL::Rotation& R) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = R(i, j);
  return out;
}

// Largest disagreement of one quantity over all states, reported once per test (one line on
// stdout, and as a test property in the XML output) so that it can be quoted.
class Worst {
 public:
  explicit Worst(std::string quantity) : quantity_(std::move(quantity)) {}

  void add(double error, int state, const std::string& where = "") {
    if (std::isnan(error_)) return;  // a NaN stays the worst
    if (!(error <= error_) || state_ < 0) error_ = error, state_ = state, where_ = where;
  }

  void check(const std::string& model) const {
    char value[32];
    std::snprintf(value, sizeof value, "%.3g", error_);
    ::testing::Test::RecordProperty("largest_relative_disagreement", value);
    std::cout << "[AgainstKdl] " << model << ", " << quantity_ << ": largest relative disagreement " << value
              << " (state " << state_ << (where_.empty() ? "" : ", " + where_) << ")\n";
    EXPECT_LE(error_, kTolerance) << quantity_ << " on " << model << " at state " << state_ << " " << where_;
  }

 private:
  std::string quantity_;
  double error_ = 0.0;
  int state_ = -1;
  std::string where_;
};

struct Case {
  std::string name;
  std::string urdf;
  std::string root;
  std::string tip;
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.name; }

struct State {
  Eigen::VectorXd q, v, a;
};

// Where a KDL segment (a URDF link) lives in cfmpc: a link, and the URDF link's frame in it
// (identity unless the URDF link was merged into its parent).
struct Location {
  int link = 0;
  Transform placement;
  int frame = -1;  // cfmpc frame index, or −1 if the URDF link is a moving link without a frame
};

class AgainstKdl : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const Case& c = GetParam();
    model_ = std::make_unique<Model>(loadUrdf(c.urdf, UrdfOptions{c.root, c.tip}));
    data_ = std::make_unique<Data>(*model_);
    chain_ = kdlChainFromUrdfFile(c.urdf, c.root, c.tip);
    ASSERT_TRUE(model_->gravity() == Eigen::Vector3d(kGravity.x(), kGravity.y(), kGravity.z()));

    // KDL keeps fixed joints as segments; its moving joints must be cfmpc's, in order.
    ASSERT_EQ(static_cast<int>(chain_.getNrOfJoints()), model_->nq());
    int k = 0;
    for (unsigned i = 0; i < chain_.getNrOfSegments(); ++i) {
      const KDL::Segment& segment = chain_.getSegment(i);
      if (segment.getJoint().getType() != KDL::Joint::None) {
        ++k;
        ASSERT_EQ(segment.getJoint().getName(), model_->joint(k).name) << "joint " << k;
      }
      locations_.push_back(locate(segment.getName()));
      // A segment is on the moving link of the last joint before it (link 0 before the first).
      ASSERT_EQ(locations_.back().link, k) << "segment " << segment.getName();
    }

    test::RandomStates random(*model_, kSeed);
    for (int s = 0; s < kStates; ++s) states_.push_back(State{random.configuration(), random.vector(), random.vector()});
  }

  Location locate(const std::string& urdf_link) const {
    Location location;
    if (model_->hasFrame(urdf_link)) {
      location.frame = model_->frameIndex(urdf_link);
      location.link = model_->frame(location.frame).link;
      location.placement = model_->frame(location.frame).placement;
    } else {
      location.link = model_->linkIndex(urdf_link);
    }
    return location;
  }

  std::string segmentName(unsigned i) const { return "segment " + chain_.getSegment(i).getName(); }

  std::unique_ptr<Model> model_;
  std::unique_ptr<Data> data_;
  KDL::Chain chain_;  // KDL's solvers keep a reference to it
  std::vector<Location> locations_;  // per KDL segment
  std::vector<State> states_;
};

// The pose of every segment (moving links, merged links, the tip) in the base frame.
TEST_P(AgainstKdl, ForwardKinematics) {
  KDL::ChainFkSolverPos_recursive fk(chain_);
  Worst worst("forward kinematics of every link frame");
  Worst worst_tip("forward kinematics of the tip frame");
  for (int s = 0; s < kStates; ++s) {
    forwardKinematics(*model_, *data_, states_[s].q);
    for (unsigned i = 0; i < chain_.getNrOfSegments(); ++i) {
      KDL::Frame expected;
      ASSERT_GE(fk.JntToCart(toKdl(states_[s].q), expected, static_cast<int>(i) + 1), 0);
      const Location& at = locations_[i];
      const Transform actual = data_->link_placement[static_cast<size_t>(at.link)] * at.placement;
      const double error = relativeError(poseMatrix(actual), poseMatrix(expected));
      worst.add(error, s, segmentName(i));
      if (i + 1 == chain_.getNrOfSegments()) worst_tip.add(error, s);
    }
  }
  worst.check(GetParam().name);
  worst_tip.check(GetParam().name);
}

// 6 x n world-aligned Jacobian of every cfmpc frame on the chain (the tip among them) against
// KDL's Jacobian of that segment, whose reference point is the segment origin, in base axes.
TEST_P(AgainstKdl, FrameJacobians) {
  KDL::ChainJntToJacSolver jacobian_solver(chain_);
  KDL::Jacobian expected(chain_.getNrOfJoints());
  Eigen::MatrixXd actual(6, model_->nv());
  Worst worst("frame Jacobians of every frame");
  Worst worst_tip("frame Jacobian of the tip");
  for (int s = 0; s < kStates; ++s) {
    forwardKinematics(*model_, *data_, states_[s].q);
    for (unsigned i = 0; i < chain_.getNrOfSegments(); ++i) {
      if (locations_[i].frame < 0) continue;
      ASSERT_GE(jacobian_solver.JntToJac(toKdl(states_[s].q), expected, static_cast<int>(i) + 1), 0);
      frameJacobian(*model_, *data_, locations_[i].frame, actual);
      const double error = relativeError(actual, expected.data);
      worst.add(error, s, segmentName(i));
      if (i + 1 == chain_.getNrOfSegments()) worst_tip.add(error, s);
    }
  }
  ASSERT_GE(locations_.back().frame, 0) << "the tip should be a frame";
  worst.check(GetParam().name);
  worst_tip.check(GetParam().name);
}

// 3 x n Jacobian of a random point fixed on every segment: KDL's segment Jacobian moved to the
// point (v_p = v_o + ω × (p − o)).
TEST_P(AgainstKdl, PointJacobians) {
  KDL::ChainFkSolverPos_recursive fk(chain_);
  KDL::ChainJntToJacSolver jacobian_solver(chain_);
  KDL::Jacobian expected(chain_.getNrOfJoints());
  Eigen::MatrixXd actual(3, model_->nv());
  test::RandomStates random(*model_, kSeed + 1);
  Worst worst("point Jacobians of a random point on every link");
  for (int s = 0; s < kStates; ++s) {
    forwardKinematics(*model_, *data_, states_[s].q);
    for (unsigned i = 0; i < chain_.getNrOfSegments(); ++i) {
      const Eigen::Vector3d point_in_segment = random.vector3(0.2);
      KDL::Frame segment_pose;
      ASSERT_GE(fk.JntToCart(toKdl(states_[s].q), segment_pose, static_cast<int>(i) + 1), 0);
      ASSERT_GE(jacobian_solver.JntToJac(toKdl(states_[s].q), expected, static_cast<int>(i) + 1), 0);
      expected.changeRefPoint(segment_pose.M * toKdl(point_in_segment));
      const Location& at = locations_[i];
      pointJacobian(*data_, at.link, at.placement.act(point_in_segment), actual);
      worst.add(relativeError(actual, expected.data.topRows(3)), s, segmentName(i));
    }
  }
  worst.check(GetParam().name);
}

TEST_P(AgainstKdl, MassMatrix) {
  KDL::ChainDynParam dynamics(chain_, kGravity);
  KDL::JntSpaceInertiaMatrix expected(chain_.getNrOfJoints());
  Worst worst("mass matrix M(q)");
  for (int s = 0; s < kStates; ++s) {
    ASSERT_GE(dynamics.JntToMass(toKdl(states_[s].q), expected), 0);
    worst.add(relativeError(crba(*model_, *data_, states_[s].q), expected.data), s);
  }
  worst.check(GetParam().name);
}

TEST_P(AgainstKdl, GravityTorque) {
  KDL::ChainDynParam dynamics(chain_, kGravity);
  KDL::JntArray expected(chain_.getNrOfJoints());
  Worst worst("gravity torque g(q)");
  for (int s = 0; s < kStates; ++s) {
    ASSERT_GE(dynamics.JntToGravity(toKdl(states_[s].q), expected), 0);
    worst.add(relativeError(gravityTorque(*model_, *data_, states_[s].q), expected.data), s);
  }
  worst.check(GetParam().name);
}

// C(q, v) v as the nonlinear effects without gravity.
TEST_P(AgainstKdl, CoriolisTorque) {
  KDL::ChainDynParam dynamics(chain_, kGravity);
  KDL::JntArray expected(chain_.getNrOfJoints());
  Worst worst("Coriolis and centrifugal torque C(q, v) v");
  for (int s = 0; s < kStates; ++s) {
    ASSERT_GE(dynamics.JntToCoriolis(toKdl(states_[s].q), toKdl(states_[s].v), expected), 0);
    const Eigen::VectorXd gravity = gravityTorque(*model_, *data_, states_[s].q);
    const Eigen::VectorXd coriolis = nonLinearEffects(*model_, *data_, states_[s].q, states_[s].v) - gravity;
    worst.add(relativeError(coriolis, expected.data), s);
  }
  worst.check(GetParam().name);
}

TEST_P(AgainstKdl, InverseDynamics) {
  KDL::ChainIdSolver_RNE rnea_solver(chain_, kGravity);
  const KDL::Wrenches no_wrenches(chain_.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray expected(chain_.getNrOfJoints());
  Worst worst("inverse dynamics τ(q, v, a)");
  for (int s = 0; s < kStates; ++s) {
    const State& x = states_[s];
    ASSERT_GE(rnea_solver.CartToJnt(toKdl(x.q), toKdl(x.v), toKdl(x.a), no_wrenches, expected), 0);
    worst.add(relativeError(rnea(*model_, *data_, x.q, x.v, x.a), expected.data), s);
  }
  worst.check(GetParam().name);
}

// Point forces λ (world frame) at random points of random links, one of them always on the tip
// segment (a merged link in both models). KDL takes, per segment, the wrench acting on it,
// expressed in the segment frame about the segment origin: (Rᵀ λ; p × Rᵀ λ) for a point p in the
// segment frame (sign and reference point checked by KdlAdapter.RevoluteJointClosedForm).
TEST_P(AgainstKdl, InverseDynamicsWithPointForces) {
  KDL::ChainIdSolver_RNE rnea_solver(chain_, kGravity);
  KDL::ChainFkSolverPos_recursive fk(chain_);
  KDL::JntArray expected(chain_.getNrOfJoints());
  test::RandomStates random(*model_, kSeed + 2);
  std::vector<unsigned> moving_segments;  // those on links 1..n, where a PointForce can act
  for (unsigned i = 0; i < chain_.getNrOfSegments(); ++i)
    if (locations_[i].link >= 1) moving_segments.push_back(i);
  std::uniform_int_distribution<size_t> pick(0, moving_segments.size() - 1);
  std::mt19937 rng(kSeed + 3);
  Worst worst("inverse dynamics with point forces τ(q, v, a, λ)");
  for (int s = 0; s < kStates; ++s) {
    const State& x = states_[s];
    KDL::Wrenches wrenches(chain_.getNrOfSegments(), KDL::Wrench::Zero());
    std::vector<PointForce> forces;
    for (int f = 0; f < kForcesPerState; ++f) {
      const unsigned i = f == 0 ? chain_.getNrOfSegments() - 1 : moving_segments[pick(rng)];
      const Eigen::Vector3d point_in_segment = random.vector3(0.2);
      const Eigen::Vector3d force = random.vector3(20.0);
      KDL::Frame segment_pose;
      ASSERT_GE(fk.JntToCart(toKdl(x.q), segment_pose, static_cast<int>(i) + 1), 0);
      const KDL::Vector force_in_segment = segment_pose.M.Inverse(toKdl(force));
      wrenches[i] += KDL::Wrench(force_in_segment, toKdl(point_in_segment) * force_in_segment);
      forces.push_back(PointForce{locations_[i].link, locations_[i].placement.act(point_in_segment), force});
    }
    ASSERT_GE(rnea_solver.CartToJnt(toKdl(x.q), toKdl(x.v), toKdl(x.a), wrenches, expected), 0);
    worst.add(relativeError(rnea(*model_, *data_, x.q, x.v, x.a, forces), expected.data), s);
  }
  worst.check(GetParam().name);
}

// The wrench the robot exerts on its mount (base_wrench.hpp) against KDL's inverse dynamics of the
// same chain on a six-joint mount (kdlMountedChainFromUrdfFile, checked by
// KdlAdapter.MountedChainAtRestClosedForm), whose mount torques at zero mount motion are the
// opposite wrench; under random point forces, after rnea at (q, v, a) and after forwardDynamics at
// a random τ (there at KDL's a = q̈). The root link's inertial is in both (cfmpc's link 0).
TEST_P(AgainstKdl, BaseWrench) {
  const Case& c = GetParam();
  const KDL::Chain mounted = kdlMountedChainFromUrdfFile(c.urdf, c.root, c.tip);
  constexpr unsigned kMount = 7;  // six mount joints and the root link's segment before the arm's
  ASSERT_EQ(mounted.getNrOfSegments(), chain_.getNrOfSegments() + kMount);
  KDL::ChainIdSolver_RNE rnea_solver(mounted, kGravity);
  KDL::ChainFkSolverPos_recursive fk(chain_);
  const unsigned nj = mounted.getNrOfJoints();
  KDL::JntArray q(nj), v(nj), a(nj), torque(nj);
  test::RandomStates random(*model_, kSeed + 4);
  std::mt19937 rng(kSeed + 5);
  std::uniform_int_distribution<unsigned> pick(0, chain_.getNrOfSegments() - 1);
  Worst worst_rnea("base wrench after rnea"), worst_forward("base wrench after forwardDynamics");
  for (int s = 0; s < kStates; ++s) {
    const State& x = states_[s];
    KDL::Wrenches wrenches(mounted.getNrOfSegments(), KDL::Wrench::Zero());
    std::vector<PointForce> forces;
    for (int f = 0; f < kForcesPerState; ++f) {
      unsigned i = pick(rng);
      while (locations_[i].link < 1) i = pick(rng);  // a PointForce acts on a moving link
      const Eigen::Vector3d point_in_segment = random.vector3(0.2);
      const Eigen::Vector3d force = random.vector3(20.0);
      KDL::Frame segment_pose;
      ASSERT_GE(fk.JntToCart(toKdl(x.q), segment_pose, static_cast<int>(i) + 1), 0);
      const KDL::Vector force_in_segment = segment_pose.M.Inverse(toKdl(force));
      wrenches[kMount + i] += KDL::Wrench(force_in_segment, toKdl(point_in_segment) * force_in_segment);
      forces.push_back(PointForce{locations_[i].link, locations_[i].placement.act(point_in_segment), force});
    }
    const auto expected = [&](const Eigen::VectorXd& acceleration) {
      SetToZero(q), SetToZero(v), SetToZero(a);
      q.data.tail(model_->nq()) = x.q;
      v.data.tail(model_->nv()) = x.v;
      a.data.tail(model_->nv()) = acceleration;
      EXPECT_GE(rnea_solver.CartToJnt(q, v, a, wrenches, torque), 0);
      return Vector6d(-torque.data.head<6>());
    };
    rnea(*model_, *data_, x.q, x.v, x.a, forces);
    worst_rnea.add(relativeError(baseWrench(*model_, *data_), expected(x.a)), s);
    const Eigen::VectorXd tau = random.vector(20.0);
    ASSERT_TRUE(forwardDynamics(*model_, *data_, x.q, x.v, tau, forces));
    const Vector6d actual = baseWrenchAfterForwardDynamics(*model_, *data_);
    worst_forward.add(relativeError(actual, expected(data_->ddq)), s);
  }
  worst_rnea.check(c.name);
  worst_forward.check(c.name);
}

INSTANTIATE_TEST_SUITE_P(
    Models, AgainstKdl,
    ::testing::Values(Case{"lwr4plus", CFMPC_MODEL_DIR "/lwr4plus.urdf", "lwr_base_link", "lwr_flange"},
                      Case{"lwr4plus_from_world", CFMPC_MODEL_DIR "/lwr4plus.urdf", "world", "lwr_flange"},
                      Case{"iiwa14", CFMPC_MODEL_DIR "/iiwa14.urdf", "world", "iiwa_flange"},
                      Case{"test_chain", CFMPC_TEST_MODEL_DIR "/test_chain.urdf", "base_link", "tool_tip"}),
    [](const ::testing::TestParamInfo<Case>& param_info) { return param_info.param.name; });

// ---- The reference adapter itself -------------------------------------------------------------

// One body on one joint, whose dynamics are closed forms. The joint origin has an rpy, the axis is
// oblique and the inertial has its own rpy and a full tensor, so every convention of the adapter
// enters (KDL::Joint's origin and axis frame, Segment's f_tip, the inertia rotation and KDL's
// RotationalInertia argument order, the sign and reference point of f_ext).
std::string oneJointUrdf(const std::string& type) {
  return R"(<robot name="one_joint">
  <link name="base"/>
  <joint name="joint" type=")" + type + R"(">
    <origin xyz="0.1 -0.2 0.5" rpy="0.3 -0.5 0.8"/>
    <parent link="base"/>
    <child link="body"/>
    <axis xyz="0.36 0.48 0.8"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <link name="body">
    <inertial>
      <origin xyz="0.3 0.1 -0.2" rpy="-0.4 0.7 0.2"/>
      <mass value="1.5"/>
      <inertia ixx="0.03" ixy="0.004" ixz="-0.003" iyy="0.02" iyz="0.002" izz="0.025"/>
    </inertial>
  </link>
</robot>)";
}

struct OneJoint {
  // All in the base frame at q = 0 (the base frame is the world frame).
  Eigen::Matrix3d R0 = (Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitY()) *
                        Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())).toRotationMatrix();  // joint origin
  Eigen::Vector3d axis = R0 * Eigen::Vector3d(0.36, 0.48, 0.8);
  Eigen::Vector3d com_offset = R0 * Eigen::Vector3d(0.3, 0.1, -0.2);  // from the joint origin
  Eigen::Matrix3d inertia_about_com = [this] {
    const Eigen::Matrix3d Ri = (Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitX())).toRotationMatrix();
    Eigen::Matrix3d I;
    I << 0.03, 0.004, -0.003, 0.004, 0.02, 0.002, -0.003, 0.002, 0.025;
    return Eigen::Matrix3d(R0 * Ri * I * Ri.transpose() * R0.transpose());
  }();
  double mass = 1.5;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
};

KDL::JntArray scalar(double x) {
  KDL::JntArray out(1);
  out(0) = x;
  return out;
}

// Rotation about a fixed axis through the joint origin: M = uᵀ I_c u + m |u × c|² for every q, no
// Coriolis term, g(q) = −u · (c(q) × m g), and a force λ at r(q) (from the joint origin) adds
// −u · (r × λ).
TEST(KdlAdapter, RevoluteJointClosedForm) {
  const OneJoint body;
  const KDL::Chain chain = kdlChainFromUrdfString(oneJointUrdf("revolute"), "base", "body");
  ASSERT_EQ(chain.getNrOfJoints(), 1u);
  KDL::ChainDynParam dynamics(chain, toKdl(body.gravity));
  KDL::ChainIdSolver_RNE rnea_solver(chain, toKdl(body.gravity));
  KDL::ChainFkSolverPos_recursive fk(chain);
  const Eigen::Vector3d& u = body.axis;
  const double mass_matrix = u.dot(body.inertia_about_com * u) + body.mass * u.cross(body.com_offset).squaredNorm();
  const Eigen::Vector3d point_in_body(-0.1, 0.25, 0.4);
  const Eigen::Vector3d force(3.0, -7.0, 5.0);
  for (const double q : {-2.0, -0.3, 0.0, 1.1, 2.7}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(q, u).toRotationMatrix() * body.R0;  // body frame
    const Eigen::Vector3d com = R * body.R0.transpose() * body.com_offset;
    const double gravity_torque = -u.dot(com.cross(body.mass * body.gravity));
    const double force_torque = -u.dot((R * point_in_body).cross(force));
    const double v = 0.7, a = -1.3;

    KDL::Frame pose;
    ASSERT_GE(fk.JntToCart(scalar(q), pose), 0);
    EXPECT_LE((rotationMatrix(pose.M) - R).cwiseAbs().maxCoeff(), 1e-14) << "q = " << q;
    EXPECT_NEAR((Eigen::Vector3d(pose.p.x(), pose.p.y(), pose.p.z()) - Eigen::Vector3d(0.1, -0.2, 0.5)).norm(), 0.0, 1e-15);

    KDL::JntSpaceInertiaMatrix M(1);
    KDL::JntArray tau(1);
    ASSERT_GE(dynamics.JntToMass(scalar(q), M), 0);
    EXPECT_NEAR(M(0, 0), mass_matrix, 1e-14) << "q = " << q;
    ASSERT_GE(dynamics.JntToGravity(scalar(q), tau), 0);
    EXPECT_NEAR(tau(0), gravity_torque, 1e-13) << "q = " << q;
    ASSERT_GE(dynamics.JntToCoriolis(scalar(q), scalar(v), tau), 0);
    EXPECT_NEAR(tau(0), 0.0, 1e-14) << "q = " << q;

    const KDL::Vector force_in_body = pose.M.Inverse(toKdl(force));
    const KDL::Wrenches wrenches{KDL::Wrench(force_in_body, toKdl(point_in_body) * force_in_body)};
    ASSERT_GE(rnea_solver.CartToJnt(scalar(q), scalar(v), scalar(a), wrenches, tau), 0);
    EXPECT_NEAR(tau(0), mass_matrix * a + gravity_torque + force_torque, 1e-13) << "q = " << q;
  }
}

// Sliding along a fixed axis: M = m, g = −m u · g, a force λ adds −u · λ, and the body keeps the
// joint origin's orientation.
TEST(KdlAdapter, PrismaticJointClosedForm) {
  const OneJoint body;
  const KDL::Chain chain = kdlChainFromUrdfString(oneJointUrdf("prismatic"), "base", "body");
  ASSERT_EQ(chain.getNrOfJoints(), 1u);
  KDL::ChainDynParam dynamics(chain, toKdl(body.gravity));
  KDL::ChainIdSolver_RNE rnea_solver(chain, toKdl(body.gravity));
  KDL::ChainFkSolverPos_recursive fk(chain);
  const Eigen::Vector3d& u = body.axis;
  const Eigen::Vector3d force(3.0, -7.0, 5.0);
  for (const double q : {-0.4, 0.0, 0.25}) {
    const double v = 0.7, a = -1.3;
    KDL::Frame pose;
    ASSERT_GE(fk.JntToCart(scalar(q), pose), 0);
    EXPECT_LE((rotationMatrix(pose.M) - body.R0).cwiseAbs().maxCoeff(), 1e-15);
    const Eigen::Vector3d origin = Eigen::Vector3d(0.1, -0.2, 0.5) + q * u;
    EXPECT_NEAR((Eigen::Vector3d(pose.p.x(), pose.p.y(), pose.p.z()) - origin).norm(), 0.0, 1e-15);

    KDL::JntSpaceInertiaMatrix M(1);
    ASSERT_GE(dynamics.JntToMass(scalar(q), M), 0);
    EXPECT_NEAR(M(0, 0), body.mass, 1e-14);
    const KDL::Vector force_in_body = pose.M.Inverse(toKdl(force));
    const KDL::Wrenches wrenches{KDL::Wrench(force_in_body, KDL::Vector(-0.1, 0.25, 0.4) * force_in_body)};
    KDL::JntArray tau(1);
    ASSERT_GE(rnea_solver.CartToJnt(scalar(q), scalar(v), scalar(a), wrenches, tau), 0);
    EXPECT_NEAR(tau(0), body.mass * a - body.mass * u.dot(body.gravity) - u.dot(force), 1e-13);
  }
}

// The mount adapter on the one-joint body with a root inertial added, at rest at several q: the mount
// holds the robot up against gravity and the force λ at the body's point r, so its joints carry
// (f; n) = −(Σ m g + λ; Σ c × m g + r × λ), about the root origin in the root frame, in the order
// TransX, TransY, TransZ, RotX, RotY, RotZ. (In motion the momentum rate adds to it:
// AgainstKdl.BaseWrench checks that against cfmpc.)
TEST(KdlAdapter, MountedChainAtRestClosedForm) {
  const OneJoint body;
  std::string urdf = oneJointUrdf("revolute");
  const std::string base_link = R"(<link name="base"/>)";
  const Eigen::Vector3d root_com(0.02, -0.03, 0.04);
  const double root_mass = 0.7;
  urdf.replace(urdf.find(base_link), base_link.size(),
               R"(<link name="base"><inertial><origin xyz="0.02 -0.03 0.04" rpy="0.1 0.2 0.3"/><mass value="0.7"/>)"
               R"(<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>)");
  const KDL::Chain chain = kdlMountedChainFromUrdfString(urdf, "base", "body");
  ASSERT_EQ(chain.getNrOfJoints(), 7u);
  KDL::ChainIdSolver_RNE rnea_solver(chain, toKdl(body.gravity));
  const Eigen::Vector3d point_in_body(-0.1, 0.25, 0.4);
  const Eigen::Vector3d force(3.0, -7.0, 5.0);
  const Eigen::Vector3d joint_origin(0.1, -0.2, 0.5);
  for (const double angle : {-2.0, -0.3, 0.0, 1.1, 2.7}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, body.axis).toRotationMatrix() * body.R0;  // body frame
    const Eigen::Vector3d com = joint_origin + R * body.R0.transpose() * body.com_offset;
    const Eigen::Vector3d point = joint_origin + R * point_in_body;
    Vector6d expected;
    expected.head<3>() = -(root_mass + body.mass) * body.gravity - force;
    expected.tail<3>() = -(root_com.cross(root_mass * body.gravity) + com.cross(body.mass * body.gravity) + point.cross(force));

    KDL::JntArray q(7), zero(7), torque(7);
    q(6) = angle;
    const Eigen::Vector3d force_in_body = R.transpose() * force;
    KDL::Wrenches wrenches(chain.getNrOfSegments(), KDL::Wrench::Zero());
    wrenches.back() = KDL::Wrench(toKdl(force_in_body), toKdl(point_in_body) * toKdl(force_in_body));
    ASSERT_GE(rnea_solver.CartToJnt(q, zero, zero, wrenches, torque), 0);
    EXPECT_LE((torque.data.head<6>() - expected).cwiseAbs().maxCoeff(), 1e-13) << "q = " << angle;
  }
}

// lwr4plus.md §1: the flange at (0, 0, 1.1785) for q = 0 and at (−0.868, 0, 0.3105) for q2 = +90°,
// both from KDL through the adapter and from cfmpc.
TEST(KdlAdapter, LwrFlangeAtPublishedPositions) {
  const std::string urdf = CFMPC_MODEL_DIR "/lwr4plus.urdf";
  const KDL::Chain chain = kdlChainFromUrdfFile(urdf, "lwr_base_link", "lwr_flange");
  ASSERT_EQ(chain.getNrOfJoints(), 7u);
  KDL::ChainFkSolverPos_recursive fk(chain);
  const Model model = loadUrdf(urdf, UrdfOptions{"lwr_base_link", "lwr_flange"});
  Data data(model);

  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  const std::vector<std::pair<double, Eigen::Vector3d>> cases{{0.0, Eigen::Vector3d(0.0, 0.0, 1.1785)},
                                                              {M_PI / 2, Eigen::Vector3d(-0.868, 0.0, 0.3105)}};
  for (const auto& [q2, flange] : cases) {
    q(1) = q2;
    KDL::Frame pose;
    ASSERT_GE(fk.JntToCart(toKdl(q), pose), 0);
    EXPECT_NEAR((Eigen::Vector3d(pose.p.x(), pose.p.y(), pose.p.z()) - flange).norm(), 0.0, 1e-12) << "q2 = " << q2;
    forwardKinematics(model, data, q);
    EXPECT_NEAR((framePlacement(model, data, model.frameIndex("lwr_flange")).translation - flange).norm(), 0.0, 1e-12)
        << "q2 = " << q2;
  }
}

}  // namespace
}  // namespace cfmpc
