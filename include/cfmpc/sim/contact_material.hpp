#pragma once
// The penalty contact law between a link and an obstacle (or the hand): a one-sided spring-damper
// along the obstacle's outward normal, λ_n = max(0, k δ + d δ̇) — it pushes, it never pulls — and,
// optionally, Coulomb friction |λ_t| ≤ μ λ_n that sticks (the built-in plant's stick–slip law is in
// true_contacts.hpp, the MuJoCo plant's mapping in mujoco_plant.hpp). These are the TRUE
// properties of the simulated world, unknown to the controller (whose k_env = 3500 N/m is a model).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

namespace cfmpc {

struct ContactMaterial {
  double stiffness = 1.0e4;  // k [N/m]
  double damping = 50.0;     // d [N s/m]
  double friction_coefficient = 0.0;               // μ [-]; 0: frictionless
  // The plant's own rigid contact instead of k and d: MuJoCo's default solref/solimp (mujoco_plant.hpp).
  // The built-in plant has no rigid contact of its own and rejects such a material.
  bool engine_default = false;

  // Throws std::invalid_argument naming `where` and the bad value.
  void validate(const std::string& where) const;
};

// λ_n = max(0, k δ + d δ̇) [N] for a depth δ > 0 [m] growing at δ̇ [m/s].
inline double normalContactForce(const ContactMaterial& material, double depth, double depth_rate) {
  return std::max(0.0, material.stiffness * depth + material.damping * depth_rate);
}

}  // namespace cfmpc
