// Friction that sticks, on both plants: link 6's sphere pressed onto a pad (1e4 N/m, μ = 0.5) with
// 20 N and pulled along it from 0.5 s on. Below the cone (μ F = 10 N) the pad holds it: after the
// stick's give (about 1 mm: the built-in plant's k_t lowered to what the sub-step integrates on the
// contact's smallest mass, MuJoCo's constraint softness) the sphere stands still. Above it, it slides
// on and on. The built-in plant's law is checked exactly in tests/sim/test_simulator.cpp; this is each
// plant's friction in closed loop through its own integration. Measured: 1.42 mm and 0.003 mm/s
// built-in, 0.98 mm and 0.00003 mm/s on MuJoCo; without MuJoCo's noslip solver the sphere crept at
// 14 mm/s (MujocoPlantSettings::noslip_iterations).

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mujoco/mujoco_plant.hpp"
#include "cfmpc/sim/simulator.hpp"

namespace cfmpc {
namespace {

const char* const kUrdf = CFMPC_MODEL_DIR "/lwr4plus.urdf";

struct Pull {
  double shift = 0.0;  // [m] of the sphere's centre along the pull, from 0.5 s to 1.5 s
  double speed = 0.0;  // [m/s] over the last 0.2 s
};

// `pull_over_cone`: the pull T as a fraction of μ F.
// `noslip_iterations`: MujocoPlantSettings's.
Pull pullAlongThePad(const std::string& engine, double pull_over_cone, int noslip_iterations = 10) {
  const Model model = loadUrdf(kUrdf);
  Data data(model);
  const int link = 6;
  const double radius = model.link(link).collision_shapes[0].radius;
  Eigen::VectorXd q(7);
  q << 0.0, 0.6, 0.0, -1.2, 0.0, -1.8, 0.0;  // the wrist lowest, the flange pointing up
  forwardKinematics(model, data, q);
  const Eigen::Vector3d center = data.link_placement[link].translation;
  ContactMaterial pad;
  pad.stiffness = 1e4;
  pad.damping = 2.0 * std::sqrt(1e4 * 2.0);
  pad.friction_coefficient = 0.5;
  Environment environment;
  environment.add(Obstacle::box("pad", center - Eigen::Vector3d(0, 0, radius + 0.03), Eigen::Matrix3d::Identity(),
                                Eigen::Vector3d(0.15, 0.15, 0.03), pad));
  // Joint damping in the plants settles the arm (as in MujocoPlantContact).
  PlantSettings plant_settings;
  plant_settings.model_errors.joint_damping = Eigen::VectorXd::Constant(7, 0.5);
  std::unique_ptr<Plant> plant;
  if (engine == "mujoco") {
    MujocoPlantSettings settings;
    settings.plant = plant_settings;
    settings.noslip_iterations = noslip_iterations;
    plant = std::make_unique<MujocoPlant>(model, kUrdf, environment, std::vector<HumanHand>{}, settings);
  } else {
    SimulatorSettings settings;
    settings.plant = plant_settings;
    plant = std::make_unique<Simulator>(model, environment, std::vector<HumanHand>{}, settings);
  }
  plant->reset(q, Eigen::VectorXd::Zero(7));
  const double normal = 20.0, pull = pull_over_cone * 0.5 * normal;
  Eigen::MatrixXd J(3, 7);
  Eigen::VectorXd command(7), wrist = Eigen::VectorXd::Zero(7);
  const PlantStep* s = &plant->last();
  double start = 0.0, late = 0.0;
  for (int i = 1; i <= 1500; ++i) {
    forwardKinematics(model, data, s->q);
    pointJacobian(data, link, Eigen::Vector3d::Zero(), J);
    // The sphere's centre, link 6's origin, is the wrist centre: the force there moves joints 1–4
    // only, and joints 5–7 held at 20 N m/rad keep link 6 from rolling the sphere along the pad.
    wrist.tail(3) = -20.0 * (s->q - q).tail(3) - 0.5 * s->v.tail(3);
    // Pressed from 0 on, pulled from 0.5 s on.
    const double t = s->time;
    command = gravityTorque(model, data, s->q) + J.transpose() * Eigen::Vector3d(t >= 0.5 ? pull : 0.0, 0, -normal) + wrist;
    s = &plant->step(command);
    EXPECT_EQ(s->status, PlantStatus::Ok);
    forwardKinematics(model, data, s->q);
    const double x = data.link_placement[link].translation.x();
    if (i == 500) start = x;
    if (i == 1300) late = x;
    if (i == 1500) return Pull{x - start, (x - late) / 0.2};
  }
  return Pull{};
}

class PlantFriction : public ::testing::TestWithParam<std::string> {};

TEST_P(PlantFriction, AStuckContactHoldsBelowTheConeAndSlidesAboveIt) {
  const Pull held = pullAlongThePad(GetParam(), 0.5);
  const Pull slid = pullAlongThePad(GetParam(), 1.5);
  std::cout << "[PlantFriction] " << GetParam() << ": at 0.5 μ F the sphere moved " << held.shift * 1e3 << " mm ("
            << held.speed * 1e3 << " mm/s at the end); at 1.5 μ F " << slid.shift * 1e3 << " mm (" << slid.speed * 1e3
            << " mm/s)\n";
  EXPECT_LT(std::abs(held.shift), 3e-3);
  EXPECT_LT(std::abs(held.speed), 1e-4);
  EXPECT_GT(slid.shift, 0.02);
  EXPECT_GT(slid.speed, 0.02);
  if (GetParam() == "mujoco") {
    // MuJoCo's soft friction alone creeps.
    const Pull crept = pullAlongThePad(GetParam(), 0.5, 0);
    std::cout << "[PlantFriction] mujoco without noslip: at 0.5 μ F " << crept.shift * 1e3 << " mm (" << crept.speed * 1e3
              << " mm/s)\n";
    EXPECT_GT(crept.speed, 0.005);
  }
}

INSTANTIATE_TEST_SUITE_P(Plants, PlantFriction, ::testing::Values("builtin", "mujoco"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace cfmpc
