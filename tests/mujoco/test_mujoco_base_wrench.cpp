// The MuJoCo plant's base wrench (PlantReport::base_wrench, from MuJoCo's mj_rnePostConstraint)
// against cfmpc's Newton–Euler (baseWrench after rnea, itself checked against KDL in
// test_against_kdl.cpp) on MuJoCo's own data: each sub-step is replayed on a copy of the plant's
// mjData, whose forward pass gives the q, v and q̈ the plant integrates and the contact forces MuJoCo
// applies, which enter cfmpc's RNEA as point forces. In free motion with every joint model error,
// against a pad with friction, one sub-step and the mean of a period's ten; at rest, the closed form.
//
// The models are made equal: cfmpc's link inertias are rebuilt from MuJoCo's bodies (so the mass
// error the plant applied to them is in both), whose rotational inertias went through a
// diagonalization on load (off the URDF's by up to 2.7e-7 relative, test_against_mujoco.cpp; with
// the URDF's, the pad case below agrees to 1e-8 only). Masses and centres of mass are the URDF's in
// both. What still differs is the joint model: MuJoCo's armature (a joint-space inertia, without a
// body), damping, friction loss and limit constraints act between links or on q̈ alone, so given
// MuJoCo's q̈ none of them is in the wrench the robot's bodies exert on the mount, and cfmpc's rigid
// bodies need none of them. (A real rotor's momentum would be in a real sensor's reading; neither
// model has it.)
//
// Tolerance, as max |plant − cfmpc| / max(1, max |cfmpc|): 1e-9, where both are exact evaluations
// of the same balance in double precision: what is left is rounding (and MuJoCo's own contact
// forces, read back by mj_contactForce, exactly the ones its solver applied).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "cfmpc/dynamics/base_wrench.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mujoco/mujoco_plant.hpp"
#include "support/arms.hpp"
#include "support/finite_difference.hpp"

namespace cfmpc {
namespace {

using test::Arm;
using test::relativeError;

const Eigen::VectorXd kPose = (Eigen::VectorXd(7) << 0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0).finished();
constexpr double kTolerance = 1e-9;
constexpr int kStates = 20;

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjData = std::unique_ptr<mjData, DataDeleter>;

// A moving body's inertia in its frame, from MuJoCo's principal form.
Inertia bodyInertia(const mjModel* m, int body) {
  const Eigen::Quaterniond q(m->body_iquat[4 * body], m->body_iquat[4 * body + 1], m->body_iquat[4 * body + 2],
                             m->body_iquat[4 * body + 3]);
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  const Eigen::Vector3d principal(m->body_inertia[3 * body], m->body_inertia[3 * body + 1], m->body_inertia[3 * body + 2]);
  return Inertia{m->body_mass[body], Eigen::Vector3d(m->body_ipos[3 * body], m->body_ipos[3 * body + 1], m->body_ipos[3 * body + 2]),
                 R * principal.asDiagonal() * R.transpose()};
}

// cfmpc's Newton–Euler on the plant's robot as MuJoCo holds it, at the state of an mjData after a
// forward pass.
class NewtonEulerOfMujoco {
 public:
  explicit NewtonEulerOfMujoco(const MujocoPlant& plant) : plant_(plant), model_(plant.model()), data_(model_) {
    const mjModel* m = plant.mujocoModel();
    for (int k = 1; k <= model_.nq(); ++k) model_ = model_.withLinkInertia(k, bodyInertia(m, plant.bodyOfLink(k)));
    link_of_body_.assign(static_cast<size_t>(m->nbody), 0);
    for (int k = 1; k <= model_.nq(); ++k) link_of_body_[static_cast<size_t>(plant.bodyOfLink(k))] = k;
    // The bodies MuJoCo keeps that cfmpc merges: massless here (the flange), or the base, whose mass
    // and centre of mass are cfmpc's link 0.
    const int root = m->body_rootid[plant.bodyOfLink(1)];
    EXPECT_EQ(m->body_mass[root], model_.link(0).inertia.mass);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(m->body_ipos[3 * root + i], model_.link(0).inertia.com(i));
    for (int b = 1; b < m->nbody; ++b)
      if (b != root && link_of_body_[static_cast<size_t>(b)] == 0 && m->body_rootid[b] == root) EXPECT_EQ(m->body_mass[b], 0.0);
    for (int k = 1; k <= model_.nq(); ++k) {
      const int j = mj_name2id(m, mjOBJ_JOINT, model_.joint(k).name.c_str());
      qpos_.push_back(m->jnt_qposadr[j]);
      dof_.push_back(m->jnt_dofadr[j]);
    }
  }

