// See cfmpc/spatial/inertia.hpp.

#include "cfmpc/spatial/inertia.hpp"

#include <Eigen/Eigenvalues>

namespace cfmpc {

const char* inertiaDefect(const Inertia& inertia) {
  if (!(inertia.mass >= 0.0)) return "negative (or NaN) mass";
  const Eigen::Matrix3d& I = inertia.rotational_inertia;
  if (!I.allFinite()) return "non-finite inertia tensor";
  if (!I.isApprox(I.transpose())) return "asymmetric inertia tensor";
  if (inertia.mass == 0.0 && I.isZero(0.0)) return nullptr;
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  if (!(moments.minCoeff() > 0.0)) return "inertia tensor is not positive definite";
  const double tolerance = 1e-9 * moments.sum();
  if (moments(0) + moments(1) < moments(2) - tolerance)
    return "principal moments break the triangle inequality";
  if (inertia.mass == 0.0) return "rotational inertia without mass";
  return nullptr;
}

}  // namespace cfmpc
