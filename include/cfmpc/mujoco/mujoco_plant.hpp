#pragma once
// A second plant, on physics nobody on this project wrote: MuJoCo (2.2) steps the arm it reads from
// the scenario's URDF with its own parser, the world as MuJoCo geoms, each human hand as a mocap
// body following its path, and its own soft-constraint contacts, friction and joint model. The
// controller still predicts with cfmpc's rigid bodies and springs (eqs. 3–4, 11–13); what crosses
// between them is what crosses on the real robot: x = (q, v), the torque command and contact
// feedback, the latter through the same ContactFeedbackChannel as the built-in plant.
//
//   MujocoPlant plant(model, urdf_path, environment, {hand}, settings);
//   plant.reset(q0, v0);
//   for (...) { const PlantStep& s = plant.step(command(s.q, s.v, s.feedback)); }
//
// The world. The robot's collision geoms collide only with the world (no self-collision, as in the
// built-in plant) and each hand only with its link. An obstacle is given one MuJoCo geom per robot
// link, coincident, each colliding with that link alone (contype/conaffinity bits): MuJoCo's contact
// softness is normalized by the link's inverse inertia, so each link needs its own solref for one
// material to have one stiffness (see mujocoContactParameters). The copies after the first are in
// geom group 4, which a renderer hides by default.
//
// Truth per link (TrueContact). MuJoCo's contacts on one link are summed: the force on the robot in
// world coordinates, applied at the normal-force-weighted mean of their points, each point taken on
// the link's surface (MuJoCo's contact point is midway through the penetration); the deepest contact
// gives the depth, its rate, the source's outward normal and the source.
//
// The base wrench (PlantReport::base_wrench) is MuJoCo's own Newton–Euler reaction of the world on
// the robot's root body (mj_rnePostConstraint's cfrc_int, at each sub-step's start state with its
// contact forces and q̈), negated and moved to the world origin. Armature is a joint-space inertia
// in MuJoCo, with no body: it changes q̈ but carries no spatial momentum into this wrench.
//
// Built once, step() does not allocate (MuJoCo's arena is allocated by mj_makeData) and never throws.
// Construction is serialized (MuJoCo's "last loaded model" is global) and throws
// std::invalid_argument naming the bad setting, or MuJoCo's own error for a URDF it cannot load.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "cfmpc/model/model.hpp"
#include "cfmpc/mujoco/mujoco_plant_settings.hpp"
#include "cfmpc/sim/environment.hpp"
#include "cfmpc/sim/human_hand.hpp"
#include "cfmpc/sim/plant.hpp"

struct mjModel_;
struct mjData_;

namespace cfmpc {

class MujocoPlant final : public Plant {
 public:
  // `model` is cfmpc's model of the same URDF (`urdf_path`): its joint order is the command's, and its
  // names find the links among MuJoCo's bodies.
  MujocoPlant(const Model& model, const std::string& urdf_path, Environment environment,
              std::vector<HumanHand> hands = {}, const MujocoPlantSettings& settings = {});
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
             double time = 0.0) override;
  // One control period under `command` [N m], nv: settings.sub_steps calls of mj_step. No allocation.
  const PlantStep& step(const Eigen::Ref<const Eigen::VectorXd>& command) noexcept override;
  const PlantStep& last() const override;
  const Model& model() const override;
  double controlPeriod() const override;

  const MujocoPlantSettings& settings() const;
  const Environment& environment() const;
  const std::vector<HumanHand>& hands() const;
  // MuJoCo's model and data, for renderers and checks; the data is that of the latest step.
  const mjModel_* mujocoModel() const;
  const mjData_* mujocoData() const;
  // The MuJoCo body of link k (0..n).
  int bodyOfLink(int k) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace cfmpc
