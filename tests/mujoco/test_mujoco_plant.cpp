// The MuJoCo plant against cfmpc's model (MuJoCo reads the URDF with its own parser): the pose of
// every link and of the flange, and g(q), at random configurations; the model errors as MuJoCo
// applies them against withMassErrors; a resting contact's force (its sign, its point) and the
// stiffness MuJoCo's contact gives quasi-statically against the material's (mujocoContactParameters);
// and the plant's handling of bad commands and settings. On each arm (tests/support/arms.hpp).
//
// Tolerances: 1e-9 for poses and g(q), which depend on the joint placements, masses and centres of
// mass that MuJoCo keeps exactly (its rotational inertias are not: test_against_mujoco.cpp). 1 % for
// the quasi-static stiffness, which is exact in MuJoCo's constraint model at rest: what is left is
// the settling of a damped arm in the time given.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mujoco/mujoco_plant.hpp"
#include "support/arms.hpp"
#include "support/finite_difference.hpp"
#include "support/random_states.hpp"

namespace cfmpc {
namespace {

using test::Arm;
using test::relativeError;

constexpr int kStates = 50;

Eigen::Vector3d bodyPosition(const mjData* d, int body) { return {d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]}; }
Eigen::Matrix3d bodyRotation(const mjData* d, int body) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
}
Eigen::VectorXd gravityOf(const MujocoPlant& plant) {
  // After reset with v = 0 MuJoCo's bias force is g(q) (joints in cfmpc's order: checked by the plant).
  return Eigen::Map<const Eigen::VectorXd>(plant.mujocoData()->qfrc_bias, plant.model().nv());
}

class MujocoPlantImport : public ::testing::TestWithParam<Arm> {
 protected:
  const std::string kUrdf = GetParam().urdf;
  const Model& model_ = *GetParam().model();
  Data data_{model_};
};

TEST_P(MujocoPlantImport, LinkAndFlangePosesAgreeWithCfmpc) {
  MujocoPlant plant(model_, kUrdf, Environment());
  const std::string& flange_name = GetParam().end_effector_frame;
  const int flange_frame = model_.frameIndex(flange_name);
  const int flange_body = mj_name2id(plant.mujocoModel(), mjOBJ_BODY, flange_name.c_str());
  ASSERT_GE(flange_body, 0);
  test::RandomStates random(model_, 7);
  double position_error = 0.0, rotation_error = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = random.configuration();
    plant.reset(q, Eigen::VectorXd::Zero(model_.nv()));
    forwardKinematics(model_, data_, q);
    for (int k = 1; k <= model_.nq(); ++k) {
      const Transform& link = data_.link_placement[static_cast<size_t>(k)];
      position_error = std::max(position_error, (bodyPosition(plant.mujocoData(), plant.bodyOfLink(k)) - link.translation).norm());
      rotation_error = std::max(rotation_error, (bodyRotation(plant.mujocoData(), plant.bodyOfLink(k)) - link.rotation).cwiseAbs().maxCoeff());
    }
    const Transform flange = framePlacement(model_, data_, flange_frame);
    position_error = std::max(position_error, (bodyPosition(plant.mujocoData(), flange_body) - flange.translation).norm());
    rotation_error = std::max(rotation_error, (bodyRotation(plant.mujocoData(), flange_body) - flange.rotation).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(position_error, 1e-9);
  EXPECT_LE(rotation_error, 1e-9);
}

TEST_P(MujocoPlantImport, GravityTorqueAgreesWithCfmpc) {
  MujocoPlant plant(model_, kUrdf, Environment());
  test::RandomStates random(model_, 8);
  double error = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = random.configuration();
    plant.reset(q, Eigen::VectorXd::Zero(model_.nv()));
    error = std::max(error, relativeError(gravityOf(plant), gravityTorque(model_, data_, q)));
  }
  EXPECT_LE(error, 1e-9);
}

