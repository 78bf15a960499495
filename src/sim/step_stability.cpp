// See cfmpc/sim/step_stability.hpp.

#include "cfmpc/sim/step_stability.hpp"

#include <cmath>
#include <limits>

namespace cfmpc {

double semiImplicitEulerStepBound(double stiffness, double damping, double mass) {
  if (stiffness <= 0.0) return damping > 0.0 ? 2.0 * mass / damping : std::numeric_limits<double>::infinity();
  const double omega = std::sqrt(stiffness / mass);
  const double zeta = damping / (2.0 * std::sqrt(stiffness * mass));
  return 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta) / omega;
}

}  // namespace cfmpc
