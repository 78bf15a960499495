#pragma once
// Exact penetration depth of two intersecting convex bodies given by support functions: GJK
// (Gilbert, Johnson, Keerthi 1988) finds a tetrahedron of the Minkowski difference D = A − B that
// encloses the origin, then EPA (van den Bergen 2001) grows it towards ∂D until the face nearest
// the origin is on ∂D within a tolerance. The nearest point of ∂D is δ n: translating A by −δ n is
// the smallest move that separates the bodies, so δ is the depth, −n the direction the contact
// pushes A, and the point of A that meets it (the EPA witness) the deepest point of A.
//
// Used where no closed form is exact: a box obstacle against a cylinder or a box of a link. The
// bodies are collision shapes through their exact support function (CollisionShape::support), so
// the only error is the stopping tolerance, 1e-9 m in depth. Everything lives in fixed-size arrays
// on the stack: no allocation.

#include <Eigen/Core>

#include "cfmpc/model/collision_shape.hpp"

namespace cfmpc {

struct ConvexPenetration {
  double depth = 0.0;                                    // δ [m]
  Eigen::Vector3d push = Eigen::Vector3d::Zero();        // unit, the direction that separates A from B
  Eigen::Vector3d point_on_a = Eigen::Vector3d::Zero();  // A's deepest point in B, world
};

// True if A and B (both placed in the world) overlap, with the depth, the direction that separates
// A and A's deepest point.
bool convexPenetration(const CollisionShape& a, const CollisionShape& b, ConvexPenetration& out);

}  // namespace cfmpc