  // Also counts the contact forces on the robot, and their largest magnitude and tangential part.
  Vector6d operator()(const mjData* d) {
    const mjModel* m = plant_.mujocoModel();
    const int n = model_.nq();
    Eigen::VectorXd q(n), v(n), a(n);
    for (int i = 0; i < n; ++i) {
      q(i) = d->qpos[qpos_[static_cast<size_t>(i)]];
      v(i) = d->qvel[dof_[static_cast<size_t>(i)]];
      a(i) = d->qacc[dof_[static_cast<size_t>(i)]];
    }
    forces_.clear();
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.efc_address < 0) continue;
      mjtNum local[6];
      mj_contactForce(m, d, i, local);
      // local: geom1's force on geom2 in the contact frame, whose rows are the normal and tangents.
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> frame(c.frame);
      const Eigen::Vector3d force12 = frame.transpose() * Eigen::Vector3d(local[0], local[1], local[2]);
      EXPECT_EQ(Eigen::Vector3d(local[3], local[4], local[5]).norm(), 0.0) << "a contact torque (condim > 3)";
      const Eigen::Vector3d point(c.pos[0], c.pos[1], c.pos[2]);
      for (const auto& [geom, sign] : {std::pair<int, double>{c.geom1, -1.0}, std::pair<int, double>{c.geom2, 1.0}}) {
        const int body = m->geom_bodyid[geom], link = link_of_body_[static_cast<size_t>(body)];
        if (link < 1) continue;
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * body);
        const Eigen::Vector3d origin(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
        forces_.push_back(PointForce{link, R.transpose() * (point - origin), sign * force12});
        largest_contact = std::max(largest_contact, force12.norm());
        largest_friction = std::max(largest_friction, std::hypot(local[1], local[2]));
      }
    }
    contacts += static_cast<int>(forces_.size());
    rnea(model_, data_, q, v, a, PointForces(forces_.data(), forces_.size()));
    return baseWrench(model_, data_);
  }

  const Model& model() const { return model_; }
  int contacts = 0;
  double largest_contact = 0.0;   // [N]
  double largest_friction = 0.0;  // [N]

 private:
  const MujocoPlant& plant_;
  Model model_;  // the plant's, with MuJoCo's inertias
  Data data_;
  std::vector<int> link_of_body_, qpos_, dof_;
  std::vector<PointForce> forces_;
};

struct Comparison {
  double worst = 0.0;           // the largest relative disagreement with cfmpc
  double worst_replay = 0.0;    // max |v| difference between the replay and the plant (0: the same steps)
};

// One period of the plant under `command` from its current state, replayed sub-step by sub-step on
// a copy of its data: the mean of cfmpc's readings at each sub-step's forward pass against the
// plant's report.
void comparePeriod(MujocoPlant& plant, NewtonEulerOfMujoco& expected, const Eigen::VectorXd& command, Comparison& c) {
  const mjModel* m = plant.mujocoModel();
  const MjData replay(mj_makeData(m)), probe(mj_makeData(m));
  mj_copyData(replay.get(), m, plant.mujocoData());
  const PlantStep& step = plant.step(command);
  ASSERT_EQ(step.status, PlantStatus::Ok);
  const int sub_steps = plant.settings().plant.sub_steps;
  Vector6d mean = Vector6d::Zero();
  for (int s = 0; s < sub_steps; ++s) {
    for (int i = 0; i < plant.model().nv(); ++i)
      replay->qfrc_applied[m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, plant.model().joint(i + 1).name.c_str())]] =
          step.report->applied_torque(i);
    mj_copyData(probe.get(), m, replay.get());
    mj_forward(m, probe.get());
    mean += expected(probe.get()) / static_cast<double>(sub_steps);
    mj_step(m, replay.get());
  }
  for (int i = 0; i < m->nv; ++i) c.worst_replay = std::max(c.worst_replay, std::abs(replay->qvel[i] - plant.mujocoData()->qvel[i]));
  c.worst = std::max(c.worst, relativeError(step.report->base_wrench, mean));
}

