#pragma once
// Collision primitives (paper §IV: the simulator touches them to obstacles). One type for every
// solid in the simulated world: a link's shapes, placed in the link's frame, and an obstacle's solid,
// placed in the world (the world being the base, link 0).

#include <Eigen/Core>

#include "cfmpc/spatial/transform.hpp"

namespace cfmpc {

enum class ShapeType { Sphere, Cylinder, Box };

struct CollisionShape {
  ShapeType type = ShapeType::Sphere;
  Transform placement;  // shape frame in its parent's (a link's, or the world's); a cylinder's axis is the shape's z
  double radius = 0.0;  // sphere, cylinder [m]
  double length = 0.0;  // cylinder, along its z [m]
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box, full edge lengths [m]

  static CollisionShape sphere(double radius, const Transform& placement = Transform{}) {
    CollisionShape s;
    s.type = ShapeType::Sphere;
    s.radius = radius;
    s.placement = placement;
    return s;
  }
  static CollisionShape cylinder(double radius, double length, const Transform& placement = Transform{}) {
    CollisionShape s;
    s.type = ShapeType::Cylinder;
    s.radius = radius;
    s.length = length;
    s.placement = placement;
    return s;
  }
  static CollisionShape box(const Eigen::Vector3d& size, const Transform& placement = Transform{}) {
    CollisionShape s;
    s.type = ShapeType::Box;
    s.size = size;
    s.placement = placement;
    return s;
  }

  // The same shape placed elsewhere, e.g. a link's shape at its pose in the world.
  CollisionShape withPlacement(const Transform& new_placement) const {
    CollisionShape s = *this;
    s.placement = new_placement;
    return s;
  }

  // Distance from a point (parent frame) to the shape's surface; negative inside.
  double signedDistance(const Eigen::Vector3d& point_in_parent) const;

  // The support function, argmax over the shape of u·x for a direction u (parent frame; need not be
  // unit), in the parent frame. Ties (u normal to a face or a cylinder's side) resolve to a vertex or
  // a rim point, never to the inside of a face: GJK/EPA need extreme points, or their polytopes get
  // coplanar slivers.
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const;

  // Radius of a sphere about placement.translation that holds the shape [m].
  double boundingRadius() const;
};

}  // namespace cfmpc
