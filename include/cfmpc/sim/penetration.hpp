#pragma once
// How deep a link's collision shape is in an obstacle, where, and in which direction the obstacle
// pushes it back. World frame throughout.
//
// Methods and accuracy, by pair (obstacle vs shape):
//   plane  vs sphere, cylinder, box  exact: the shape's support point in −n is its deepest point.
//   sphere vs sphere, cylinder, box  exact: the point of the shape nearest the sphere's centre
//                                    (closest point of a solid cylinder or box, by clamping).
//   box    vs sphere                 exact: the point of the box nearest the sphere's centre.
//   box    vs cylinder, box          exact to 1e-9 m in depth: GJK + EPA on the exact support
//                                    functions (convex_penetration.hpp); the deepest point is EPA's
//                                    witness, within √(2 r · 1e-9) on a curved surface of radius r.
// (Every pair is exact, so none needs the 1 mm budget an approximation would have been given.)
// All depths are continuous in the shape's pose; so are the normals, except where the direction
// of least penetration itself jumps (a shape centred on a box's medial plane, say), as in any exact
// method. When a face lies flat on a face the deepest point is not unique: against a plane it is
// then the face's centre (CollisionShape::support, SupportTie::FaceCentre), in EPA a point of the overlap.

#include <Eigen/Core>

#include "cfmpc/model/collision_shape.hpp"
#include "cfmpc/sim/obstacle.hpp"
#include "cfmpc/spatial/transform.hpp"

namespace cfmpc {

struct Penetration {
  double depth = 0.0;                                 // δ [m], > 0 when the shape is inside
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit: the obstacle's outward normal there, along
                                                      // which it pushes the link
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // the shape's deepest point, on the link's surface
};

// Each takes the link's shape at its pose in the world, `shape_in_world` (its own placement is
// ignored), and fills `out` when the shape is inside.

// Exact.
bool planePenetration(const HalfSpace& plane, const CollisionShape& shape, const Transform& shape_in_world,
                      Penetration& out);

// A solid sphere (an obstacle, or the hand). Exact.
bool spherePenetration(const Eigen::Vector3d& center, double radius, const CollisionShape& shape,
                       const Transform& shape_in_world, Penetration& out);

// A solid obstacle, placed in the world: a sphere (spherePenetration), or a box against a sphere
// (closed form) or a cylinder or box (GJK/EPA).
bool solidPenetration(const CollisionShape& solid, const CollisionShape& shape, const Transform& shape_in_world,
                      Penetration& out);

bool obstaclePenetration(const Obstacle& obstacle, const CollisionShape& shape, const Transform& shape_in_world,
                         Penetration& out);

}  // namespace cfmpc
