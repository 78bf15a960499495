#pragma once
// The penalty contact law between a link and an obstacle (or the hand): a one-sided spring-damper
// along the obstacle's outward normal, λ_n = max(0, k δ + d δ̇) — it pushes, it never pulls — and,
// optionally, regularized Coulomb friction λ_t = −μ λ_n v_t / √(|v_t|² + v_s²). These are the TRUE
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
  double friction_regularization_velocity = 0.01;  // v_s [m/s]: below it friction acts as a viscous drag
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

// λ_t = −μ λ_n v_t / √(|v_t|² + v_s²) [N], v_t the link's sliding velocity relative to the obstacle.
// The regularization makes friction a drag of slope μ λ_n / v_s at rest, which an explicit step can
// integrate; `regularization_velocity` may be raised above the material's v_s for that reason.
Eigen::Vector3d frictionContactForce(const ContactMaterial& material, double normal_force,
                                     const Eigen::Vector3d& tangential_velocity, double regularization_velocity);

}  // namespace cfmpc
