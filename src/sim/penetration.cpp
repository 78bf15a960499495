// See cfmpc/sim/penetration.hpp.

#include "cfmpc/sim/penetration.hpp"

#include "cfmpc/sim/convex_penetration.hpp"

namespace cfmpc {

bool planePenetration(const HalfSpace& plane, const CollisionShape& shape, const Transform& shape_in_world,
                      Penetration& out) {
  const Eigen::Vector3d deepest = shape.withPlacement(shape_in_world).support(-plane.normal, SupportTie::FaceCentre);
  const double depth = plane.normal.dot(plane.point - deepest);
  if (depth <= 0.0) return false;
  out.depth = depth;
  out.normal = plane.normal;
  out.point = deepest;
  return true;
}

bool spherePenetration(const Eigen::Vector3d& center, double radius, const CollisionShape& shape,
                       const Transform& shape_in_world, Penetration& out) {
  const NearestSurfacePoint nearest = shape.withPlacement(shape_in_world).nearestSurfacePoint(center);
  const double depth = radius - nearest.signed_distance;
  if (depth <= 0.0) return false;
  out.depth = depth;
  out.normal = -nearest.surface.outward_normal;  // the sphere pushes the shape away from its centre
  out.point = nearest.surface.point;
  return true;
}

bool solidPenetration(const CollisionShape& solid, const CollisionShape& shape, const Transform& shape_in_world,
                      Penetration& out) {
  if (solid.type == ShapeType::Sphere)
    return spherePenetration(solid.placement.translation, solid.radius, shape, shape_in_world, out);
  if (shape.type == ShapeType::Sphere) {
    // The solid as the "shape" and the sphere's centre as the query point.
    const Eigen::Vector3d c = shape_in_world.translation;
    const NearestSurfacePoint nearest = solid.nearestSurfacePoint(c);
    const double depth = shape.radius - nearest.signed_distance;
    if (depth <= 0.0) return false;
    out.depth = depth;
    out.normal = nearest.surface.outward_normal;
    out.point = c - shape.radius * nearest.surface.outward_normal;
    return true;
  }
  const CollisionShape placed = shape.withPlacement(shape_in_world);
  // Broad phase: the shape's bounding sphere against the solid.
  if (solid.signedDistance(shape_in_world.translation) >= placed.boundingRadius()) return false;
  ConvexPenetration result;
  if (!convexPenetration(placed, solid, result)) return false;
  out.depth = result.depth;
  out.normal = result.push;
  out.point = result.point_on_a;
  return true;
}

bool obstaclePenetration(const Obstacle& obstacle, const CollisionShape& shape, const Transform& shape_in_world,
                         Penetration& out) {
  switch (obstacle.kind) {
    case Obstacle::Kind::Plane: return planePenetration(obstacle.half_space, shape, shape_in_world, out);
    case Obstacle::Kind::Solid: return solidPenetration(obstacle.solid, shape, shape_in_world, out);
  }
  return false;
}

}  // namespace cfmpc
