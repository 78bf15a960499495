// See cfmpc/model/collision_shape.hpp.

#include "cfmpc/model/collision_shape.hpp"

#include <algorithm>
#include <cmath>

namespace cfmpc {

double CollisionShape::signedDistance(const Eigen::Vector3d& point_in_parent) const {
  const Eigen::Vector3d p = placement.rotation.transpose() * (point_in_parent - placement.translation);
  switch (type) {
    case ShapeType::Sphere:
      return p.norm() - radius;
    case ShapeType::Cylinder: {
      const Eigen::Vector2d d(p.head<2>().norm() - radius, std::abs(p.z()) - 0.5 * length);
      return std::min(std::max(d.x(), d.y()), 0.0) + d.cwiseMax(0.0).norm();
    }
    case ShapeType::Box: {
      const Eigen::Vector3d d = p.cwiseAbs() - 0.5 * size;
      return std::min(d.maxCoeff(), 0.0) + d.cwiseMax(0.0).norm();
    }
  }
  return 0.0;
}

Eigen::Vector3d CollisionShape::support(const Eigen::Vector3d& direction) const {
  const Eigen::Matrix3d& rotation = placement.rotation;
  const Eigen::Vector3d& center = placement.translation;
  if (type == ShapeType::Sphere) return center + radius * direction.normalized();
  const Eigen::Vector3d local = rotation.transpose() * direction;
  const auto sign = [](double x) { return x >= 0.0 ? 1.0 : -1.0; };
  Eigen::Vector3d s;
  if (type == ShapeType::Box) {
    const Eigen::Vector3d half = 0.5 * size;
    s << half.x() * sign(local.x()), half.y() * sign(local.y()), half.z() * sign(local.z());
  } else {
    const double half_length = 0.5 * length;
    const double radial = std::hypot(local.x(), local.y());
    if (radial > 1e-12 * local.norm())
      s << radius * local.x() / radial, radius * local.y() / radial, half_length * sign(local.z());
    else
      s << radius, 0.0, half_length * sign(local.z());
  }
  return center + rotation * s;
}

double CollisionShape::boundingRadius() const {
  switch (type) {
    case ShapeType::Sphere: return radius;
    case ShapeType::Cylinder: return std::hypot(radius, 0.5 * length);
    case ShapeType::Box: return (0.5 * size).norm();
  }
  return 0.0;
}

}  // namespace cfmpc
