// See cfmpc/model/collision_shape.hpp.

#include "cfmpc/model/collision_shape.hpp"

#include <algorithm>
#include <cmath>

namespace cfmpc {
namespace {

// The sign, with components within rounding of zero (a face exactly facing u, up to 1e-12) as 0.
double signOf(double x, double scale) { return x > 1e-12 * scale ? 1.0 : (x < -1e-12 * scale ? -1.0 : 0.0); }

// SupportTie::FaceCentre.
Eigen::Vector3d centredSupport(const CollisionShape& shape, const Eigen::Vector3d& u) {
  const Eigen::Matrix3d& R = shape.placement.rotation;
  const Eigen::Vector3d& c = shape.placement.translation;
  switch (shape.type) {
    case ShapeType::Sphere:
      return c + shape.radius * u.normalized();
    case ShapeType::Cylinder: {
      const Eigen::Vector3d axis = R.col(2);
      const Eigen::Vector3d radial = u - u.dot(axis) * axis;
      const double radial_norm = radial.norm();
      Eigen::Vector3d s = c + (0.5 * shape.length * signOf(u.dot(axis), u.norm())) * axis;
      if (radial_norm > 1e-12 * u.norm()) s += (shape.radius / radial_norm) * radial;
      return s;
    }
    case ShapeType::Box: {
      const Eigen::Vector3d local = R.transpose() * u;
      Eigen::Vector3d s = c;
      for (int i = 0; i < 3; ++i) s += (0.5 * shape.size(i) * signOf(local(i), u.norm())) * R.col(i);
      return s;
    }
  }
  return c;
}

}  // namespace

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

Eigen::Vector3d CollisionShape::support(const Eigen::Vector3d& direction, SupportTie tie) const {
  if (tie == SupportTie::FaceCentre) return centredSupport(*this, direction);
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
