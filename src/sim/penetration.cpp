// See cfmpc/sim/penetration.hpp.

#include "cfmpc/sim/penetration.hpp"

#include <algorithm>
#include <cmath>

#include "cfmpc/sim/convex_penetration.hpp"

namespace cfmpc {
namespace detail {

void nearestSurfacePoint(const CollisionShape& shape, const Transform& shape_in_world, const Eigen::Vector3d& p,
                         Eigen::Vector3d& surface_point, Eigen::Vector3d& outward_normal, double& signed_distance) {
  const Eigen::Matrix3d& R = shape_in_world.rotation;
  const Eigen::Vector3d local = R.transpose() * (p - shape_in_world.translation);
  Eigen::Vector3d q = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::UnitZ();  // local
  switch (shape.type) {
    case ShapeType::Sphere: {
      const double r = local.norm();
      n = r > 1e-12 ? Eigen::Vector3d(local / r) : Eigen::Vector3d::UnitZ();
      q = shape.radius * n;
      signed_distance = r - shape.radius;
      break;
    }
    case ShapeType::Cylinder: {
      const double h = 0.5 * shape.length, rho = local.head<2>().norm();
      const Eigen::Vector2d radial_dir = rho > 1e-12 ? Eigen::Vector2d(local.head<2>() / rho) : Eigen::Vector2d::UnitX();
      const bool outside_radially = rho > shape.radius, outside_axially = std::abs(local.z()) > h;
      if (outside_radially || outside_axially) {
        q.head<2>() = outside_radially ? Eigen::Vector2d(shape.radius * radial_dir) : Eigen::Vector2d(local.head<2>());
        q.z() = std::clamp(local.z(), -h, h);
        const Eigen::Vector3d d = local - q;
        signed_distance = d.norm();
        n = d / signed_distance;
      } else if (shape.radius - rho < h - std::abs(local.z())) {  // leaves through the side
        q << shape.radius * radial_dir, local.z();
        n << radial_dir, 0.0;
        signed_distance = rho - shape.radius;
      } else {  // leaves through a cap
        const double s = local.z() >= 0.0 ? 1.0 : -1.0;
        q << local.x(), local.y(), s * h;
        n = s * Eigen::Vector3d::UnitZ();
        signed_distance = std::abs(local.z()) - h;
      }
      break;
    }
    case ShapeType::Box: {
      const Eigen::Vector3d half = 0.5 * shape.size;
      q = local.cwiseMax(-half).cwiseMin(half);
      const Eigen::Vector3d d = local - q;
      if (d.squaredNorm() > 0.0) {
        signed_distance = d.norm();
        n = d / signed_distance;
      } else {
        Eigen::Index axis;
        (half - local.cwiseAbs()).minCoeff(&axis);
        const double s = local(axis) >= 0.0 ? 1.0 : -1.0;
        q(axis) = s * half(axis);
        n = s * Eigen::Vector3d::Unit(axis);
        signed_distance = std::abs(local(axis)) - half(axis);
      }
      break;
    }
  }
  surface_point = shape_in_world.act(q);
  outward_normal = R * n;
}

}  // namespace detail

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
  Eigen::Vector3d surface_point, outward;
  double signed_distance;
  detail::nearestSurfacePoint(shape, shape_in_world, center, surface_point, outward, signed_distance);
  const double depth = radius - signed_distance;
  if (depth <= 0.0) return false;
  out.depth = depth;
  out.normal = -outward;  // the sphere pushes the shape away from its centre
  out.point = surface_point;
  return true;
}

bool solidPenetration(const CollisionShape& solid, const CollisionShape& shape, const Transform& shape_in_world,
                      Penetration& out) {
  if (solid.type == ShapeType::Sphere)
    return spherePenetration(solid.placement.translation, solid.radius, shape, shape_in_world, out);
  if (shape.type == ShapeType::Sphere) {
    // The solid as the "shape" and the sphere's centre as the query point.
    const Eigen::Vector3d c = shape_in_world.translation;
    Eigen::Vector3d solid_point, solid_outward;
    double signed_distance;
    detail::nearestSurfacePoint(solid, solid.placement, c, solid_point, solid_outward, signed_distance);
    const double depth = shape.radius - signed_distance;
    if (depth <= 0.0) return false;
    out.depth = depth;
    out.normal = solid_outward;
    out.point = c - shape.radius * solid_outward;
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