// The plant's mass errors, applied by MuJoCo to its bodies, against the same errors applied by
// withMassErrors to cfmpc's model: two implementations of one change.
TEST_P(MujocoPlantImport, MassErrorsAgreeWithWithMassErrors) {
  MujocoPlantSettings settings;
  settings.plant.model_errors.mass_scale = 1.05;
  settings.plant.model_errors.payload_mass = 0.8;
  settings.plant.model_errors.payload_frame = GetParam().end_effector_frame;
  settings.plant.model_errors.payload_center = Eigen::Vector3d(0.02, -0.01, 0.05);
  MujocoPlant plant(model_, kUrdf, Environment(), {}, settings);
  const Model truth = withMassErrors(model_, settings.plant.model_errors);
  Data truth_data(truth);
  test::RandomStates random(model_, 9);
  double error = 0.0, change = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = random.configuration();
    plant.reset(q, Eigen::VectorXd::Zero(model_.nv()));
    const Eigen::VectorXd expected = gravityTorque(truth, truth_data, q);
    error = std::max(error, relativeError(gravityOf(plant), expected));
    change = std::max(change, relativeError(gravityTorque(model_, data_, q), expected));
  }
  EXPECT_LE(error, 1e-9);
  EXPECT_GT(change, 1e-2);  // the errors are large enough to be seen
}

TEST_P(MujocoPlantImport, JointErrorsReachMujoco) {
  MujocoPlantSettings settings;
  settings.plant.model_errors.joint_damping = Eigen::VectorXd::LinSpaced(7, 0.1, 0.7);
  settings.plant.model_errors.armature = Eigen::VectorXd::Constant(7, 0.05);
  settings.plant.model_errors.friction_loss = Eigen::VectorXd::Constant(7, 0.5);
  MujocoPlant plant(model_, kUrdf, Environment(), {}, settings);
  const mjModel* m = plant.mujocoModel();
  for (int k = 1; k <= model_.nq(); ++k) {
    const int dof = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, model_.joint(k).name.c_str())];
    EXPECT_EQ(m->dof_damping[dof], settings.plant.model_errors.joint_damping(k - 1));
    EXPECT_EQ(m->dof_armature[dof], 0.05);
    EXPECT_EQ(m->dof_frictionloss[dof], 0.5);
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, MujocoPlantImport, ::testing::ValuesIn(test::arms()), test::ArmName());

// Link 6's sphere (its only collision shape on either arm, centred on the link's origin) pressed onto
// a pad by τ = g(q) + J₆ᵀ (0, 0, −F): at rest the floor pushes back with (0, 0, F) at the sphere's
// lowest point, and the depth is F / k for the material's k.
class MujocoPlantContact : public ::testing::TestWithParam<std::tuple<Arm, double>> {};

TEST_P(MujocoPlantContact, RestingSphereIsPushedUpWithTheMaterialsStiffness) {
  const Arm& arm = std::get<0>(GetParam());
  const std::string kUrdf = arm.urdf;
  const Model& model = *arm.model();
  Data data(model);
  // At most 5 mm deep: deeper, link 5's rim (around the same centre, on the LWR) reaches the pad too.
  const double stiffness = std::get<1>(GetParam()), force = std::min(20.0, 5e-3 * stiffness);
  const int link = 6;
  ASSERT_EQ(model.link(link).collision_shapes.size(), 1u);
  const double radius = model.link(link).collision_shapes[0].radius;
  Eigen::VectorXd q(7);
  q << 0.0, 0.6, 0.0, -1.2, 0.0, -1.8, 0.0;  // the wrist lowest, the flange pointing up
  q = arm.carried(q);
  forwardKinematics(model, data, q);
  const Eigen::Vector3d center = data.link_placement[link].translation;

  ContactMaterial floor;
  floor.stiffness = stiffness;
  floor.damping = 2.0 * std::sqrt(stiffness * 2.0);  // about critical on a 2 kg contact
  floor.friction_coefficient = 1.0;
  MujocoPlantSettings settings;
  settings.plant.model_errors.joint_damping = Eigen::VectorXd::Constant(7, 3.0);  // settles the arm
  Environment environment;
  // A pad under the sphere alone: its top at the sphere's lowest point.
  environment.add(Obstacle::box("pad", center - Eigen::Vector3d(0, 0, radius + 0.03), Eigen::Matrix3d::Identity(),
                                Eigen::Vector3d::Constant(0.03), floor));
  MujocoPlant plant(model, kUrdf, environment, {}, settings);
  plant.reset(q, Eigen::VectorXd::Zero(7));

  Eigen::MatrixXd J(3, 7);
  Eigen::VectorXd command(7);
  const PlantStep* s = &plant.last();
  for (int i = 0; i < 3000; ++i) {
    forwardKinematics(model, data, s->q);
    pointJacobian(data, link, Eigen::Vector3d::Zero(), J);
    command = gravityTorque(model, data, s->q) + J.transpose() * Eigen::Vector3d(0, 0, -force);
    s = &plant.step(command);
    ASSERT_EQ(s->status, PlantStatus::Ok);
  }
  ASSERT_EQ(s->contacts.size(), 1u) << "first on link " << s->contacts[0].link;
  const TrueContact& c = s->contacts[0];
  EXPECT_EQ(c.link, link);
  EXPECT_EQ(c.source, 0);
  EXPECT_NEAR(c.force.z(), force, 1e-3 * force);  // on the robot, upwards
  EXPECT_LE(c.force.head<2>().norm(), 1e-3 * force);
  EXPECT_NEAR(c.normal.z(), 1.0, 1e-6);
  forwardKinematics(model, data, s->q);
  const Eigen::Vector3d lowest = data.link_placement[link].translation - Eigen::Vector3d(0, 0, radius);
  EXPECT_LE((c.point - lowest).norm(), 1e-6);
  const double measured = c.force.z() / c.depth;
  RecordProperty("quasi_static_stiffness_N_per_m", std::to_string(measured));
  std::cout << "[MujocoPlantContact] material " << stiffness << " N/m: MuJoCo's contact gives " << measured
            << " N/m at rest (depth " << c.depth * 1e3 << " mm under " << force << " N)\n";
  EXPECT_NEAR(measured, stiffness, 0.01 * stiffness);
}