MujocoPlantSettings withJointErrors(int sub_steps) {
  MujocoPlantSettings settings;
  settings.plant.sub_steps = sub_steps;
  settings.plant.model_errors.joint_damping = (Eigen::VectorXd(7) << 4.0, 4.0, 2.0, 2.0, 1.0, 1.0, 0.5).finished();
  settings.plant.model_errors.armature = (Eigen::VectorXd(7) << 0.4, 0.4, 0.2, 0.2, 0.1, 0.1, 0.05).finished();
  settings.plant.model_errors.friction_loss = (Eigen::VectorXd(7) << 1.5, 1.5, 1.0, 1.0, 0.5, 0.5, 0.3).finished();
  settings.plant.model_errors.mass_scale = 1.05;
  return settings;
}

// Free motion from states near kPose moving at up to 1.5 rad/s per joint, under g(q) plus up to
// 20 N m, with damping, armature, friction loss and a mass error: one sub-step, then ten.
// On each arm (tests/support/arms.hpp), as are the two tests below.
class MujocoBaseWrenchOnEachArm : public ::testing::TestWithParam<Arm> {};

TEST_P(MujocoBaseWrenchOnEachArm, FreeMotionIsCfmpcsNewtonEulerOnMujocosData) {
  for (const int sub_steps : {1, 10}) {
    MujocoPlant plant(*GetParam().model(), GetParam().urdf, Environment(), {}, withJointErrors(sub_steps));
    NewtonEulerOfMujoco expected(plant);
    Data data(expected.model());
    std::mt19937 random(3);
    std::uniform_real_distribution<double> offset(-0.4, 0.4), speed(-1.5, 1.5), torque(-20.0, 20.0);
    Comparison c;
    for (int s = 0; s < kStates; ++s) {
      Eigen::VectorXd q0 = GetParam().carried(kPose), v0(7);
      for (int i = 0; i < 7; ++i) q0(i) += offset(random), v0(i) = speed(random);
      Eigen::VectorXd command = gravityTorque(expected.model(), data, q0);
      for (int i = 0; i < 7; ++i) command(i) += torque(random);
      plant.reset(q0, v0);
      comparePeriod(plant, expected, command, c);
    }
    std::printf("MuJoCo base wrench, free motion, %d sub-step(s): largest relative disagreement with cfmpc %.3g\n", sub_steps,
                c.worst);
    EXPECT_EQ(expected.contacts, 0);
    EXPECT_EQ(c.worst_replay, 0.0) << "the replay is not the plant's steps";
    EXPECT_LE(c.worst, kTolerance) << sub_steps << " sub-step(s)";
  }
}

