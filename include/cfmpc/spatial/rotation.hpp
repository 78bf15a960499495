#pragma once
// The one test of "is this a rotation matrix" that every input of a rotation shares (joint placements,
// obstacle poses, references and their cost): orthonormal to a tolerance and proper (det +1).

#include <Eigen/Core>
#include <Eigen/LU>

namespace cfmpc {

// RᵀR = I to `tolerance` (Eigen's fuzzy isIdentity) and det R ≥ 0; false for non-finite entries.
inline bool isRotation(const Eigen::Matrix3d& R, double tolerance = 1e-9) {
  return R.allFinite() && (R.transpose() * R).isIdentity(tolerance) && R.determinant() >= 0.0;
}

}  // namespace cfmpc
