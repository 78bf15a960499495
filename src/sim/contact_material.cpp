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
}

}  // namespace cfmpc