// Link 6's sphere pressed 2 mm into a pad with friction (μ = 1) while the arm moves over it: the
// contact forces MuJoCo's solver applies, normal and tangential, enter as the point forces they are.
TEST_P(MujocoBaseWrenchOnEachArm, AgainstAPadWithFrictionIsCfmpcsNewtonEulerWithTheContactForces) {
  const Model& model = *GetParam().model();
  Data data(model);
  Eigen::VectorXd q(7);
  q << 0.0, 0.6, 0.0, -1.2, 0.0, -1.8, 0.0;  // the wrist lowest, as in MujocoPlantContact
  q = GetParam().carried(q);
  forwardKinematics(model, data, q);
  const double radius = model.link(6).collision_shapes.at(0).radius;
  const Eigen::Vector3d lowest = data.link_placement[6].translation - Eigen::Vector3d(0, 0, radius);
  ContactMaterial pad;
  pad.stiffness = 1e4;
  pad.damping = 2.0 * std::sqrt(1e4 * 2.0);
  pad.friction_coefficient = 1.0;
  Environment environment;
  environment.add(Obstacle::box("pad", lowest + Eigen::Vector3d(0, 0, 0.002 - 0.03), Eigen::Matrix3d::Identity(),
                                Eigen::Vector3d::Constant(0.03), pad));
  for (const int sub_steps : {1, 10}) {
    MujocoPlantSettings settings;
    settings.plant.sub_steps = sub_steps;
    MujocoPlant plant(model, GetParam().urdf, environment, {}, settings);
    NewtonEulerOfMujoco expected(plant);
    std::mt19937 random(4);
    std::uniform_real_distribution<double> speed(-0.3, 0.3), torque(-5.0, 5.0);
    Comparison c;
    for (int s = 0; s < kStates; ++s) {
      Eigen::VectorXd v0(7), command = gravityTorque(model, data, q);
      for (int i = 0; i < 7; ++i) v0(i) = speed(random), command(i) += torque(random);
      plant.reset(q, v0);
      comparePeriod(plant, expected, command, c);
    }
    std::printf("MuJoCo base wrench against a pad, %d sub-step(s): largest relative disagreement with cfmpc %.3g "
                "(%d contact forces, up to %.1f N, %.2f N of it friction)\n", sub_steps, c.worst, expected.contacts,
                expected.largest_contact, expected.largest_friction);
    EXPECT_GE(expected.contacts, kStates * sub_steps) << "the sphere touches the pad at every sub-step";
    EXPECT_GT(expected.largest_contact, 10.0);
    EXPECT_GT(expected.largest_friction, 1.0);
    EXPECT_EQ(c.worst_replay, 0.0) << "the replay is not the plant's steps";
    EXPECT_LE(c.worst, kTolerance) << sub_steps << " sub-step(s)";
  }
}

// At rest under MuJoCo's own g(q): the robot presses on its mount with its whole weight (the base
// body's 1.21 kg included, on the LWR) at its centre of mass, MuJoCo's subtree centre of mass.
TEST_P(MujocoBaseWrenchOnEachArm, AtRestTheForceIsTheTotalWeight) {
  const Model& model = *GetParam().model();
  MujocoPlant plant(model, GetParam().urdf, Environment());
  const mjModel* m = plant.mujocoModel();
  const int root = m->body_rootid[plant.bodyOfLink(1)];
  double urdf_mass = 0.0;
  for (int k = 0; k <= model.nq(); ++k) urdf_mass += model.link(k).inertia.mass;
  EXPECT_NEAR(m->body_subtreemass[root], urdf_mass, 1e-12);
  std::mt19937 random(5);
  std::uniform_real_distribution<double> offset(-0.4, 0.4);
  double worst = 0.0;
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd q = GetParam().carried(kPose);
    for (int i = 0; i < 7; ++i) q(i) += offset(random);
    plant.reset(q, Eigen::VectorXd::Zero(7));
    const Eigen::VectorXd gravity = Eigen::Map<const Eigen::VectorXd>(plant.mujocoData()->qfrc_bias, 7);
    const Eigen::Vector3d center = Eigen::Map<const Eigen::Vector3d>(plant.mujocoData()->subtree_com + 3 * root);
    const PlantStep& step = plant.step(gravity);
    ASSERT_EQ(step.status, PlantStatus::Ok);
    Vector6d expected;
    expected << urdf_mass * model.gravity(), (urdf_mass * center).cross(model.gravity());
    worst = std::max(worst, relativeError(step.report->base_wrench, expected));
  }
  std::printf("MuJoCo base wrench at rest: largest relative disagreement with (m g; m c x g) %.3g\n", worst);
  EXPECT_LE(worst, kTolerance);
}

INSTANTIATE_TEST_SUITE_P(Arms, MujocoBaseWrenchOnEachArm, ::testing::ValuesIn(test::arms()), test::ArmName());

}  // namespace
}  // namespace cfmpc
