// See cfmpc/model/collision_shape.hpp.

#include "cfmpc/model/collision_shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

NearestSurfacePoint CollisionShape::nearestSurfacePoint(const Eigen::Vector3d& point_in_parent) const {
  const Eigen::Matrix3d& R = placement.rotation;
  const Eigen::Vector3d local = R.transpose() * (point_in_parent - placement.translation);
  Eigen::Vector3d q = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::UnitZ();  // shape frame
  double signed_distance = 0.0;
  switch (type) {
    case ShapeType::Sphere: {
      const double r = local.norm();
      n = r > 1e-12 ? Eigen::Vector3d(local / r) : Eigen::Vector3d::UnitZ();
      q = radius * n;
      signed_distance = r - radius;
      break;
    }
    case ShapeType::Cylinder: {
      const double h = 0.5 * length, rho = local.head<2>().norm();
      const Eigen::Vector2d radial = rho > 1e-12 ? Eigen::Vector2d(local.head<2>() / rho) : Eigen::Vector2d::UnitX();
      const bool outside_radially = rho > radius, outside_axially = std::abs(local.z()) > h;
      if (outside_radially || outside_axially) {
        q.head<2>() = outside_radially ? Eigen::Vector2d(radius * radial) : Eigen::Vector2d(local.head<2>());
        q.z() = std::clamp(local.z(), -h, h);
        const Eigen::Vector3d d = local - q;
        signed_distance = d.norm();
        if (signed_distance > 1e-12) {
          n = d / signed_distance;
        } else if (outside_axially) {  // too near for the segment to have a direction: the face's
          n = (local.z() >= 0.0 ? 1.0 : -1.0) * Eigen::Vector3d::UnitZ();
        } else {
          n << radial, 0.0;
        }
      } else if (radius - rho < h - std::abs(local.z())) {  // leaves through the side
        q << radius * radial, local.z();
        n << radial, 0.0;
        signed_distance = rho - radius;
      } else {  // leaves through a cap
        const double s = local.z() >= 0.0 ? 1.0 : -1.0;
        q << local.x(), local.y(), s * h;
        n = s * Eigen::Vector3d::UnitZ();
        signed_distance = std::abs(local.z()) - h;
      }
      break;
    }
    case ShapeType::Box: {
      const Eigen::Vector3d half = 0.5 * size;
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
  return {{placement.act(q), R * n}, signed_distance};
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

double CollisionShape::surfaceArea() const {
  constexpr double kPi = 3.14159265358979323846;
  switch (type) {
    case ShapeType::Sphere: return 4.0 * kPi * radius * radius;
    case ShapeType::Cylinder: return 2.0 * kPi * radius * (length + radius);
    case ShapeType::Box: return 2.0 * (size.x() * size.y() + size.y() * size.z() + size.z() * size.x());
  }
  return 0.0;
}

double CollisionShape::boundingRadius() const {
  switch (type) {
    case ShapeType::Sphere: return radius;
    case ShapeType::Cylinder: return std::hypot(radius, 0.5 * length);
    case ShapeType::Box: return (0.5 * size).norm();
  }
  return 0.0;
}

SurfacePoint nearestUnionSurfacePoint(const std::vector<CollisionShape>& shapes, const Eigen::Vector3d& point_in_parent) {
  SurfacePoint best, best_any;
  double best_distance = std::numeric_limits<double>::infinity(), best_any_distance = best_distance;
  for (size_t s = 0; s < shapes.size(); ++s) {
    const SurfacePoint candidate = shapes[s].nearestSurfacePoint(point_in_parent).surface;
    const double distance = (candidate.point - point_in_parent).squaredNorm();
    if (distance < best_any_distance) {
      best_any_distance = distance;
      best_any = candidate;
    }
    if (distance >= best_distance) continue;
    bool exposed = true;
    for (size_t o = 0; o < shapes.size() && exposed; ++o)
      if (o != s && shapes[o].signedDistance(candidate.point) < -kUnionInsideTolerance) exposed = false;
    if (exposed) {
      best_distance = distance;
      best = candidate;
    }
  }
  return std::isfinite(best_distance) ? best : best_any;
}

}  // namespace cfmpc
