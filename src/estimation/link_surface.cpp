// See cfmpc/estimation/link_surface.hpp.

#include "cfmpc/estimation/link_surface.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace cfmpc {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A uniformly drawn surface point of `shape` (its parent frame).
SurfacePoint drawSurfacePoint(const CollisionShape& shape, std::mt19937_64& random) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  SurfacePoint local;
  switch (shape.type) {
    case ShapeType::Sphere: {
      Eigen::Vector3d u(normal(random), normal(random), normal(random));
      while (u.norm() < 1e-12) u = Eigen::Vector3d(normal(random), normal(random), normal(random));
      local.outward_normal = u.normalized();
      local.point = shape.radius * local.outward_normal;
      break;
    }
    case ShapeType::Cylinder: {
      const double r = shape.radius, half = 0.5 * shape.length;
      const double side = 2.0 * kPi * r * shape.length, cap = kPi * r * r;
      const double pick = uniform(random) * (side + 2.0 * cap), angle = 2.0 * kPi * uniform(random);
      const Eigen::Vector3d radial(std::cos(angle), std::sin(angle), 0.0);
      if (pick < side) {
        local.point = r * radial + Eigen::Vector3d(0.0, 0.0, half * (2.0 * uniform(random) - 1.0));
        local.outward_normal = radial;
      } else {
        const double z = pick < side + cap ? half : -half;
        local.point = r * std::sqrt(uniform(random)) * radial + Eigen::Vector3d(0.0, 0.0, z);
        local.outward_normal = Eigen::Vector3d(0.0, 0.0, z > 0.0 ? 1.0 : -1.0);
      }
      break;
    }
    case ShapeType::Box: {
      const Eigen::Vector3d& s = shape.size;
      const double faces[3] = {s.y() * s.z(), s.x() * s.z(), s.x() * s.y()};
      double pick = uniform(random) * 2.0 * (faces[0] + faces[1] + faces[2]);
      int axis = 0;
      while (axis < 2 && pick >= 2.0 * faces[axis]) pick -= 2.0 * faces[axis++];
      const double sign = pick < faces[axis] ? 1.0 : -1.0;
      for (int i = 0; i < 3; ++i) local.point(i) = s(i) * (uniform(random) - 0.5);
      local.point(axis) = 0.5 * sign * s(axis);
      local.outward_normal = sign * Eigen::Vector3d::Unit(axis);
      break;
    }
  }
  return {shape.placement.act(local.point), shape.placement.rotation * local.outward_normal};
}

}  // namespace

LinkSurface::LinkSurface(std::vector<CollisionShape> shapes, int samples, std::uint64_t seed) : shapes_(std::move(shapes)) {
  if (shapes_.empty()) return;
  if (samples < 1) throw std::invalid_argument("LinkSurface: samples = " + std::to_string(samples) + ", expected >= 1");
  std::vector<double> cumulative;
  for (size_t s = 0; s < shapes_.size(); ++s) {
    const double a = shapes_[s].surfaceArea();
    if (!(std::isfinite(a) && a > 0.0))
      throw std::invalid_argument("LinkSurface: shape " + std::to_string(s) + " has area " + std::to_string(a) +
                                  " m², expected finite and > 0");
    area_ += a;
    cumulative.push_back(area_);
  }
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, area_);
  samples_.reserve(static_cast<size_t>(samples));
  // A link whose shapes all lie inside each other has no exposed sample: give up after a bounded
  // number of draws rather than loop (the samples then are fewer).
  for (long attempt = 0; static_cast<int>(samples_.size()) < samples && attempt < 100L * samples; ++attempt) {
    const double pick = uniform(random);
    size_t s = 0;
    while (s + 1 < shapes_.size() && pick >= cumulative[s]) ++s;
    const SurfacePoint candidate = drawSurfacePoint(shapes_[s], random);
    bool exposed = true;
    for (size_t o = 0; o < shapes_.size() && exposed; ++o)
      if (o != s && shapes_[o].signedDistance(candidate.point) < -kUnionInsideTolerance) exposed = false;
    if (exposed) samples_.push_back(candidate);
  }
  if (samples_.empty())
    throw std::invalid_argument("LinkSurface: no exposed surface found in " + std::to_string(shapes_.size()) + " shapes");
}

SurfacePoint LinkSurface::project(const Eigen::Vector3d& point) const {
  return nearestUnionSurfacePoint(shapes_, point);
}

}  // namespace cfmpc
