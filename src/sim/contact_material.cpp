// See cfmpc/sim/contact_material.hpp.

#include "cfmpc/sim/contact_material.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cfmpc {

void ContactMaterial::validate(const std::string& where) const {
  const auto fail = [&](const char* what, double value, const char* expected) {
    throw std::invalid_argument(where + ": " + what + " = " + std::to_string(value) + ", expected " + expected);
  };
  if (!(std::isfinite(stiffness) && stiffness > 0.0)) fail("stiffness", stiffness, "finite and > 0 N/m");
  if (!(std::isfinite(damping) && damping >= 0.0)) fail("damping", damping, "finite and >= 0 N s/m");
  if (!(std::isfinite(friction_coefficient) && friction_coefficient >= 0.0))
    fail("friction_coefficient", friction_coefficient, "finite and >= 0");
  if (!(std::isfinite(friction_regularization_velocity) && friction_regularization_velocity > 0.0))
    fail("friction_regularization_velocity", friction_regularization_velocity, "finite and > 0 m/s");
}

Eigen::Vector3d frictionContactForce(const ContactMaterial& material, double normal_force,
                                     const Eigen::Vector3d& tangential_velocity, double regularization_velocity) {
  if (material.friction_coefficient == 0.0 || normal_force == 0.0) return Eigen::Vector3d::Zero();
  const double speed2 = tangential_velocity.squaredNorm() + regularization_velocity * regularization_velocity;
  return (-material.friction_coefficient * normal_force / std::sqrt(speed2)) * tangential_velocity;
}

}  // namespace cfmpc
