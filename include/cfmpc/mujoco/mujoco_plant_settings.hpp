#pragma once
// The settings of the MuJoCo plant (mujoco_plant.hpp) and the mapping of a contact material onto
// MuJoCo's contact parameters; neither needs MuJoCo's headers, so that a scenario file can name them
// where cfmpc was built without MuJoCo.

#include <array>

#include "cfmpc/sim/contact_material.hpp"
#include "cfmpc/sim/plant_settings.hpp"

namespace cfmpc {

struct MujocoPlantSettings {
  static constexpr double kMinimumImpedance = 0.01, kMaximumImpedance = 0.99;  // the range of `impedance`

  // What every plant takes; MuJoCo's timestep is plant.subStep(). It models all of the model errors.
  PlantSettings plant;
  // d of MuJoCo's constraint impedance for every contact of a material with a stiffness (see
  // mujocoContactParameters). It is also the part of the unconstrained acceleration the contact removes,
  // a₁ = (1 − d) a₀ + d a_ref: the contact's apparent inertia is m / (1 − d). At 0.05 (×1.05) the
  // contact is the material's spring-damper on the link's own inertia; MuJoCo's default 0.9–0.95
  // would make it 10–20 times heavier, a slower, less damped contact (docs/notes/mujoco-plant.md).
  double impedance = 0.05;  // in [kMinimumImpedance, kMaximumImpedance]
  // MuJoCo's friction is a soft velocity constraint: at this impedance a contact loaded below its
  // cone creeps (link 6's sphere under half its cone's load: 14 mm/s, tests/mujoco/
  // test_plant_friction.cpp) instead of sticking. MuJoCo's noslip solver, run after the main one on
  // the friction rows alone with these iterations, removes that slip: the same contact stands still,
  // and above its cone it slides (10 does). 0, the default: MuJoCo's soft friction as it is, on
  // which README's MuJoCo figures were measured; README's "Friction at the contact" has both.
  int noslip_iterations = 0;
};

// MuJoCo's parameters for one (robot body, material) pair.
struct MujocoContactParameters {
  std::array<double, 2> solref{};
  std::array<double, 5> solimp{};
  double friction = 0.0;  // sliding μ; 0: a frictionless contact (condim 1)
};

// The material's k [N/m] and d [N s/m] as MuJoCo's direct solref (−κ, −β) with a constant impedance
// d (solimp = (d, d, ·, ·, ·)). In MuJoCo a contact row's force f obeys R f = a_ref − a₁ with
// R = Â (1 − d) / d, Â = `inverse_weight` (body_invweight0 of the robot body: the world and a mocap
// body weigh nothing), and a_ref = −(κ/d) r − (β/d) ṙ in direct mode (k = κ/d², b = β/d). At rest
// (a₁ = 0) that is f = −(κ r + β ṙ) / (Â (1 − d)): the spring-damper k, d for κ = k Â (1 − d),
// β = d_material Â (1 − d), at any configuration, since Â is fixed at qpos0. Only the dynamics differ
// (the apparent inertia, above). A material with engine_default takes MuJoCo's defaults,
// solref (0.02, 1) and solimp (0.9, 0.95, 0.001, 0.5, 2).
MujocoContactParameters mujocoContactParameters(const ContactMaterial& material, double inverse_weight, double impedance);

}  // namespace cfmpc
