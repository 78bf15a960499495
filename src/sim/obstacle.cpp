// See cfmpc/sim/obstacle.hpp.

#include "cfmpc/sim/obstacle.hpp"

#include <cmath>
#include <stdexcept>

#include "cfmpc/spatial/rotation.hpp"

namespace cfmpc {
namespace {

std::string obstacleWhere(const std::string& name) { return "obstacle '" + name + "'"; }

void requireFinite(const Eigen::Vector3d& value, const std::string& where, const char* what) {
  if (!value.allFinite()) throw std::invalid_argument(where + ": " + what + " is not finite");
}

}  // namespace

Obstacle Obstacle::plane(const std::string& name, const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                         const ContactMaterial& material) {
  const std::string where = obstacleWhere(name);
  requireFinite(point, where, "point");
  requireFinite(normal, where, "normal");
  if (normal.norm() < 1e-9) throw std::invalid_argument(where + ": normal has zero length, expected a direction");
  material.validate(where);
  Obstacle o;
  o.name = name;
  o.kind = Kind::Plane;
  o.half_space.point = point;
  o.half_space.normal = normal.normalized();
  o.material = material;
  return o;
}

Obstacle Obstacle::box(const std::string& name, const Eigen::Vector3d& center, const Eigen::Matrix3d& rotation,
                       const Eigen::Vector3d& half_extents, const ContactMaterial& material) {
  const std::string where = obstacleWhere(name);
  requireFinite(center, where, "center");
  if (!isRotation(rotation))
    throw std::invalid_argument(where + ": rotation is not a rotation matrix (orthonormal, det +1)");
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(half_extents(i)) && half_extents(i) > 0.0))
      throw std::invalid_argument(where + ": half_extents(" + std::to_string(i) + ") = " +
                                  std::to_string(half_extents(i)) + ", expected finite and > 0 m");
  material.validate(where);
  Obstacle o;
  o.name = name;
  o.kind = Kind::Solid;
  o.solid = CollisionShape::box(2.0 * half_extents, Transform{rotation, center});  // exact: 0.5 × size gives them back
  o.material = material;
  return o;
}

Obstacle Obstacle::sphere(const std::string& name, const Eigen::Vector3d& center, double radius,
                          const ContactMaterial& material) {
  const std::string where = obstacleWhere(name);
  requireFinite(center, where, "center");
  if (!(std::isfinite(radius) && radius > 0.0))
    throw std::invalid_argument(where + ": radius = " + std::to_string(radius) + ", expected finite and > 0 m");
  material.validate(where);
  Obstacle o;
  o.name = name;
  o.kind = Kind::Solid;
  o.solid = CollisionShape::sphere(radius, Transform{Eigen::Matrix3d::Identity(), center});
  o.material = material;
  return o;
}

}  // namespace cfmpc