INSTANTIATE_TEST_SUITE_P(Stiffness, MujocoPlantContact,
                         ::testing::Combine(::testing::ValuesIn(test::arms()), ::testing::Values(1e3, 1e4, 1e5)),
                         [](const ::testing::TestParamInfo<std::tuple<Arm, double>>& p) {
                           return std::get<0>(p.param).name + "_k" +
                                  std::to_string(static_cast<int>(std::lround(std::log10(std::get<1>(p.param)))));
                         });

class MujocoPlantOnEachArm : public ::testing::TestWithParam<Arm> {};

TEST_P(MujocoPlantOnEachArm, InvalidCommandLeavesTheStateAlone) {
  const Model& model = *GetParam().model();
  MujocoPlant plant(model, GetParam().urdf, Environment());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q(1) = 0.5;
  plant.reset(q, Eigen::VectorXd::Zero(7));
  Eigen::VectorXd command = Eigen::VectorXd::Zero(7);
  command(2) = std::nan("");
  const PlantStep& s = plant.step(command);
  EXPECT_EQ(s.status, PlantStatus::InvalidCommand);
  EXPECT_EQ(s.time, 0.0);
  EXPECT_EQ(s.q, q);
  EXPECT_EQ(plant.step(Eigen::VectorXd::Zero(6)).status, PlantStatus::InvalidCommand);
  EXPECT_EQ(plant.step(Eigen::VectorXd::Zero(7)).status, PlantStatus::Ok);
  EXPECT_DOUBLE_EQ(plant.last().time, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Arms, MujocoPlantOnEachArm, ::testing::ValuesIn(test::arms()), test::ArmName());

const char* const kUrdf = CFMPC_MODEL_DIR "/lwr4plus.urdf";  // settings' errors name no arm: one suffices

TEST(MujocoPlant, BadSettingsAndFilesThrowNamingTheValue) {
  const Model model = loadUrdf(kUrdf);
  const auto message = [&](const MujocoPlantSettings& settings, const std::string& urdf = kUrdf) {
    try {
      MujocoPlant plant(model, urdf, Environment(), {}, settings);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  MujocoPlantSettings s;
  s.impedance = 1.0;
  EXPECT_NE(message(s).find("impedance = 1"), std::string::npos) << message(s);
  s = {};
  s.plant.sub_steps = 0;
  EXPECT_NE(message(s).find("sub_steps = 0"), std::string::npos) << message(s);
  s = {};
  s.plant.model_errors.armature = Eigen::VectorXd::Constant(3, 0.1);
  EXPECT_NE(message(s).find("armature has 3 values"), std::string::npos) << message(s);
  EXPECT_NE(message({}, "/nonexistent.urdf").find("cannot read '/nonexistent.urdf'"), std::string::npos);
}

}  // namespace
}  // namespace cfmpc
